#include "thread_balance.h"

#include <algorithm>
#include <array>
#include <stdexcept>

namespace rolldem {

namespace {

// The even cut: the first of thread k's items among n shared by `threads` threads.
std::size_t even_begin(int threads, int k, std::size_t n) {
  if (k >= threads) return n;
  return n * static_cast<std::size_t>(k) / static_cast<std::size_t>(threads);
}

}  // namespace

ThreadBalance::ThreadBalance(int threads)
    : cuts_(static_cast<std::size_t>(std::clamp(threads, 1, kMaxThreads)) + 1),
      timings_(cuts_.size() - 1) {
  const int t = this->threads();
  for (int k = 0; k <= t; ++k) cuts_[k] = static_cast<double>(k) / t;
}

std::size_t ThreadBalance::begin(int k, std::size_t n) const {
  const int t = threads();
  if (even_ || k >= t) return even_begin(t, k, n);
  return std::min(n, static_cast<std::size_t>(static_cast<double>(n) * cuts_[k] + 0.5));
}

void ThreadBalance::record(int k, double seconds, std::size_t work) {
  if (k < 0 || k >= threads() || work == 0 || !(seconds > 0.0)) return;
  Timings& t = timings_[k];
  if (t.count < kWindow) t.seconds_per_item[t.count++] = seconds / static_cast<double>(work);
}

bool ThreadBalance::adapt() {
  if (threads() == 1 || ++steps_ < kWindow) return false;
  steps_ = 0;
  std::array<double, kMaxThreads> speeds{};  // not a vector: no allocation in a step
  bool timed = true;
  for (std::size_t k = 0; k < timings_.size(); ++k) {
    Timings& t = timings_[k];
    timed = timed && t.count > 0;
    if (t.count > 0) {
      double* const first = t.seconds_per_item.data();
      std::nth_element(first, first + t.count / 2, first + t.count);
      speeds[k] = 1.0 / first[t.count / 2];  // items per second
    }
    t.count = 0;
  }
  if (!timed) return false;
  // A step lasts as long as its slowest thread: share / speed now, 1 / (sum of speeds) with
  // shares proportional to the speeds.
  double now = 0.0, total_speed = 0.0;
  for (std::size_t k = 0; k < timings_.size(); ++k) {
    now = std::max(now, (cuts_[k + 1] - cuts_[k]) / speeds[k]);
    total_speed += speeds[k];
  }
  if (1.0 / total_speed > (1.0 - kMinGain) * now) return false;
  set_shares(speeds.data(), timings_.size());
  return true;
}

void ThreadBalance::set_shares(const std::vector<double>& shares) {
  set_shares(shares.data(), shares.size());
}

void ThreadBalance::set_shares(const double* shares, std::size_t count) {
  if (count != timings_.size())
    throw std::invalid_argument("ThreadBalance::set_shares: one share per thread");
  double total = 0.0;
  for (std::size_t k = 0; k < count; ++k) {
    if (!(shares[k] > 0.0))
      throw std::invalid_argument("ThreadBalance::set_shares: shares must be > 0");
    total += shares[k];
  }
  double cut = 0.0;
  for (std::size_t k = 0; k < count; ++k) {
    cuts_[k] = cut / total;
    cut += shares[k];
  }
  cuts_.back() = 1.0;
  even_ = false;
  ++version_;
}

std::size_t cut_begin(const ThreadBalance* balance, int threads, int k, std::size_t n) {
  if (balance && balance->threads() == threads) return balance->begin(k, n);
  return even_begin(threads, k, n);
}

}  // namespace rolldem
