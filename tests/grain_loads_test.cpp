// The grains' load records (grain_loads.h): fx, fy and moment read and write their slot of each
// record and nothing else (the fourth stays zero), follow their records through copies, moves
// and growth, and each register width's reader gives each grain's three loads in its lane.
#include "grain_loads.h"

#include <gtest/gtest.h>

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
double value(std::size_t i, std::size_t k) { return 100.0 * i + k + 0.5; }

GrainLoadFields numbered(std::size_t n) {
  GrainLoadFields g;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = 0; k < kLoadRecordDoubles; ++k)
      g.load_records.push_back(k == load_zero ? 0.0 : value(i, k));
  g.point_load_fields();
  return g;
}

}  // namespace

TEST(GrainLoads, EachLoadIsItsSlotOfEveryRecord) {
  static_assert(load_fx == 0 && load_fy == 1 && load_moment == 2 && load_zero == 3);
  GrainLoadFields g = numbered(5);
  ASSERT_EQ(g.fx.size(), 5u);
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(g.fx[i], value(i, load_fx));
    EXPECT_EQ(g.fy[i], value(i, load_fy));
    EXPECT_EQ(g.moment[i], value(i, load_moment));
  }
  g.fy[2] = -7.0;
  g.moment[4] += 1.0;
  const std::vector<double> want{value(2, 0), -7.0, value(2, 2), 0.0};
  EXPECT_EQ(std::vector<double>(g.load_records.begin() + 8, g.load_records.begin() + 12), want);
  EXPECT_EQ(g.load_records[4 * 4 + load_moment], value(4, load_moment) + 1.0);
  EXPECT_EQ(g.load_records[4 * 4 + load_zero], 0.0);
}

TEST(GrainLoads, LoadsFollowTheirOwnRecordsThroughCopiesAndMoves) {
  const GrainLoadFields original = numbered(3);
  GrainLoadFields copy = original;
  copy.fx[0] = -1.0;
  EXPECT_EQ(original.fx[0], value(0, load_fx)) << "a copy writes its own records";
  GrainLoadFields moved = std::move(copy);
  EXPECT_EQ(moved.fx[0], -1.0);
  EXPECT_EQ(moved.moment[2], value(2, load_moment));
  GrainLoadFields assigned;
  assigned = moved;
  assigned.fy[1] = 3.0;
  EXPECT_EQ(moved.fy[1], value(1, load_fy));
  EXPECT_EQ(assigned.fy.size(), 3u);
}

TEST(GrainLoads, GrainsAddZeroLoadsAndClearAndAssignThem) {
  Grains g;
  for (std::size_t i = 0; i < 1000; ++i) g.add({0.01 * i, 0.0}, 0.005, {1.0, 1e-5});
  ASSERT_EQ(g.load_records.size(), kLoadRecordDoubles * 1000);
  g.fx[999] = 2.0;
  g.moment[0] = -3.0;
  g.reserve(5000);
  EXPECT_EQ(g.fx[999], 2.0) << "the loads still read their records after a reserve";
  g.clear_loads();
  for (double v : g.load_records) ASSERT_EQ(bits(v), bits(0.0));
  std::vector<double> fx(1000), fy(1000), moment(1000);
  for (std::size_t i = 0; i < 1000; ++i) fx[i] = i, fy[i] = -1.0 * i, moment[i] = 0.5 * i;
  g.assign_loads(fx, fy, moment);
  EXPECT_EQ(g.fx.values(), fx);
  EXPECT_EQ(g.fy.values(), fy);
  EXPECT_EQ(g.moment.values(), moment);
  for (std::size_t i = 0; i < 1000; ++i) ASSERT_EQ(bits(g.load_records[4 * i + load_zero]), 0u);
  EXPECT_THROW(g.assign_loads(fx, fy, std::vector<double>(3)), std::invalid_argument);
}

// Each width's reader (the builds' registers of 8, 4 and 2 doubles): lane l holds record l's
// fx, fy and moment, bit for bit (a -0 stays -0).
template <int kWidth>
void expect_loads_of_records() {
  SCOPED_TRACE("width " + std::to_string(kWidth));
  alignas(64) double records[kLoadRecordDoubles * kWidth];
  for (int l = 0; l < kWidth; ++l)
    for (int k = 0; k < 3; ++k) records[4 * l + k] = (l == 1 && k == 2) ? -0.0 : 10.0 * k + l;
  for (int l = 0; l < kWidth; ++l) records[4 * l + load_zero] = 0.0;
  FieldVector<kWidth> fx, fy, moment;
  load_contact_loads<kWidth>(records, fx, fy, moment);
  for (int l = 0; l < kWidth; ++l) {
    EXPECT_EQ(bits(fx[l]), bits(records[4 * l + load_fx])) << l;
    EXPECT_EQ(bits(fy[l]), bits(records[4 * l + load_fy])) << l;
    EXPECT_EQ(bits(moment[l]), bits(records[4 * l + load_moment])) << l;
  }
}

TEST(GrainLoads, LoadsOfRecordsForEachRegisterWidth) {
  expect_loads_of_records<8>();
  expect_loads_of_records<4>();
  expect_loads_of_records<2>();
}
