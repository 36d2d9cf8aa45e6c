#include "thread_team.h"

#include <algorithm>
#include <exception>
#include <stdexcept>

namespace rolldem {

namespace {

// Pause instructions a thread spins before it sleeps (std::atomic::wait): about 0.3 ms here,
// far longer than the serial gaps between a step's regions (microseconds), far shorter than a
// pause for output. With more threads than cores a spinning thread keeps the one it waits for
// off its core, so then it sleeps at once (libgomp likewise cuts its spins).
constexpr int kSpins = 1 << 14;

int spins_for(std::size_t threads) {
  const unsigned cores = std::thread::hardware_concurrency();
  return cores == 0 || threads <= cores ? kSpins : 0;
}

inline void spin_pause() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#else
  std::this_thread::yield();
#endif
}

// Returns the value of `a` once it differs from `old`: spinning `spins` times first, then
// asleep.
std::uint32_t await_change(const std::atomic<std::uint32_t>& a, std::uint32_t old, int spins) {
  for (int i = 0; i < spins; ++i) {
    const std::uint32_t v = a.load(std::memory_order_acquire);
    if (v != old) return v;
    spin_pause();
  }
  for (;;) {
    a.wait(old, std::memory_order_acquire);
    const std::uint32_t v = a.load(std::memory_order_acquire);
    if (v != old) return v;
  }
}

}  // namespace

ThreadTeam& ThreadTeam::local() {
  thread_local ThreadTeam team;
  return team;
}

ThreadTeam::~ThreadTeam() {
  stopping_ = true;
  generation_.fetch_add(1, std::memory_order_release);
  generation_.notify_all();
  for (std::thread& w : workers_) w.join();
}

void ThreadTeam::worker_loop(int t, std::uint32_t seen) {
  for (;;) {
    seen = await_change(generation_, seen, spins_.load(std::memory_order_relaxed));
    if (stopping_) return;
    if (t < threads_) call_(work_, t);
    // Every worker answers every run, so that none still reads this run's fields when the
    // caller writes the next one's.
    finished_.fetch_add(1, std::memory_order_acq_rel);
    finished_.notify_one();
  }
}

void ThreadTeam::dispatch(int threads, void (*call)(void*, int), void* work) {
  if (running_) throw std::logic_error("ThreadTeam::run called from within a run of its team");
  threads = std::min(threads, kMaxThreads);
  while (static_cast<int>(workers_.size()) < threads - 1) {
    const int t = static_cast<int>(workers_.size()) + 1;
    const std::uint32_t now = generation_.load(std::memory_order_relaxed);
    workers_.emplace_back([this, t, now] { worker_loop(t, now); });
    spins_.store(spins_for(workers_.size() + 1), std::memory_order_relaxed);
  }
  running_ = true;
  call_ = call;
  work_ = work;
  threads_ = threads;
  finished_.store(0, std::memory_order_relaxed);
  generation_.fetch_add(1, std::memory_order_release);
  generation_.notify_all();
  std::exception_ptr failure;
  try {
    call(work, 0);
  } catch (...) {
    failure = std::current_exception();  // rethrown once the workers are done with `work`
  }
  const auto workers = static_cast<std::uint32_t>(workers_.size());
  for (std::uint32_t done = finished_.load(std::memory_order_acquire); done != workers;)
    done = await_change(finished_, done, spins_.load(std::memory_order_relaxed));
  threads_ = 1;
  running_ = false;
  if (failure) std::rethrow_exception(failure);
}

void ThreadTeam::barrier() {
  if (threads_ <= 1) return;  // outside a run, or in a run on one thread
  const std::uint32_t generation = barrier_generation_.load(std::memory_order_acquire);
  const auto team = static_cast<std::uint32_t>(threads_);
  if (arrived_.fetch_add(1, std::memory_order_acq_rel) + 1 == team) {
    arrived_.store(0, std::memory_order_relaxed);
    barrier_generation_.fetch_add(1, std::memory_order_release);
    barrier_generation_.notify_all();
  } else {
    await_change(barrier_generation_, generation, spins_.load(std::memory_order_relaxed));
  }
}

}  // namespace rolldem
