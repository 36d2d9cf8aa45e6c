// rolldem-stream: a tiny STREAM-like probe of one core's memory bandwidth, to put the force pass's
// ns per contact-step beside what the machine can move (docs/benchmarks.md). For each working set
// (from cache-sized to far beyond the caches) it times a read-only sum, a copy and a triad
// a = b + s c over double arrays, best of several passes, and prints GB/s (bytes the loop reads
// plus writes; a write is counted once, as STREAM does). It first estimates the core's clock from
// a chain of dependent integer adds (one a cycle; the VM has no cycle counter), best of 400
// short runs (a shared machine preempts long ones).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

// Cycles a second: 8 dependent one-cycle adds an iteration (x86-64; 0 elsewhere).
double clock_hz() {
#if defined(__x86_64__)
  const long iterations = 500'000;  // 4 million cycles: a few ms, mostly between preemptions
  double best = 1e300;
  for (int p = 0; p < 400; ++p) {
    long x = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (long i = 0; i < iterations; ++i)
      asm volatile("add $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\t"
                   "add $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\tadd $1, %0"
                   : "+r"(x));
    best = std::min(best, seconds_since(t0));
  }
  return 8.0 * double(iterations) / best;
#else
  return 0.0;
#endif
}

int main(int argc, char** argv) {
  const int passes = argc > 1 ? std::atoi(argv[1]) : 20;
  std::printf("clock (dependent adds): %.2f GHz\n", clock_hz() * 1e-9);
  std::printf("working set | sum GB/s | copy GB/s | triad GB/s   (one thread, best of %d)\n", passes);
  for (std::size_t kib : {64u, 256u, 1024u, 4096u, 16384u, 65536u, 262144u}) {
    const std::size_t n = kib * 1024 / sizeof(double) / 3;  // three arrays share the working set
    std::vector<double> a(n, 1.0), b(n, 2.0), c(n, 3.0);
    const std::size_t reps = std::max<std::size_t>(1, (64u << 20) / (3 * n * sizeof(double)));
    double best_sum = 1e300, best_copy = 1e300, best_triad = 1e300, sink = 0.0;
    for (int p = 0; p < passes; ++p) {
      auto t0 = std::chrono::steady_clock::now();
      for (std::size_t r = 0; r < reps; ++r) {
        double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
        for (std::size_t i = 0; i + 3 < n; i += 4) {
          s0 += b[i];
          s1 += b[i + 1];
          s2 += b[i + 2];
          s3 += b[i + 3];
        }
        sink += s0 + s1 + s2 + s3;
      }
      best_sum = std::min(best_sum, seconds_since(t0));
      t0 = std::chrono::steady_clock::now();
      for (std::size_t r = 0; r < reps; ++r) {
        std::copy(b.begin(), b.end(), a.begin());
        sink += a[r % n];
      }
      best_copy = std::min(best_copy, seconds_since(t0));
      t0 = std::chrono::steady_clock::now();
      for (std::size_t r = 0; r < reps; ++r) {
        const double s = 1.0 + 1e-9 * double(r);
        for (std::size_t i = 0; i < n; ++i) a[i] = b[i] + s * c[i];
        sink += a[r % n];
      }
      best_triad = std::min(best_triad, seconds_since(t0));
    }
    const double bytes = double(reps) * double(n) * sizeof(double);
    std::printf("%8zu KiB | %8.1f | %9.1f | %10.1f%s\n", kib, bytes / best_sum * 1e-9,
                2.0 * bytes / best_copy * 1e-9, 3.0 * bytes / best_triad * 1e-9,
                sink == 0.12345 ? " " : "");
  }
  return 0;
}
