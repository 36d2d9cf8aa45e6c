// Output files are written whole or not at all.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include <csignal>

#include <sys/resource.h>
#include <unistd.h>

#include "atomic_file.h"
#include "test_files.h"

using namespace rolldem;
using namespace rolldem::testing_support;
namespace fs = std::filesystem;

namespace {

class AtomicFile : public testing::Test {
 protected:
  void SetUp() override { dir_ = fresh_test_folder("rolldem_atomic"); }
  void TearDown() override { fs::remove_all(dir_); }

  static std::string read(const fs::path& p) { return file_contents(p); }
  // Every entry of the directory (no temporary left behind).
  std::vector<std::string> entries() const {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir_)) out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
  }

  fs::path dir_;
};

}  // namespace

TEST_F(AtomicFile, WritesANewFile) {
  const fs::path p = dir_ / "out.csv";
  write_file_atomically(p, "t,x\n0,1\n");
  EXPECT_EQ(read(p), "t,x\n0,1\n");
  EXPECT_EQ(entries(), std::vector<std::string>{"out.csv"});
}

TEST_F(AtomicFile, ReplacesAnExistingFileWhole) {
  const fs::path p = dir_ / "out.csv";
  write_file_atomically(p, std::string(10000, 'a'));
  write_file_atomically(p, "short");
  EXPECT_EQ(read(p), "short") << "no tail of the old contents";
  const std::string binary("a\0b\0\xff", 5);
  write_file_atomically(p, binary);
  EXPECT_EQ(read(p), binary);
  write_file_atomically(p, "");
  EXPECT_EQ(fs::file_size(p), 0u);
  EXPECT_EQ(entries(), std::vector<std::string>{"out.csv"});
}

TEST_F(AtomicFile, RefusesAPathInAMissingDirectory) {
  const fs::path p = dir_ / "no_such_dir" / "out.csv";
  try {
    write_file_atomically(p, "data");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(p));
  EXPECT_EQ(entries(), std::vector<std::string>{});
}

TEST_F(AtomicFile, RefusesToReplaceADirectoryAndLeavesNoTemporary) {
  const fs::path p = dir_ / "taken";
  fs::create_directory(p);
  fs::create_directory(p / "inside");
  try {
    write_file_atomically(p, "data");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_directory(p / "inside")) << "the directory is untouched";
  EXPECT_EQ(entries(), std::vector<std::string>{"taken"}) << "the temporary was removed";
}

TEST_F(AtomicFile, RefusesAnUnwritableFileSystem) {
  // /proc takes no new files, even for root (for whom permission bits would not stop a write).
  const fs::path p = "/proc/rolldem_atomic_file_test.csv";
  try {
    write_file_atomically(p, "data");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(p));
}

TEST_F(AtomicFile, AFullDiskIsReportedAndTheOldFileKept) {
  // A file-size limit makes writes beyond 4 kB fail (EFBIG) as a full disk would (ENOSPC),
  // without needing one.
  const fs::path p = dir_ / "load.csv";
  write_file_atomically(p, "the old contents");
  rlimit saved{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &saved), 0);
  rlimit small = saved;
  small.rlim_cur = 4096;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  const auto previous = std::signal(SIGXFSZ, SIG_IGN);
  std::string message;
  try {
    write_file_atomically(p, std::string(1 << 20, 'x'));
  } catch (const std::runtime_error& e) {
    message = e.what();
  }
  ::setrlimit(RLIMIT_FSIZE, &saved);
  std::signal(SIGXFSZ, previous);
  EXPECT_NE(message.find("cannot write " + p.string() + ": write: File too large"), std::string::npos)
      << message;
  EXPECT_EQ(read(p), "the old contents") << "no truncated file in its place";
  EXPECT_EQ(entries(), std::vector<std::string>{"load.csv"}) << "the temporary was removed";
}

TEST_F(AtomicFile, RefusesToReplaceADevice) {
  // Renaming over /dev/null would replace the device (for root) instead of writing to it.
  try {
    write_file_atomically("/dev/null", "data");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::is_regular_file("/dev/null"));
}

TEST_F(AtomicFile, TellsWhyAFolderIsNotWritable) {
  EXPECT_EQ(unwritable_folder(dir_, false), "");
  EXPECT_EQ(unwritable_folder(dir_ / "a" / "b", true), "");
  EXPECT_TRUE(fs::is_directory(dir_ / "a" / "b"));
  EXPECT_NE(unwritable_folder(dir_ / "missing", false), "");
  EXPECT_NE(unwritable_folder("/proc/rolldem", true), "");
  EXPECT_NE(unwritable_folder("/proc", false), "");
  EXPECT_EQ(entries(), std::vector<std::string>{"a"}) << "no probe left behind";
}
