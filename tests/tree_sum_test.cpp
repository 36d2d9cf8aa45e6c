// The fixed order of tree_sum8 (tree_sum.h), on which the energy sums' bits rest whatever the
// build. Terms of 1e17 (a unit in the last place of 16) swallow a 1 added to them, so the sums
// below come out right only if the big terms meet their opposites first.
#include "tree_sum.h"

#include <gtest/gtest.h>

#include <array>

using namespace rolldem;

TEST(TreeSum8, AddsSlotKWithKPlus4ThenKPlus2ThenThePair) {
  // First level: slot k with k + 4. Slots 0 and 4 cancel; paired 0 with 1 instead, the 1 is lost.
  const std::array<double, 8> first = {1e17, 1.0, 1.0, 1.0, -1e17, 1.0, 1.0, 1.0};
  EXPECT_EQ(tree_sum8(first), 6.0);
  // Second level: sum k with sum k + 2 (sums 0 and 2 cancel, 1 and 3 make 2); paired 0 with 1
  // the result would be 0, and left to right 1.
  const std::array<double, 8> second = {1e17, 1.0, -1e17, 1.0, 0.0, 0.0, 0.0, 0.0};
  EXPECT_EQ(tree_sum8(second), 2.0);
  double left_to_right = 0.0;
  for (double x : second) left_to_right += x;
  EXPECT_EQ(left_to_right, 1.0) << "the terms do tell the orders apart";
}
