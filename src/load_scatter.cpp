#include "load_scatter.h"

namespace rolldem {

namespace {

// A body's loads from one contact, or a grain's sums, in vectors of kWidth doubles: the load
// record's four slots in one vector (kWidth 4, the AVX2 and AVX-512 builds), or in two, (fx, fy)
// and (moment, 0) (kWidth 2, the SSE2 build, whose registers hold two doubles).
template <int kWidth>
struct LoadParts {
  static constexpr int kParts = kLoadRecordDoubles / kWidth;
  FieldVector<kWidth> part[kParts];

  void load(const double* record) {
#pragma GCC unroll 2
    for (int p = 0; p < kParts; ++p) load_vector(record + kWidth * p, part[p]);
  }
  void store(double* record) const {
#pragma GCC unroll 2
    for (int p = 0; p < kParts; ++p) store_vector(record + kWidth * p, part[p]);
  }
  void add(const LoadParts& on) {
#pragma GCC unroll 2
    for (int p = 0; p < kParts; ++p) part[p] += on.part[p];
  }
};

// Lanes s0 .. s0 + kLanesAtOnce - 1 of one side's loads (ContactBatch's fx, fy and moment
// arrays) as load parts, one a lane: four lanes' three values and a zero by a 4 x 4 transpose;
// two lanes' (fx, fy) and (moment, 0) by 2 x 2 ones.
template <int kWidth>
constexpr int kLanesAtOnce = kWidth;
template <int kWidth>
[[gnu::always_inline]] inline void lane_loads(const double* fx, const double* fy,
                                              const double* moment, std::size_t s0,
                                              LoadParts<kWidth> (&out)[kLanesAtOnce<kWidth>]) {
  if constexpr (kWidth == 4) {
    FieldVector<4> rows[4];
    load_vector(fx + s0, rows[0]);
    load_vector(fy + s0, rows[1]);
    load_vector(moment + s0, rows[2]);
    rows[3] = FieldVector<4>{};
    transpose4(rows);
#pragma GCC unroll 4
    for (int k = 0; k < 4; ++k) out[k].part[0] = rows[k];
  } else {
    FieldVector<2> x, y, m, zero{};
    load_vector(fx + s0, x);
    load_vector(fy + s0, y);
    load_vector(moment + s0, m);
    transpose2(x, y);     // (fx, fy) of each lane
    transpose2(m, zero);  // (moment, 0) of each lane
    out[0].part[0] = x, out[1].part[0] = y;
    out[0].part[1] = m, out[1].part[1] = zero;
  }
}

template <int kWidth, bool kWithApart>
[[gnu::always_inline]] inline ScatterCounts scatter(const PairKey* keys, std::size_t n,
                                                    const ContactBatch& lanes, double* records,
                                                    HeldLoads& held) {
  constexpr int kAtOnce = kLanesAtOnce<kWidth>;
  static_assert(ContactBatch::kLanes % kAtOnce == 0);
  // A's sums in registers for the batch.
  std::size_t held_grain = held.grain;
  LoadParts<kWidth> sums;
  sums.load(held.sums);
  ScatterCounts counts;
  for (std::size_t s0 = 0; s0 < n; s0 += kAtOnce) {
    LoadParts<kWidth> on_a[kAtOnce], on_b[kAtOnce];  // lanes past n read too, their values unused
    lane_loads<kWidth>(lanes.fa_x, lanes.fa_y, lanes.moment_a, s0, on_a);
    lane_loads<kWidth>(lanes.fb_x, lanes.fb_y, lanes.moment_b, s0, on_b);
#pragma GCC unroll 4
    for (int k = 0; k < kAtOnce; ++k) {
      const std::size_t s = s0 + k;
      if (s >= n) break;
      const PairKey key = keys[s];
      bool closed = true;
      if constexpr (kWithApart) {
        closed = lanes.status[s] == ContactBatch::fast;
        if (!closed) on_a[k] = on_b[k] = LoadParts<kWidth>{};
      }
      if (key.a != held_grain) {
        if (held_grain != HeldLoads::kNone) sums.store(records + kLoadRecordDoubles * held_grain);
        held_grain = key.a;
        sums.load(records + kLoadRecordDoubles * held_grain);
      }
      sums.add(on_a[k]);
      double* const b = records + kLoadRecordDoubles * key.b;
      LoadParts<kWidth> on_b_record;
      on_b_record.load(b);
      on_b_record.add(on_b[k]);
      on_b_record.store(b);
      counts.sliding += closed ? lanes.sliding[s] : 0;
      counts.active += closed;
    }
  }
  held.grain = held_grain;
  sums.store(held.sums);
  return counts;
}

template <bool kWithApart>
ScatterCounts scatter_baseline(const PairKey* keys, std::size_t n, const ContactBatch& lanes,
                               double* records, HeldLoads& held) {
  return scatter<2, kWithApart>(keys, n, lanes, records, held);
}
template <bool kWithApart>
ROLLDEM_BUILD_AVX2 ScatterCounts scatter_avx2(const PairKey* keys, std::size_t n,
                                              const ContactBatch& lanes, double* records,
                                              HeldLoads& held) {
  return scatter<4, kWithApart>(keys, n, lanes, records, held);
}
template <bool kWithApart>
ROLLDEM_BUILD_AVX512 ScatterCounts scatter_avx512(const PairKey* keys, std::size_t n,
                                                  const ContactBatch& lanes, double* records,
                                                  HeldLoads& held) {
  return scatter<4, kWithApart>(keys, n, lanes, records, held);
}

}  // namespace

PlainScatter plain_scatter(SimdLevel level, bool with_apart) {
  return with_apart ? build_for<PlainScatter>(level, scatter_baseline<true>, scatter_avx2<true>,
                                              scatter_avx512<true>)
                    : build_for<PlainScatter>(level, scatter_baseline<false>, scatter_avx2<false>,
                                              scatter_avx512<false>);
}

}  // namespace rolldem
