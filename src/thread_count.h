// How many threads `--threads 0` means: one per idle core.
#pragma once

namespace rolldem {

// The cores (OpenMP's count) less the 1-minute load average, rounded, at least 1 and at most
// 64. The threaded passes wait for each other at every step, so a thread that shares its core
// with another busy process stalls the whole team (measured on a 2-core machine under a load
// of 10: 2 threads ran 8 times slower than 1). Results do not depend on the count.
int idle_core_threads();

}  // namespace rolldem
