// PairKey (pair_key.h): the order the pair lists and contact stores keep (by grain A, then B,
// a wall after every grain of the same A) and the wall code in B's high bit.
#include "pair_key.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

using namespace rolldem;

TEST(PairKey, SortsByAThenBWithWallsAfterTheGrains) {
  const PairKey grain_low{3, 4}, grain_high{3, 9}, wall_0{3, PairKey::wall_bit | 0},
      wall_2{3, PairKey::wall_bit | 2}, next_a{4, 5};
  std::vector<PairKey> keys = {next_a, wall_2, grain_high, wall_0, grain_low};
  std::sort(keys.begin(), keys.end());
  const std::vector<PairKey> want = {grain_low, grain_high, wall_0, wall_2, next_a};
  EXPECT_EQ(keys, want);
  // A larger B never outranks a larger A: the order is A's first.
  EXPECT_TRUE((PairKey{1, 0xffffffffu}) < (PairKey{2, 0}));
  EXPECT_FALSE((PairKey{2, 0}) < (PairKey{1, 0xffffffffu}));
  EXPECT_FALSE(grain_low < grain_low);
}

TEST(PairKey, AWallIsItsIndexUnderTheHighBit) {
  const PairKey wall{7, PairKey::wall_bit | 5};
  EXPECT_TRUE(wall.is_wall());
  EXPECT_EQ(wall.wall_index(), 5u);
  const PairKey grains{7, 0x7fffffffu};  // the largest grain index
  EXPECT_FALSE(grains.is_wall());
  EXPECT_EQ(wall.packed(), (std::uint64_t{7} << 32) | 0x80000005u);
  EXPECT_EQ((PairKey{7, 5}), (PairKey{7, 5}));
  EXPECT_FALSE((PairKey{7, 5}) == wall);
  EXPECT_FALSE((PairKey{6, 5}) == (PairKey{7, 5}));
}
