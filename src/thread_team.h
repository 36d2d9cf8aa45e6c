// The threads that run a step's parallel loops: kept from call to call, started with one atomic
// store and joined with one counter. Measured on this machine's two vCPUs, a libgomp parallel
// region costs 3.1-3.4 us even empty (OMP_WAIT_POLICY=active and OMP_PROC_BIND change nothing)
// and a barrier 0.9 us, against 0.62 us for a round trip of a cache line between the cores;
// this team runs a fork, 2 x 0.4 us of work and a join in 1.4 us, less than libgomp's empty
// region. A step opens three regions and waits at two barriers: on 2 threads that was ~11 us of
// a 110 us step.
#pragma once

#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

namespace rolldem {

class ThreadTeam {
 public:
  static constexpr int kMaxThreads = 64;

  ThreadTeam() = default;
  ~ThreadTeam();  // stops and joins the workers
  ThreadTeam(const ThreadTeam&) = delete;
  ThreadTeam& operator=(const ThreadTeam&) = delete;

  // The calling thread's team: one per thread that asks, so that simulations stepped on
  // different threads never share workers. Its workers start on the first run that needs them.
  static ThreadTeam& local();

  // Calls work(t) for t = 0 .. threads - 1 (threads clamped to 1 .. kMaxThreads): t = 0 on the
  // calling thread, the others on the team's workers; returns once every call has. `work` must
  // not throw (on a worker that ends the process) and must not call run on this team.
  template <class Work>
  void run(int threads, Work&& work) {
    if (threads <= 1) return work(0);
    dispatch(threads, [](void* w, int t) { (*static_cast<Work*>(w))(t); }, &work);
  }

  // Within run, on each of its threads: returns once all of them have called it.
  void barrier();

 private:
  void dispatch(int threads, void (*call)(void*, int), void* work);
  void worker_loop(int t, std::uint32_t seen);  // seen: generation_ when it started

  std::vector<std::thread> workers_;  // worker k runs t = k + 1
  bool running_ = false;  // on the caller's side only: a run in progress
  // How long a waiting thread spins before it sleeps (thread_team.cpp): set as workers start,
  // read by idle ones.
  std::atomic<int> spins_{0};
  // The line the waiting workers watch: the run's fields, set by the caller before it bumps
  // generation_ and read by the workers after, share it with generation_, so that a woken
  // worker finds them in the line that woke it. In a line of their own they were a second
  // transfer from the caller's core (~0.3 us here) before every run could start.
  alignas(64) std::atomic<std::uint32_t> generation_{0};  // one more per run (and at the stop)
  int threads_ = 1;  // of the present run; 1 between runs
  bool stopping_ = false;
  void (*call_)(void*, int) = nullptr;
  void* work_ = nullptr;
  alignas(64) std::atomic<std::uint32_t> finished_{0};  // workers done with the present run
  alignas(64) std::atomic<std::uint32_t> arrived_{0};   // threads at the present barrier
  alignas(64) std::atomic<std::uint32_t> barrier_generation_{0};
};

}  // namespace rolldem
