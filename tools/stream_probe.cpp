// rolldem-stream: a tiny STREAM-like probe of one core's memory bandwidth, to put the force pass's
// ns per contact-step beside what the machine can move (docs/benchmarks.md). For each working set
// (from cache-sized to far beyond the caches) it times a read-only sum, a copy and a triad
// a = b + s c over double arrays, best of several passes, and prints GB/s (bytes the loop reads
// plus writes; a write is counted once, as STREAM does). It first estimates the core's clock from
// a chain of dependent integer adds (one a cycle; the VM has no cycle counter), best of 400
// short runs (a shared machine preempts long ones).
//
// Then the paced stream: 14 arrays (about as many as the force pass streams) read, modified and
// written element by element, with `work` dependent multiply-adds on each element's sum between
// the reads and the writes, in the caches (1000 elements) and beyond them (1e6, 112 MB), in 4 KiB
// pages and in 2 MiB ones (madvise; the pages the kernel gave are printed): what the memory adds
// to a pass that needs only a fraction of the bandwidth.
//
// Last, how many streams the hardware prefetchers follow: the same read-modify-write with no
// work between, over 14 to 28 arrays of one double an element, 28 arrays with every line asked
// for (software prefetch) 64 elements ahead, and the 28 doubles as 7 arrays of four.
//
//   rolldem-stream [passes]
#include <sys/mman.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <new>
#include <string>
#include <vector>

