// How many threads `--threads 0` means: one per idle core.
#pragma once

namespace rolldem {

// The cores (OpenMP's count) less the threads running right now in other processes (the
// runnable count of /proc/loadavg, median of three looks 10 ms apart), at least 1 and at most
// 64; 1 when /proc is not there. The threaded passes wait for each other at every step, so a
// thread that shares its core with another busy process stalls the whole team (measured on a
// 2-core machine under a load of 10: 2 threads ran 8 times slower than 1). Not the load
// average: it lags by a minute, and just after a build it would leave a quiet machine's second
// core unused. Results do not depend on the count.
int idle_core_threads();

// The threads running other than the reader, from the text of /proc/loadavg: its fourth field
// "R/T" counts the runnable ones, the reader included. -1 when the text does not hold it.
int other_running_threads(const char* loadavg);

// Of `cores` (1 or more), those left when `busy` threads of other processes run: at least 1.
int idle_threads(int cores, int busy);

}  // namespace rolldem
