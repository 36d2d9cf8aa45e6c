// `--threads 0` (thread_count.h): the runnable threads read from /proc/loadavg's text, and the
// cores left idle by them.
#include "thread_count.h"

#include <gtest/gtest.h>
#include <omp.h>

using namespace rolldem;

TEST(ThreadCount, ReadsTheRunnableThreadsOtherThanTheReader) {
  EXPECT_EQ(other_running_threads("0.29 0.85 1.22 3/456 12345\n"), 2);
  EXPECT_EQ(other_running_threads("10.00 9.50 8.25 12/1024 999"), 11);
  EXPECT_EQ(other_running_threads("0.00 0.00 0.00 1/80 7\n"), 0);  // the reader alone
  EXPECT_EQ(other_running_threads("0.00 0.00 0.00 0/80 7\n"), 0);  // never below zero
  EXPECT_EQ(other_running_threads(""), -1);
  EXPECT_EQ(other_running_threads("0.29 0.85 1.22\n"), -1);
  EXPECT_EQ(other_running_threads("0.29 0.85 1.22 3 456\n"), -1);  // no "R/T"
  EXPECT_EQ(other_running_threads("not a loadavg"), -1);
}

TEST(ThreadCount, LeavesTheIdleCoresAndAtLeastOne) {
  EXPECT_EQ(idle_threads(2, 0), 2);
  EXPECT_EQ(idle_threads(2, 1), 1);
  EXPECT_EQ(idle_threads(2, 10), 1);
  EXPECT_EQ(idle_threads(64, 10), 54);
  EXPECT_EQ(idle_threads(1, 0), 1);
  const int threads = idle_core_threads();  // this machine now: within its cores
  EXPECT_GE(threads, 1);
  EXPECT_LE(threads, std::min(64, omp_get_num_procs()));
}