namespace {

// The paced and the streams' loops multiply by it and add it less itself: a one and a zero the
// compiler cannot fold away.
volatile double kOpaqueOne = 1.0;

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

// `count` arrays of `n` doubles in their own mapping, each at its own 5-line offset in its page
// (so that the arrays' elements i do not share a cache set), in 2 MiB pages if `huge` (madvise:
// the kernel may still give 4 KiB ones; huge_page_kib says).
class PacedArrays {
 public:
  PacedArrays(int count, std::size_t n, bool huge) : bytes_(n * sizeof(double) + 2 * kHuge) {
    for (int k = 0; k < count; ++k) {
      void* raw = mmap(nullptr, bytes_, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
      if (raw == MAP_FAILED) throw std::bad_alloc();
      mappings_.push_back(raw);
      const auto aligned = (reinterpret_cast<std::uintptr_t>(raw) + kHuge - 1) & ~(kHuge - 1);
      if (huge) madvise(reinterpret_cast<void*>(aligned), bytes_ - kHuge, MADV_HUGEPAGE);
      double* a = reinterpret_cast<double*>(aligned + (k * 5 * 64) % 4096);
      for (std::size_t i = 0; i < n; ++i) a[i] = 1.0 + 1e-9 * double(i);
      arrays_.push_back(a);
    }
  }
  ~PacedArrays() {
    for (void* m : mappings_) munmap(m, bytes_);
  }
  PacedArrays(const PacedArrays&) = delete;
  PacedArrays& operator=(const PacedArrays&) = delete;
  double* operator[](int k) const { return arrays_[k]; }

 private:
  static constexpr std::uintptr_t kHuge = std::uintptr_t(2) << 20;
  std::size_t bytes_;
  std::vector<void*> mappings_;
  std::vector<double*> arrays_;
};

// This process's anonymous memory in huge pages, KiB (smaps_rollup; -1 if unreadable).
long huge_page_kib() {
  std::ifstream in("/proc/self/smaps_rollup");
  for (std::string key; in >> key;) {
    long value = 0;
    if (key == "AnonHugePages:" && in >> value) return value;
  }
  return -1;
}

constexpr int kPacedArrays = 14;

// One pass of the paced stream over elements [0, n): ns an element, best of `passes` (each of
// `reps` sweeps). The writes keep every value (times one); the sum of the reads, after `work`
// dependent multiply-adds, is multiplied by zero and added to each write, so that no read or
// operation can be left out.
double paced_ns(const PacedArrays& arrays, std::size_t n, int work, int passes, std::size_t reps,
                double one) {
  const double zero = one - one;
  double best = 1e300;
  for (int p = 0; p < passes; ++p) {
    const auto t0 = std::chrono::steady_clock::now();
    for (std::size_t r = 0; r < reps; ++r)
      for (std::size_t i = 0; i < n; ++i) {
        double s0 = 0.0, s1 = 0.0;
        for (int k = 0; k < kPacedArrays; k += 2) {
          s0 += arrays[k][i];
          s1 += arrays[k + 1][i];
        }
        for (int w = 0; w < work; ++w) {
          s0 = s0 * one + zero;
          s1 = s1 * one + zero;
        }
        const double nothing = (s0 + s1) * zero;
        for (int k = 0; k < kPacedArrays; ++k) arrays[k][i] = arrays[k][i] * one + nothing;
      }
    best = std::min(best, seconds_since(t0));
  }
  return best / (double(reps) * double(n)) * 1e9;
}

void print_paced_stream(int passes) {
  const double one = kOpaqueOne;
  constexpr std::size_t kInCache = 1000, kBeyond = 1000000;
  std::printf(
      "\npaced stream, %d arrays read, modified and written (112 B an element, read and "
      "written), ns an element (best of %d):\n",
      kPacedArrays, passes);
  std::printf(
      "work | %zu elements (L2) | %zu (4 KiB pages) | %zu (2 MiB pages) | beyond / in "
      "L2 (4 KiB, 2 MiB) | GB/s beyond\n",
      kInCache, kBeyond, kBeyond);
  const PacedArrays in_cache(kPacedArrays, kInCache, false);
  const PacedArrays small_pages(kPacedArrays, kBeyond, false);
  const PacedArrays huge_pages(kPacedArrays, kBeyond, true);
  for (int work : {0, 8, 32}) {
    const double cached = paced_ns(in_cache, kInCache, work, passes, kBeyond / kInCache, one);
    const double small = paced_ns(small_pages, kBeyond, work, passes, 1, one);
    const double huge = paced_ns(huge_pages, kBeyond, work, passes, 1, one);
    std::printf("%4d | %20.2f | %17.2f | %17.2f | %10.3f, %.3f | %.1f\n", work, cached, small, huge,
                small / cached, huge / cached, 2.0 * 8.0 * kPacedArrays / small);
  }
  std::printf("in 2 MiB pages: %ld KiB of this process's memory\n", huge_page_kib());
}

// The read-modify-write of kArrays arrays of kWidth doubles an element, no work between: ns an
// element (best of `passes`, each of `reps` sweeps over [0, n)). kAhead > 0: each array's line
// kAhead elements ahead asked for (software prefetch, for writing) as an element starts a line.
template <int kArrays, int kWidth, std::size_t kAhead>
double streams_ns(const PacedArrays& arrays, std::size_t n, int passes, std::size_t reps,
                  double one) {
  const double zero = one - one;
  double* p[kArrays];
  for (int k = 0; k < kArrays; ++k) p[k] = arrays[k];
  double best = 1e300;
  for (int pass = 0; pass < passes; ++pass) {
    const auto t0 = std::chrono::steady_clock::now();
    for (std::size_t r = 0; r < reps; ++r)
      for (std::size_t i = 0; i < n; ++i) {
        if constexpr (kAhead > 0)
          if (i * kWidth % 8 == 0)
            for (int k = 0; k < kArrays; ++k) __builtin_prefetch(p[k] + (i + kAhead) * kWidth, 1);
        double s0 = 0.0, s1 = 0.0;
        for (int k = 0; k < kArrays; ++k)
          for (int w = 0; w < kWidth; ++w) ((k * kWidth + w) % 2 ? s1 : s0) += p[k][i * kWidth + w];
        const double nothing = (s0 + s1) * zero;
        for (int k = 0; k < kArrays; ++k)
          for (int w = 0; w < kWidth; ++w)
            p[k][i * kWidth + w] = p[k][i * kWidth + w] * one + nothing;
      }
    best = std::min(best, seconds_since(t0));
  }
  return best / (double(reps) * double(n)) * 1e9;
}

template <int kArrays, int kWidth, std::size_t kAhead>
void print_streams_row(int passes, double one) {
  constexpr std::size_t kInCache = 1000, kBeyond = 1000000;
  // The prefetch's reach past the end stays inside the mapping (PacedArrays pads it by 2 MiB).
  static_assert(kAhead * kWidth * sizeof(double) < (std::size_t(1) << 20));
  const PacedArrays in_cache(kArrays, kInCache * kWidth, false);
  const PacedArrays beyond(kArrays, kBeyond * kWidth, false);
  const double cached =
      streams_ns<kArrays, kWidth, kAhead>(in_cache, kInCache, passes, kBeyond / kInCache, one);
  const double far = streams_ns<kArrays, kWidth, kAhead>(beyond, kBeyond, passes, 1, one);
  char ahead[32] = "none";
  if (kAhead > 0) std::snprintf(ahead, sizeof ahead, "%zu elements", kAhead);
  std::printf("%6d x %d | %12s | %14.2f | %14.2f | %7.3f | %+6.2f\n", kArrays, kWidth, ahead,
              cached, far, far / cached, far - cached);
}

void print_streams(int passes) {
  const double one = kOpaqueOne;
  std::printf(
      "\nstreams the prefetchers follow: arrays read, modified and written, no work between, ns "
      "an element (best of %d):\n",
      passes);
  std::printf(
      "arrays x doubles | prefetch | 1000 elements | 1e6 elements | beyond / in | added ns\n");
  print_streams_row<14, 1, 0>(passes, one);
  print_streams_row<20, 1, 0>(passes, one);
  print_streams_row<24, 1, 0>(passes, one);
  print_streams_row<28, 1, 0>(passes, one);
  print_streams_row<28, 1, 64>(passes, one);
  print_streams_row<7, 4, 0>(passes, one);
}

int main(int argc, char** argv) {
  char* end = nullptr;
  const long parsed = argc > 1 ? std::strtol(argv[1], &end, 10) : 20;
  if (argc > 2 || (argc > 1 && (end == argv[1] || *end != '\0')) || parsed < 1 || parsed > 1000) {
    std::fprintf(stderr,
                 "rolldem-stream: passes must be a whole number from 1 to 1000 (usage: "
                 "rolldem-stream [passes])\n");
    return 2;
  }
  const int passes = static_cast<int>(parsed);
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
  print_paced_stream(passes);
  print_streams(passes);
  return 0;
}
