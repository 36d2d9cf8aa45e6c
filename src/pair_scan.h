// One read of a sorted pair list for the force pass's layout (force_pass.cpp): how far each run
// of pairs reaches into the grains, and where the wall pairs are.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "pair_key.h"
#include "simd_level.h"

namespace rolldem {

// For `keys` in runs of `run` pairs (1 to kMaxRun; the last may be short): reach[r] = 1 + the highest grain
// that run r or any before it touches (a grain pair's B > A; a wall pair's grain is its A),
// and `walls` the positions of the wall pairs, ascending. The avx512 build reads eight keys a
// vector (scalar, the layout's read of the main job's 15500 pairs took 11-17 us of its 15-18);
// the others read them one at a time. Every build gives the same answers.
constexpr std::size_t kMaxRun = 1024;
void scan_pair_runs(SimdLevel level, const PairList& keys, std::size_t run,
                    std::vector<std::uint32_t>& reach, std::vector<std::uint32_t>& walls);

}  // namespace rolldem
