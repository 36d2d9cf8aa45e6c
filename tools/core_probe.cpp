// rolldem-cores: the round trip of one cache line between two CPUs (default 0 and 1), to put the
// 2-thread ratio of rolldem-bench beside what the host gives its threads to talk through
// (docs/benchmarks.md, session 14). Thread A, pinned to the first CPU, writes an odd count into
// a line and waits for thread B, pinned to the second, to answer with the next even one; the
// median of 5 runs of 200000 round trips, in ns. A step of the dense panel on 2 threads forks,
// joins and meets at a barrier a few times and shares the lines of the grains near its cut: on
// 2026-12-23 the same build ran it at 1.70x one thread in the morning and at 1.95x an hour
// later, when this probe gave 120 ns (session 7 had measured 620 ns on this VM).
#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <vector>

namespace {

bool pin_to(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  return pthread_setaffinity_np(pthread_self(), sizeof set, &set) == 0;
}

// argv[k] as a CPU index, or exits with a one-line error naming the argument.
int cpu_argument(const char* text, const char* name) {
  char* end = nullptr;
  const long cpu = std::strtol(text, &end, 10);
  if (end == text || *end != '\0' || cpu < 0 || cpu >= CPU_SETSIZE) {
    std::fprintf(stderr, "rolldem-cores: %s must be a CPU index in [0, %d), got '%s'\n", name,
                 CPU_SETSIZE, text);
    std::exit(2);
  }
  return static_cast<int>(cpu);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 3) {
    std::fprintf(stderr, "usage: rolldem-cores [CPU_A [CPU_B]]   (default 0 1)\n");
    return 2;
  }
  const int cpu_a = argc > 1 ? cpu_argument(argv[1], "CPU_A") : 0;
  const int cpu_b = argc > 2 ? cpu_argument(argv[2], "CPU_B") : 1;
  constexpr int kTrips = 200000, kRuns = 5;
  alignas(64) static std::atomic<int> line{0};
  std::vector<double> ns;
  for (int run = 0; run < kRuns; ++run) {
    line.store(0);
    bool pinned_b = true;
    std::thread b([&] {
      pinned_b = pin_to(cpu_b);
      for (int i = 0; i < kTrips; ++i) {
        while (line.load(std::memory_order_acquire) != 2 * i + 1) {
        }
        line.store(2 * i + 2, std::memory_order_release);
      }
    });
    if (!pin_to(cpu_a)) {
      std::fprintf(stderr, "rolldem-cores: cannot run on CPU %d (CPU_A)\n", cpu_a);
      std::exit(2);
    }
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < kTrips; ++i) {
      line.store(2 * i + 1, std::memory_order_release);
      while (line.load(std::memory_order_acquire) != 2 * i + 2) {
      }
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    b.join();
    if (!pinned_b) {
      std::fprintf(stderr, "rolldem-cores: cannot run on CPU %d (CPU_B)\n", cpu_b);
      return 2;
    }
    ns.push_back(seconds / kTrips * 1e9);
  }
  std::sort(ns.begin(), ns.end());
  std::printf("CPUs %d and %d: a cache line's round trip %.0f ns (median of %d runs of %d; %.0f-%.0f)\n",
              cpu_a, cpu_b, ns[kRuns / 2], kRuns, kTrips, ns.front(), ns.back());
  return 0;
}
