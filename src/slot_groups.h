// Slots grouped by the grain they load, for the passes that add a shared grain's loads in a
// fixed order whatever the thread count (the force pass, the stability estimate).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace rolldem {

// A counting sort: slot s (0 .. n_slots - 1, numbered in the order its loads are to be added)
// belongs to group group_of(s) (0 .. n_groups - 1). Afterwards group g's slots are
// slots[offsets[g] .. offsets[g + 1]), ascending.
template <class GroupOf>
void group_slots(std::size_t n_groups, std::size_t n_slots, const GroupOf& group_of,
                 std::vector<std::uint32_t>& offsets, std::vector<std::uint32_t>& slots) {
  offsets.assign(n_groups + 1, 0);
  for (std::size_t s = 0; s < n_slots; ++s) ++offsets[group_of(s) + 1];
  for (std::size_t g = 0; g < n_groups; ++g) offsets[g + 1] += offsets[g];
  slots.resize(n_slots);
  // offsets[g] serves as group g's cursor, ending at the start of g + 1; shifted back after.
  for (std::size_t s = 0; s < n_slots; ++s)
    slots[offsets[group_of(s)]++] = static_cast<std::uint32_t>(s);
  for (std::size_t g = n_groups; g > 0; --g) offsets[g] = offsets[g - 1];
  offsets[0] = 0;
}

}  // namespace rolldem
