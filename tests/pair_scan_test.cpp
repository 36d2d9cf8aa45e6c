// scan_pair_runs: every build against a plain reading of its definition, on random lists with
// wall pairs anywhere (runs and tails of every length modulo the vectors' 8).
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "pair_scan.h"

using namespace rolldem;

namespace {

void expect_scan(const PairList& keys, std::size_t run, const std::string& where) {
  std::vector<std::uint32_t> want_reach, want_walls;
  std::uint32_t reach = 0;
  for (std::size_t c = 0; c < keys.size(); ++c) {
    if (keys[c].is_wall()) want_walls.push_back(static_cast<std::uint32_t>(c));
    reach = std::max(reach, (keys[c].is_wall() ? keys[c].a : keys[c].b) + 1);
    if (c % run == run - 1 || c + 1 == keys.size()) want_reach.push_back(reach);
  }
  for (SimdLevel level : {SimdLevel::scalar, SimdLevel::baseline, SimdLevel::avx2,
                          SimdLevel::avx512, SimdLevel::best}) {
    if (!simd_level_supported(level)) continue;
    std::vector<std::uint32_t> got_reach{7, 7}, got_walls{7};  // stale contents, replaced
    scan_pair_runs(level, keys, run, got_reach, got_walls);
    EXPECT_EQ(got_reach, want_reach) << where << ", " << simd_level_name(level);
    EXPECT_EQ(got_walls, want_walls) << where << ", " << simd_level_name(level);
  }
}

}  // namespace

TEST(PairScan, EveryBuildAgainstTheDefinition) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int round = 0; round < 300; ++round) {
    // Sorted keys as the broad phase makes them: A ascending, a grain B above A or a wall.
    PairList keys;
    const double wall_share = round % 3 == 0 ? 0.5 : 0.02;
    const std::size_t n = static_cast<std::size_t>(unit(rng) * 700);
    for (std::uint32_t a = 0; keys.size() < n; a += 1 + static_cast<std::uint32_t>(rng() % 3)) {
      PairList of_a;
      for (int k = 0; k < 4; ++k)
        of_a.push_back(unit(rng) < wall_share
                           ? PairKey{a, PairKey::wall_bit | static_cast<std::uint32_t>(rng() % 5)}
                           : PairKey{a, a + 1 + static_cast<std::uint32_t>(rng() % 2000)});
      std::sort(of_a.begin(), of_a.end());
      of_a.erase(std::unique(of_a.begin(), of_a.end()), of_a.end());
      keys.insert(keys.end(), of_a.begin(), of_a.end());
    }
    const std::size_t run = 1 + rng() % 300;
    expect_scan(keys, run, "round " + std::to_string(round) + ", run " + std::to_string(run));
    if (testing::Test::HasFailure()) return;
  }
}

TEST(PairScan, EdgesOfTheRange) {
  expect_scan({}, 256, "no pairs");
  // A wall pair's grain is its A, even when A is the highest grain of the list; the largest
  // grain index a key can hold is below the wall bit.
  expect_scan({{0, 1}, {9, PairKey::wall_bit | 3}}, 256, "a wall pair's A");
  expect_scan({{0, PairKey::wall_bit - 1}, {5, PairKey::wall_bit}}, 1, "the largest grain");
  std::vector<std::uint32_t> reach, walls;
  EXPECT_THROW(scan_pair_runs(SimdLevel::best, {{0, 1}}, 0, reach, walls), std::invalid_argument);
  EXPECT_THROW(scan_pair_runs(SimdLevel::best, {{0, 1}}, kMaxRun + 1, reach, walls),
               std::invalid_argument);
}
