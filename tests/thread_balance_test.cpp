#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "thread_balance.h"

using namespace rolldem;

namespace {

// kWindow steps on which thread k takes seconds_per_item[k] for each of `items` items.
bool run_window(ThreadBalance& b, const std::vector<double>& seconds_per_item, std::size_t items) {
  bool moved = false;
  for (int step = 0; step < ThreadBalance::kWindow; ++step) {
    for (int k = 0; k < b.threads(); ++k) b.record(k, seconds_per_item[k] * items, items);
    moved = b.adapt() || moved;
  }
  return moved;
}

}  // namespace

TEST(ThreadBalance, EvenCutsAreTheIntegerSplit) {
  for (int threads : {1, 2, 3, 7, 64}) {
    const ThreadBalance b(threads);
    for (std::size_t n : {0, 1, 5, 57, 1000}) {
      for (int k = 0; k <= threads; ++k) EXPECT_EQ(b.begin(k, n), n * k / threads);
    }
  }
  EXPECT_EQ(ThreadBalance(0).threads(), 1);
  EXPECT_EQ(ThreadBalance(1000).threads(), ThreadBalance::kMaxThreads);
}

TEST(ThreadBalance, SharesFollowTheMeasuredSpeeds) {
  ThreadBalance b(2);
  // Thread 1 takes twice as long an item: its share should fall to a third.
  EXPECT_TRUE(run_window(b, {1e-9, 2e-9}, 5000));
  EXPECT_EQ(b.begin(1, 3000), 2000u);
  EXPECT_EQ(b.begin(2, 3000), 3000u);
  // Timed again at the new cuts, the same speeds: balanced, nothing moves.
  const std::uint64_t version = b.version();
  EXPECT_FALSE(run_window(b, {1e-9, 2e-9}, 5000));
  EXPECT_EQ(b.version(), version);
}

TEST(ThreadBalance, SmallDifferencesMoveNothing) {
  ThreadBalance b(2);
  // 1% apart: the predicted gain (about 0.5%) is below kMinGain (1%).
  EXPECT_FALSE(run_window(b, {1.00e-9, 1.01e-9}, 5000));
  EXPECT_EQ(b.version(), 0u);
  EXPECT_EQ(b.begin(1, 1000), 500u);
}

TEST(ThreadBalance, AStallOfAFewStepsWeighsNothing) {
  ThreadBalance b(2);
  // Equal speeds, but thread 1 loses its core for a millisecond on a tenth of the steps: the
  // median of each thread's steps sees the speed, a sum would give thread 0 most of the work.
  bool moved = false;
  for (int step = 0; step < ThreadBalance::kWindow; ++step) {
    b.record(0, 5e-6, 5000);
    b.record(1, step % 10 == 0 ? 1e-3 : 5e-6, 5000);
    moved = b.adapt() || moved;
  }
  EXPECT_FALSE(moved);
}

TEST(ThreadBalance, AThreadWithoutTimingsMovesNothing) {
  ThreadBalance b(3);
  bool moved = false;
  for (int step = 0; step < ThreadBalance::kWindow; ++step) {
    b.record(0, 1e-6, 100);
    b.record(1, 9e-6, 100);  // thread 2: no work (a store smaller than the team)
    moved = b.adapt() || moved;
  }
  EXPECT_FALSE(moved);
}

TEST(ThreadBalance, SetSharesCutsInProportion) {
  ThreadBalance b(3);
  b.set_shares({1.0, 2.0, 1.0});
  EXPECT_EQ(b.begin(0, 400), 0u);
  EXPECT_EQ(b.begin(1, 400), 100u);
  EXPECT_EQ(b.begin(2, 400), 300u);
  EXPECT_EQ(b.begin(3, 400), 400u);
  EXPECT_EQ(b.version(), 1u);
  EXPECT_THROW(b.set_shares({1.0, 2.0}), std::invalid_argument);
  EXPECT_THROW(b.set_shares({1.0, 0.0, 1.0}), std::invalid_argument);
}

TEST(ThreadBalance, CutBeginTakesTheBalanceOnlyForItsThreadCount) {
  ThreadBalance b(2);
  b.set_shares({3.0, 1.0});
  EXPECT_EQ(cut_begin(&b, 2, 1, 400), 300u);
  EXPECT_EQ(cut_begin(&b, 3, 1, 400), 133u) << "a balance for 2 threads: even cuts for 3";
  EXPECT_EQ(cut_begin(nullptr, 2, 1, 400), 200u);
  EXPECT_EQ(cut_begin(nullptr, 2, 2, 400), 400u);
}
