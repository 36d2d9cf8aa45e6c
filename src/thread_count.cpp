#include "thread_count.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <thread>

#include <omp.h>

namespace rolldem {

namespace {

// Threads running right now other than the caller: /proc/loadavg's fourth field "R/T" counts
// the runnable ones, the reader included. -1 when it cannot be read.
int other_running_threads() {
  std::FILE* f = std::fopen("/proc/loadavg", "r");
  if (f == nullptr) return -1;
  double one = 0.0, five = 0.0, fifteen = 0.0;
  int running = 0, total = 0;
  const int read = std::fscanf(f, "%lf %lf %lf %d/%d", &one, &five, &fifteen, &running, &total);
  std::fclose(f);
  return read == 5 ? std::max(0, running - 1) : -1;
}

}  // namespace

int idle_core_threads() {
  const int cores = std::min(64, omp_get_num_procs());
  // The median of a few looks 10 ms apart: one look can catch a short-lived process.
  int looks[3];
  for (int& busy : looks) {
    busy = other_running_threads();
    if (busy < 0) return 1;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::sort(looks, looks + 3);
  return std::clamp(cores - looks[1], 1, cores);
}

}  // namespace rolldem
