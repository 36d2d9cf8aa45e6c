// The grains' records (grain_records.h): the record fields read and write their slot of each
// record and nothing else, follow their records through copies, moves and growth, and the 8 x 8
// transpose turns records into fields and back.
#include "grain_records.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <iterator>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "grains.h"
#include "state_digest.h"

using namespace rolldem;
using rolldem::testing_support::bits;

namespace {

// Grain i's value in slot k, distinct for every grain and slot.
double value(std::size_t i, std::size_t k) { return 1000.0 * i + k + 0.25; }

GrainRecordFields numbered(std::size_t n) {
  GrainRecordFields g;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = 0; k < kGrainRecordDoubles; ++k) g.records.push_back(value(i, k));
  g.point_fields();
  return g;
}

// The eight fields of `g` as arrays, slot by slot.
std::vector<std::vector<double>> fields_of(const GrainRecordFields& g) {
  return {g.x.values(),     g.y.values(), g.vx.values(),    g.vy.values(),
          g.omega.values(), g.r.values(), g.theta.values(), g.m.values()};
}

}  // namespace

TEST(GrainRecords, EachFieldIsItsSlotOfEveryRecord) {
  static_assert(slot_x == 0 && slot_y == 1 && slot_vx == 2 && slot_vy == 3 && slot_omega == 4 &&
                slot_r == 5 && slot_theta == 6 && slot_m == 7);
  const GrainRecordFields g = numbered(5);
  const std::vector<std::vector<double>> fields = fields_of(g);
  for (std::size_t k = 0; k < kGrainRecordDoubles; ++k) {
    ASSERT_EQ(fields[k].size(), 5u);
    for (std::size_t i = 0; i < 5; ++i) EXPECT_EQ(fields[k][i], value(i, k)) << i << ", " << k;
  }
  EXPECT_EQ(g.omega[3], value(3, slot_omega));
  EXPECT_EQ(g.m.back(), value(4, slot_m));
  EXPECT_EQ(*std::max_element(g.r.begin(), g.r.end()), value(4, slot_r));
  EXPECT_EQ(g.theta.end() - g.theta.begin(), 5);
  EXPECT_FALSE(g.x.empty());
  EXPECT_TRUE(GrainRecordFields{}.x.empty());
}

TEST(GrainRecords, WritingAFieldChangesItsSlotOnly) {
  GrainRecordFields g = numbered(4);
  g.vy[2] = -7.5;
  std::fill(g.omega.begin(), g.omega.end(), 3.0);
  g.r = {1.0, 2.0, 3.0, 4.0};
  for (std::size_t i = 0; i < 4; ++i)
    for (std::size_t k = 0; k < kGrainRecordDoubles; ++k) {
      const double got = g.records[kGrainRecordDoubles * i + k];
      const double want = k == slot_vy && i == 2 ? -7.5
                          : k == slot_omega      ? 3.0
                          : k == slot_r          ? 1.0 + i
                                                 : value(i, k);
      EXPECT_EQ(got, want) << "grain " << i << " slot " << k;
    }
  EXPECT_THROW((g.x = {1.0, 2.0}), std::invalid_argument);
  EXPECT_EQ(g.x[0], value(0, slot_x)) << "a refused list changes nothing";
}

TEST(GrainRecords, FieldsFollowTheirOwnRecordsThroughCopiesAndMoves) {
  const GrainRecordFields original = numbered(3);
  GrainRecordFields copy = original;
  copy.x[1] = -1.0;
  EXPECT_EQ(original.x[1], value(1, slot_x)) << "the copy's fields read the copy";
  EXPECT_EQ(copy.x[1], -1.0);
  GrainRecordFields assigned = numbered(1);
  assigned = copy;
  assigned.y[2] = -2.0;
  EXPECT_EQ(copy.y[2], value(2, slot_y));
  ASSERT_EQ(assigned.y.size(), 3u);
  EXPECT_EQ(assigned.x[1], -1.0);
  GrainRecordFields moved = std::move(copy);
  EXPECT_EQ(moved.x[1], -1.0);
  EXPECT_EQ(moved.m[2], value(2, slot_m));
  EXPECT_EQ(copy.x.size(), copy.records.size() / kGrainRecordDoubles)  // NOLINT: moved from
      << "a moved-from object's fields count its own records";
  GrainRecordFields move_assigned;
  move_assigned = std::move(moved);
  EXPECT_EQ(move_assigned.x[1], -1.0);
  EXPECT_EQ(move_assigned.r.size(), 3u);
}

