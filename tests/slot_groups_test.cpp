// group_slots (slot_groups.h): the counting sort that gives each shared grain its slots in the
// order their loads are added, whatever the thread count.
#include "slot_groups.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

using namespace rolldem;

TEST(GroupSlots, EachGroupHoldsItsSlotsAscendingAndEmptyGroupsAreEmpty) {
  // Slots 0..7 of groups 2, 0, 2, 3, 0, 2, 3, 0; group 1 and group 4 have none.
  const std::vector<std::size_t> group = {2, 0, 2, 3, 0, 2, 3, 0};
  std::vector<std::uint32_t> offsets = {99, 99}, slots = {42};  // stale contents replaced
  group_slots(
      5, group.size(), [&](std::size_t s) { return group[s]; }, offsets, slots);
  const std::vector<std::uint32_t> want_offsets = {0, 3, 3, 6, 8, 8};
  const std::vector<std::uint32_t> want_slots = {1, 4, 7, 0, 2, 5, 3, 6};
  EXPECT_EQ(offsets, want_offsets);
  EXPECT_EQ(slots, want_slots);
}

TEST(GroupSlots, NoSlots) {
  std::vector<std::uint32_t> offsets, slots = {1, 2};
  group_slots(
      3, 0, [](std::size_t) { return std::size_t{0}; }, offsets, slots);
  EXPECT_EQ(offsets, (std::vector<std::uint32_t>{0, 0, 0, 0}));
  EXPECT_TRUE(slots.empty());
}
