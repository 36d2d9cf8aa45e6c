// The grains' loads of a step (fx, fy in N, moment in N m) as one 32-byte record a grain, the
// state of record for them (Grains holds them; each reads and writes like an array through a
// RecordField, grain_records.h). The force pass adds a contact's three loads onto a grain as one
// vector, a load, an add and a store where the loads as three arrays took three of each (its
// scatter was bound by those loads and stores); the leapfrog reads as many grains' records as a
// register holds doubles and transposes them (load_contact_loads). The fourth slot is always
// zero: the vector adds add zeros there. Measured (docs/benchmarks.md, session 27).
#pragma once

#include <cstddef>
#include <utility>

#include "aligned_vector.h"
#include "grain_records.h"

namespace rolldem {

// A load record's slots.
enum LoadSlot : std::size_t {
  load_fx = 0,      // N
  load_fy = 1,      // N
  load_moment = 2,  // N m
  load_zero = 3,    // always 0
};
constexpr std::size_t kLoadRecordDoubles = 4;

// The load records (kLoadRecordDoubles a grain, four a cache line: aligned_vector.h) and the
// fields that read them, copied and moved as one (as GrainRecordFields). Whatever changes
// `load_records` calls point_load_fields() after.
struct GrainLoadFields {
  AlignedVector<double> load_records;
  // No box fields (their slots' numbers are x's, y's and vx's in a grain record).
  RecordField<load_fx, kLoadRecordDoubles, false> fx;          // N
  RecordField<load_fy, kLoadRecordDoubles, false> fy;          // N
  RecordField<load_moment, kLoadRecordDoubles, false> moment;  // N m

  GrainLoadFields() { point_load_fields(); }
  GrainLoadFields(const GrainLoadFields& other) : load_records(other.load_records) {
    point_load_fields();
  }
  GrainLoadFields(GrainLoadFields&& other) noexcept : load_records(std::move(other.load_records)) {
    point_load_fields();
    other.point_load_fields();
  }
  GrainLoadFields& operator=(const GrainLoadFields& other) {
    load_records = other.load_records;
    point_load_fields();
    return *this;
  }
  GrainLoadFields& operator=(GrainLoadFields&& other) noexcept {
    load_records = std::move(other.load_records);
    point_load_fields();
    other.point_load_fields();
    return *this;
  }
  void point_load_fields() {
    const std::size_t n = load_records.size() / kLoadRecordDoubles;
    double* const at = load_records.data();
    fx.point_at(at, n, nullptr), fy.point_at(at, n, nullptr), moment.point_at(at, n, nullptr);
  }
};

// fx, fy and moment of the kWidth consecutive load records at `records` (the leapfrog's), one
// vector of kWidth doubles each: four records by a 4 x 4 transpose, eight by two, two by the
// 2 x 2 transposes of their halves.
template <int kWidth>
[[gnu::always_inline]] inline void load_contact_loads(const double* records,
                                                      FieldVector<kWidth>& fx,
                                                      FieldVector<kWidth>& fy,
                                                      FieldVector<kWidth>& moment) {
  if constexpr (kWidth == 2) {
    FieldVector<2> force0, force1, turn0, turn1;
    load_vector(records, force0);
    load_vector(records + 4, force1);
    load_vector(records + 2, turn0);
    load_vector(records + 6, turn1);
    transpose2(force0, force1);
    transpose2(turn0, turn1);
    fx = force0, fy = force1, moment = turn0;
  } else {
    FieldVector<4> quarter[kWidth / 4][4];
#pragma GCC unroll 2
    for (int h = 0; h < kWidth / 4; ++h) {
#pragma GCC unroll 4
      for (int k = 0; k < 4; ++k) load_vector(records + 4 * (4 * h + k), quarter[h][k]);
      transpose4(quarter[h]);
    }
    if constexpr (kWidth == 4) {
      fx = quarter[0][0], fy = quarter[0][1], moment = quarter[0][2];
    } else {
      fx = __builtin_shufflevector(quarter[0][0], quarter[1][0], 0, 1, 2, 3, 4, 5, 6, 7);
      fy = __builtin_shufflevector(quarter[0][1], quarter[1][1], 0, 1, 2, 3, 4, 5, 6, 7);
      moment = __builtin_shufflevector(quarter[0][2], quarter[1][2], 0, 1, 2, 3, 4, 5, 6, 7);
    }
  }
}

}  // namespace rolldem
