#include "thread_count.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <thread>

#include <omp.h>

namespace rolldem {

int other_running_threads(const char* loadavg) {
  double one = 0.0, five = 0.0, fifteen = 0.0;
  int running = 0, total = 0;
  const int read =
      std::sscanf(loadavg, "%lf %lf %lf %d/%d", &one, &five, &fifteen, &running, &total);
  return read == 5 ? std::max(0, running - 1) : -1;
}

int idle_threads(int cores, int busy) { return std::clamp(cores - busy, 1, cores); }

int idle_core_threads() {
  const int cores = std::min(64, omp_get_num_procs());
  // The median of a few looks 10 ms apart: one look can catch a short-lived process.
  int looks[3];
  for (int& busy : looks) {
    std::FILE* f = std::fopen("/proc/loadavg", "r");
    if (f == nullptr) return 1;
    char text[128] = {};
    const bool read = std::fgets(text, sizeof text, f) != nullptr;
    std::fclose(f);
    busy = read ? other_running_threads(text) : -1;
    if (busy < 0) return 1;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::sort(looks, looks + 3);
  return idle_threads(cores, looks[1]);
}

}  // namespace rolldem