TEST(GrainRecords, GrainsAddRecordsInSlotOrderAndKeepTheirFieldsAsTheyGrow) {
  Grains g;
  for (std::size_t i = 0; i < 1000; ++i)  // many reallocations of the records
    g.add({0.01 * i, -0.02 * i}, 0.005 + 1e-6 * i, {2.0 + i, 3.0 + i});
  ASSERT_EQ(g.size(), 1000u);
  ASSERT_EQ(g.records.size(), kGrainRecordDoubles * 1000);
  for (std::size_t i = 0; i < 1000; i += 111) {
    const double* record = g.records.data() + kGrainRecordDoubles * i;
    const double want[kGrainRecordDoubles] = {0.01 * i, -0.02 * i,        0.0, 0.0,
                                              0.0,      0.005 + 1e-6 * i, 0.0, 2.0 + i};
    for (std::size_t k = 0; k < kGrainRecordDoubles; ++k)
      EXPECT_EQ(bits(record[k]), bits(want[k])) << "grain " << i << " slot " << k;
    EXPECT_EQ(g.x[i], 0.01 * i);
    EXPECT_EQ(g.m[i], 2.0 + i);
    EXPECT_EQ(g.I[i], 3.0 + i);
  }
  g.reserve(5000);
  EXPECT_EQ(g.r[999], 0.005 + 1e-6 * 999) << "fields still read the records after a reserve";
  EXPECT_EQ(g.x.size(), 1000u);
}

TEST(GrainRecords, AssignRecordsTakesEightArraysOfOneLength) {
  Grains g;
  const std::vector<double> x{1, 2}, y{3, 4}, vx{5, 6}, vy{7, 8}, omega{9, 10}, r{11, 12},
      theta{13, 14}, m{15, 16};
  g.assign_records(x, y, vx, vy, omega, r, theta, m);
  ASSERT_EQ(g.x.size(), 2u);
  const std::vector<std::vector<double>> want{x, y, vx, vy, omega, r, theta, m};
  EXPECT_EQ(fields_of(g), want);
  EXPECT_THROW(g.assign_records(x, y, vx, vy, omega, r, theta, std::vector<double>{1.0}),
               std::invalid_argument);
}

// Each width's fields (the builds' registers of 8, 4 and 2 doubles): fields[k][l] is slot k
// of record l, and store_fields writes back exactly the records load_fields read.
template <int kWidth>
void expect_fields_of_records_and_back() {
  SCOPED_TRACE("width " + std::to_string(kWidth));
  alignas(64) double records[8 * kWidth], back[8 * kWidth];
  for (int l = 0; l < kWidth; ++l)
    for (int k = 0; k < 8; ++k) records[8 * l + k] = 10.0 * k + l;
  FieldVector<kWidth> fields[8];
  load_fields<kWidth>(records, fields);
  for (int k = 0; k < 8; ++k)
    for (int l = 0; l < kWidth; ++l) EXPECT_EQ(fields[k][l], 10.0 * k + l) << k << ", " << l;
  std::fill(std::begin(back), std::end(back), -1.0);
  store_fields<kWidth>(back, fields);
  for (int e = 0; e < 8 * kWidth; ++e) EXPECT_EQ(back[e], records[e]) << e;
}

TEST(GrainRecords, FieldsOfRecordsAndBackForEachRegisterWidth) {
  expect_fields_of_records_and_back<8>();
  expect_fields_of_records_and_back<4>();
  expect_fields_of_records_and_back<2>();
}

TEST(GrainRecords, WriteAccessToABoxFieldMarksThePositionsTouched) {
  GrainRecordFields g = numbered(3);
  EXPECT_TRUE(g.positions_touched) << "new records: never tested";
  const auto fresh = [&] {
    g.positions_touched = false;
    return &g;
  };
  const GrainRecordFields& read = g;
  fresh();
  double sum = read.x[0] + read.y[1] + read.r[2] + *read.x.begin() + read.r.back();
  for (double v : read.y) sum += v;
  EXPECT_FALSE(g.positions_touched) << "reading marks nothing (" << sum << ")";
  fresh()->vx[1] = 2.0;
  fresh()->omega[0] = 1.0;
  fresh()->theta[2] = 3.0;
  g.m = {1.0, 2.0, 3.0};
  EXPECT_FALSE(g.positions_touched) << "velocities, spin, rotation and mass are not the box's";
  fresh()->x[0] = 1.0;
  EXPECT_TRUE(g.positions_touched);
  fresh()->y[2] += 1.0;
  EXPECT_TRUE(g.positions_touched);
  fresh();
  std::fill(g.r.begin(), g.r.end(), 0.1);
  EXPECT_TRUE(g.positions_touched);
  fresh()->x = {0.0, 0.0, 0.0};
  EXPECT_TRUE(g.positions_touched);
  fresh();
  GrainRecordFields copy = g;
  EXPECT_TRUE(copy.positions_touched) << "a copy's records are new ones";
}
