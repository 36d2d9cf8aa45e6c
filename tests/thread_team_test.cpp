#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <thread>
#include <vector>

#include "thread_team.h"

using namespace rolldem;

TEST(ThreadTeam, EachThreadIndexRunsOnceAndTheCallerTakesIndexZero) {
  ThreadTeam team;
  for (int threads : {1, 2, 3, 8, 2, 1, 5}) {
    std::vector<std::atomic<int>> calls(threads);
    std::thread::id first;
    team.run(threads, [&](int t) {
      calls[t].fetch_add(1);
      if (t == 0) first = std::this_thread::get_id();
    });
    for (int t = 0; t < threads; ++t) EXPECT_EQ(calls[t].load(), 1) << threads << " threads";
    EXPECT_EQ(first, std::this_thread::get_id());
  }
}

TEST(ThreadTeam, BarrierOrdersTheWritesBeforeItAndTheReadsAfter) {
  ThreadTeam team;
  for (int threads : {2, 3, 4}) {
    for (int round = 0; round < 200; ++round) {
      std::vector<int> written(threads, -1), seen(threads, 0);
      team.run(threads, [&](int t) {
        written[t] = round + t;
        team.barrier();
        int sum = 0;  // every thread's value, read after all were written
        for (int k = 0; k < threads; ++k) sum += written[k];
        seen[t] = sum;
        team.barrier();  // twice a run, as the force pass does at most
      });
      const int want = threads * round + threads * (threads - 1) / 2;
      for (int t = 0; t < threads; ++t) ASSERT_EQ(seen[t], want) << threads << " threads";
    }
  }
}

TEST(ThreadTeam, TheCallersExceptionComesBackAfterTheWorkersFinish) {
  ThreadTeam team;
  std::atomic<int> workers_done{0};
  EXPECT_THROW(team.run(3,
                        [&](int t) {
                          if (t == 0) throw std::runtime_error("caller's work failed");
                          workers_done.fetch_add(1);
                        }),
               std::runtime_error);
  EXPECT_EQ(workers_done.load(), 2);
  // The team still works.
  std::atomic<int> calls{0};
  team.run(3, [&](int) { calls.fetch_add(1); });
  EXPECT_EQ(calls.load(), 3);
}

TEST(ThreadTeam, ARunWithinARunOfTheSameTeamIsRefused) {
  ThreadTeam team;
  bool refused = false;
  team.run(2, [&](int t) {
    if (t != 0) return;
    try {
      team.run(2, [](int) {});
    } catch (const std::logic_error&) {
      refused = true;
    }
  });
  EXPECT_TRUE(refused);
}

TEST(ThreadTeam, EachCallingThreadHasItsOwnTeam) {
  ThreadTeam* mine = &ThreadTeam::local();
  ThreadTeam* other = nullptr;
  std::thread([&] { other = &ThreadTeam::local(); }).join();
  EXPECT_NE(mine, other);
  EXPECT_EQ(mine, &ThreadTeam::local());
}
