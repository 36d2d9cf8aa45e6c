// How the threaded loops of a step are cut among their threads: by the threads' measured
// speeds, not evenly. A VM's two vCPUs can run at different speeds for minutes (1.75e7 against
// 1.33e7 particle-steps/s measured here, tools/bench_threads.sh); cut evenly, every step waits
// at its barriers for the slower one. Which thread takes which range changes no bit of any
// result (force_pass.h: blocks are whole energy runs; integrator.h: fixed work chunks), so the
// cuts may follow timings.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "thread_team.h"

namespace rolldem {

class ThreadBalance {
 public:
  static constexpr int kMaxThreads = ThreadTeam::kMaxThreads;
  // Steps whose timings one adaptation weighs.
  static constexpr int kWindow = 128;
  // The cuts move only when the timings predict a step this much shorter (fraction): below it
  // the timings' noise would move them back and forth, each move costing the force pass a new
  // layout (45 us on the dense panel, 2 threads: a third of a step, 0.35% of a window).
  static constexpr double kMinGain = 0.01;

  explicit ThreadBalance(int threads = 1);  // even cuts; threads clamped to 1 .. kMaxThreads

  int threads() const { return static_cast<int>(cuts_.size()) - 1; }
  // First of thread k's items among n (k from 0 to threads(); begin(threads(), n) = n):
  // nondecreasing in k; n k / threads() while the cuts are even.
  std::size_t begin(int k, std::size_t n) const;
  // Thread k's fraction of each loop.
  double share(int k) const { return cuts_[k + 1] - cuts_[k]; }
  // How many times the cuts moved (0: even).
  std::uint64_t version() const { return version_; }

  // Thread k took `seconds` for `work` items of the step's main loop (the force pass's
  // contacts); called by thread k only, at most once a step.
  void record(int k, double seconds, std::size_t work);
  // Once a step, by one thread, after the loop: every kWindow steps, gives each thread a share
  // proportional to its speed (items per second, the median of the window's steps, so that a
  // step the system took the core away weighs no more than another) when that predicts a step
  // kMinGain shorter or more. Returns whether the cuts moved.
  bool adapt();

  // Sets the shares (proportions, each > 0, one per thread) directly: for tests, which check
  // that uneven cuts give the bits of even ones.
  void set_shares(const std::vector<double>& shares);

 private:
  void set_shares(const double* shares, std::size_t count);
  struct alignas(64) Timings {  // each thread writes its own cache lines
    std::array<double, kWindow> seconds_per_item{};
    int count = 0;
  };
  std::vector<double> cuts_;  // cuts_[0] = 0 <= ... <= cuts_[threads] = 1
  std::vector<Timings> timings_;
  bool even_ = true;
  int steps_ = 0;  // since the last adaptation
  std::uint64_t version_ = 0;
};

// First of thread k's items among n when `threads` threads share them: `balance`'s cut when it
// is for that many threads, else the even one, n k / threads.
std::size_t cut_begin(const ThreadBalance* balance, int threads, int k, std::size_t n);

}  // namespace rolldem
