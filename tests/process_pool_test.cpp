#include "process_pool.h"

#include <chrono>
#include <fstream>

#include "sweep_test_folder.h"

namespace rolldem {
namespace {

TEST(ProcessPool, ReportsExitCodesSignalsAndUnstartableJobs) {
  const TestFolder dir;
  const std::vector<Job> jobs{{{"/bin/sh", "-c", "echo out; echo err >&2"}, dir.path() / "0.log"},
                              {{"/bin/sh", "-c", "exit 3"}, dir.path() / "1.log"},
                              {{"/bin/sh", "-c", "kill -9 $$"}, dir.path() / "2.log"},
                              {{"/nonexistent/scene"}, dir.path() / "3.log"}};
  std::vector<int> codes(jobs.size(), -1);
  EXPECT_TRUE(run_jobs(jobs, 2, [&](std::size_t i, const JobResult& r) { codes[i] = r.exit_code; }));
  EXPECT_EQ(codes, (std::vector<int>{0, 3, 128 + 9, 127}));
  std::ifstream log(dir.path() / "0.log");
  std::string a, b;
  std::getline(log, a);
  std::getline(log, b);
  EXPECT_EQ(a + b, "outerr");
}

TEST(ProcessPool, RunsAtMostTheGivenNumberAtOnce) {
  // Three jobs of 0.3 s two at a time take at least 0.6 s; all at once would take 0.3 s.
  const TestFolder dir;
  const std::vector<Job> jobs(3, Job{{"/bin/sleep", "0.3"}, dir.path() / "log"});
  const auto start = std::chrono::steady_clock::now();
  run_jobs(jobs, 2, [](std::size_t, const JobResult&) {});
  EXPECT_GE(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 0.6);
}

TEST(ProcessPool, CapturesStdoutAndStderrApart) {
  const Captured c = run_captured({"/bin/sh", "-c", "echo config; echo problem >&2; exit 2"});
  EXPECT_EQ(c.exit_code, 2);
  EXPECT_EQ(c.out, "config\n");
  EXPECT_EQ(c.err, "problem\n");
}

}  // namespace
}  // namespace rolldem
