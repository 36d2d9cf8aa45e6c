// The six fields a grain-grain contact reads of each grain (x, y, vx, vy, omega, r) as one
// 64-byte record a grain, two slots unused: the AVX-512 kernel (contact_batch.cpp) loads a full
// batch's 16 A and 16 B records whole and transposes them in registers, where it otherwise
// gathers six fields from six arrays a grain. The arrays stay the state of record; the records
// are a copy the broad phase's box test writes at the start of every step (BroadPhase::update),
// so nothing that moves a grain between steps can leave them stale. Measured (docs/benchmarks.md,
// session 22), the same bits: 990 grains 6-7% faster, the dense panel (4950) 4-7% (6% on 2
// threads), 9941 grains 4%; at 1e5 nothing, and at 1e6 4-5% only with no software prefetch.
#pragma once

#include <cstddef>
#include <cstdint>

#include "grains.h"
#include "simd_level.h"

namespace rolldem {

constexpr std::size_t kGrainRecordDoubles = 8;  // x, y, vx, vy, omega, r, 0, 0
constexpr std::size_t kGrainRecordBytes = kGrainRecordDoubles * sizeof(double);

// The fields a record copies, in its order.
struct GrainFields {
  const double *x, *y, *vx, *vy, *omega, *r;  // m, m, m/s, m/s, rad/s, m
};
inline GrainFields grain_fields(const Grains& g) {
  return {g.x.data(), g.y.data(), g.vx.data(), g.vy.data(), g.omega.data(), g.r.data()};
}

// Grains up to which a simulation writes records: beyond, they gain nothing (above), and their
// 64 B a grain would take the 1e6 panel over its memory budget (420 B/grain against 355).
constexpr std::size_t kGrainRecordsUpTo = 32768;

// Whether records pay for `grains` grains with the fast path's build for `level`: only the
// AVX-512 one reads them.
inline bool grain_records_pay(SimdLevel level, std::size_t grains) {
  return resolve_simd_level(level) == SimdLevel::avx512 && grains <= kGrainRecordsUpTo;
}

// Writes the records of grains [begin, end) into `records` (kGrainRecordDoubles a grain, from
// grain 0), in the build `level` (the AVX-512 one transposes eight grains' fields in registers
// and stores eight whole records; the others copy field by field). Every build writes the same.
void write_grain_records(SimdLevel level, const GrainFields& fields, std::size_t begin,
                         std::size_t end, double* records);

// The 8 x 8 transpose of doubles, in[k][l] -> out[l][k], in three rounds of two-vector shuffles
// (pairs, then pairs of pairs, then halves). Its own inverse: it turns eight records into eight
// fields (the kernel) and eight fields into eight records (write_grain_records). Vector values
// never cross a call that is not inlined (the builds pass them differently), hence always_inline.
typedef double EightDoubles __attribute__((vector_size(64)));
typedef std::int64_t EightIndices __attribute__((vector_size(64)));
[[gnu::always_inline]] inline void transpose8(const EightDoubles (&in)[8], EightDoubles (&out)[8]) {
  const EightIndices lo = {0, 8, 2, 10, 4, 12, 6, 14}, hi = {1, 9, 3, 11, 5, 13, 7, 15};
  const EightIndices lo2 = {0, 1, 8, 9, 4, 5, 12, 13}, hi2 = {2, 3, 10, 11, 6, 7, 14, 15};
  const EightIndices lo4 = {0, 1, 2, 3, 8, 9, 10, 11}, hi4 = {4, 5, 6, 7, 12, 13, 14, 15};
  EightDoubles pairs[8], quads[8];
  for (int p = 0; p < 4; ++p) {
    pairs[2 * p] = __builtin_shuffle(in[2 * p], in[2 * p + 1], lo);
    pairs[2 * p + 1] = __builtin_shuffle(in[2 * p], in[2 * p + 1], hi);
  }
  for (int q = 0; q < 2; ++q)
    for (int s = 0; s < 2; ++s) {
      quads[4 * q + s] = __builtin_shuffle(pairs[4 * q + s], pairs[4 * q + 2 + s], lo2);
      quads[4 * q + 2 + s] = __builtin_shuffle(pairs[4 * q + s], pairs[4 * q + 2 + s], hi2);
    }
  for (int k = 0; k < 4; ++k) {
    out[k] = __builtin_shuffle(quads[k], quads[4 + k], lo4);
    out[k + 4] = __builtin_shuffle(quads[k], quads[4 + k], hi4);
  }
}

}  // namespace rolldem
