#include "run_folder.h"

#include <gtest/gtest.h>

namespace rolldem {
namespace {

TEST(RunFolder, NamedFromTheSweptValuesAndReadBack) {
  const SweepPoint point{{"rolling", "none"}, {"k_s", "1e6"}};
  EXPECT_EQ(run_folder_name(point), "rolling=none,k_s=1e6");
  EXPECT_EQ(parse_run_folder_name("rolling=none,k_s=1e6"), point);
  EXPECT_EQ(parse_run_folder_name("mu_s=0.3"), (SweepPoint{{"mu_s", "0.3"}}));
}

TEST(RunFolder, OtherNamesAreNotRunFolders) {
  for (const char* name : {"", "panel-small-C", "k_s=", "=1", "a=1,", "a=1,b"})
    EXPECT_FALSE(parse_run_folder_name(name).has_value()) << name;
}

}  // namespace
}  // namespace rolldem
