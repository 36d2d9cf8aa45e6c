#include "run_status.h"

#include "atomic_file.h"
#include "sweep_test_folder.h"

namespace rolldem {
namespace {

TEST(RunStatus, RoundTripsExitCodeAndWallTime) {
  const TestFolder dir;
  EXPECT_FALSE(read_run_status(dir.path()).has_value());
  write_run_status(dir.path(), {3, 12.5}, {"rolldem-panel", "--out", "a \"quoted\" dir"});
  const std::optional<RunStatus> s = read_run_status(dir.path());
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->exit_code, 3);
  EXPECT_DOUBLE_EQ(s->wall_seconds, 12.5);
}

TEST(RunStatus, FinishedNeedsExitCodeZeroAndTheSameConfiguration) {
  const TestFolder dir;
  const std::string config = "k_s = 1e6\n";
  write_file_atomically(dir.path() / "config.toml", config);
  EXPECT_FALSE(run_finished(dir.path(), config)) << "no status.json: interrupted";
  write_run_status(dir.path(), {1, 1.0}, {"x"});
  EXPECT_FALSE(run_finished(dir.path(), config)) << "failed";
  write_run_status(dir.path(), {0, 1.0}, {"x"});
  EXPECT_TRUE(run_finished(dir.path(), config));
  EXPECT_FALSE(run_finished(dir.path(), "k_s = 1e8\n")) << "another configuration";
}

}  // namespace
}  // namespace rolldem
