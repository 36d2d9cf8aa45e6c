// rolldem-cores [--cpus A,B]: the round trip of one cache line between two CPUs (0,1), to put the
// 2-thread ratio of rolldem-bench beside what the host gives its threads to talk through
// (docs/benchmarks.md, session 14). Thread A, pinned to the first CPU, writes an odd count into
// a line and waits for thread B, pinned to the second, to answer with the next even one; the
// median of 5 runs of 200000 round trips, in ns. A step of the dense panel on 2 threads forks,
// joins and meets at a barrier a few times and shares the lines of the grains near its cut: on
// 2026-12-23 the same build ran it at 1.94-1.95x one thread while this probe gave 117-158 ns,
// and at 1.67-1.75x while it gave 370-440 ns (session 7 had measured 620 ns on this VM).
#include <pthread.h>
#include <sched.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "contact_flags.h"

using namespace rolldem;

namespace {

bool pin_to(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  return pthread_setaffinity_np(pthread_self(), sizeof set, &set) == 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rolldem-cores: a cache line's round trip between two CPUs", "rolldem-cores"};
  std::vector<int> cpus{0, 1};
  app.add_option("--cpus", cpus, "the two CPUs (comma-separated)")
      ->delimiter(',')
      ->expected(2)
      ->check(CLI::Range(0, CPU_SETSIZE - 1))
      ->capture_default_str();
  if (const int code = parse_or_exit_code(app, argc, argv); code >= 0) return code;
  const int cpu_a = cpus[0], cpu_b = cpus[1];
  // Both tried on this thread first, which then stays on A; B's thread pins itself to B.
  if (!pin_to(cpu_b) || !pin_to(cpu_a))
    return report(input_error("rolldem-cores", "--cpus " + std::to_string(cpu_a) + "," +
                                                   std::to_string(cpu_b) +
                                                   ": not CPUs this process may run on"));
  constexpr int kTrips = 200000, kRuns = 5;
  alignas(64) static std::atomic<int> line{0};
  std::vector<double> ns;
  for (int run = 0; run < kRuns; ++run) {
    line.store(0);
    std::thread b([&] {
      pin_to(cpu_b);
      for (int i = 0; i < kTrips; ++i) {
        while (line.load(std::memory_order_acquire) != 2 * i + 1) {
        }
        line.store(2 * i + 2, std::memory_order_release);
      }
    });
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < kTrips; ++i) {
      line.store(2 * i + 1, std::memory_order_release);
      while (line.load(std::memory_order_acquire) != 2 * i + 2) {
      }
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    b.join();
    ns.push_back(seconds / kTrips * 1e9);
  }
  std::sort(ns.begin(), ns.end());
  std::printf("CPUs %d and %d: a cache line's round trip %.0f ns (median of %d runs of %d; %.0f-%.0f)\n",
              cpu_a, cpu_b, ns[kRuns / 2], kRuns, kTrips, ns.front(), ns.back());
  return 0;
}
