// The key of a candidate pair of bodies, in the order the pair lists and contact stores keep.
#pragma once

#include <cstdint>

#include "aligned_vector.h"

namespace rolldem {

// A candidate pair: a grain index, and either a larger grain index or a wall.
struct PairKey {
  std::uint32_t a = 0;
  std::uint32_t b = 0;  // grain index, or wall_bit | wall index
  static constexpr std::uint32_t wall_bit = 0x80000000u;
  bool is_wall() const { return (b & wall_bit) != 0; }
  std::uint32_t wall_index() const { return b & ~wall_bit; }
  std::uint64_t packed() const { return (std::uint64_t{a} << 32) | b; }
  friend bool operator==(PairKey l, PairKey r) { return l.a == r.a && l.b == r.b; }
  friend bool operator<(PairKey l, PairKey r) { return l.packed() < r.packed(); }
};

// A list of pairs (the store's keys, the broad phase's candidates), on a cache line
// (aligned_vector.h): the kernel loads a batch's 16 keys as two whole lines.
using PairList = AlignedVector<PairKey>;

}  // namespace rolldem
