#include "thread_count.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include <omp.h>

namespace rolldem {

int idle_core_threads() {
  const int cores = std::min(64, omp_get_num_procs());
  double load = 0.0;
  if (getloadavg(&load, 1) != 1) load = 0.0;
  const int idle = static_cast<int>(std::lround(static_cast<double>(cores) - load));
  return std::clamp(idle, 1, cores);
}

}  // namespace rolldem
