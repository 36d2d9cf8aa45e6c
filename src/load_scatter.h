// The force pass's plain scatter: a batch's contact loads onto the grains' load records
// (grain_loads.h), in store order, each contact's three loads on a body as one vector (fx, fy,
// moment, 0): onto A's sums, held while A stays the same (the store is sorted by A; a pair is
// never (a, a)) and stored when A changes, and onto B's record, a load, an add and a store of
// one vector (of two halves in the SSE2 build) where the loads as three arrays took three of
// each (the scatter was bound by those: docs/benchmarks.md, session 27). Every addition is the
// scalar one in each slot, in the same order, so the sums have the same bits in every build and
// as the force pass's own scatter (force_pass.cpp, for the batches this one does not take).
#pragma once

#include <cstddef>
#include <cstdint>

#include "contact_batch.h"
#include "grain_loads.h"
#include "pair_key.h"
#include "simd_level.h"

namespace rolldem {

// Grain A's loads since it became A (what its record held then, and its contacts' loads as A
// since: a load record's slots, N, N, N m, 0), and the grain; kNone: none held.
struct HeldLoads {
  static constexpr std::size_t kNone = ~std::size_t{0};
  std::size_t grain = kNone;
  double sums[kLoadRecordDoubles] = {};
};

// What a batch's plain scatter counted: its closed lanes, and the sliding ones among them.
struct ScatterCounts {
  std::size_t active = 0, sliding = 0;
};

// The loads of a batch's n lanes (contact s: keys[s]) onto A (`held`, and its record when A
// changes) and B (its record) in store order, for a batch whose lanes are all fast (the
// kernel's results) or, with_apart, fast or apart (an apart lane's loads as zeros, which change
// no sum: a sum of loads started from +0 is never -0), and that touches no grain shared between
// threads (no slots) and no wall. One entry a build (simd_level.h).
using PlainScatter = ScatterCounts (*)(const PairKey* keys, std::size_t n,
                                       const ContactBatch& lanes, double* records, HeldLoads& held);
PlainScatter plain_scatter(SimdLevel level, bool with_apart);

}  // namespace rolldem
