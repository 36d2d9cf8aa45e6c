// rolldem-study two-body's pieces (tools/study/two_body.h, two_body_box2d.h): the CSV row, the
// fitted order of convergence, and one run of each engine against its closed form.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "two_body.h"
#include "two_body_box2d.h"

using namespace rolldem;

namespace {
const TwoBodyRow* find(const std::vector<TwoBodyRow>& rows, const std::string& case_name,
                       const std::string& engine) {
  for (const TwoBodyRow& r : rows)
    if (r.case_name == case_name && r.engine == engine) return &r;
  return nullptr;
}
}  // namespace

TEST(TwoBodyStudy, CsvLineHasTheHeadersColumns) {
  TwoBodyRow r;
  r.case_name = "restitution";
  r.engine = "leapfrog";
  r.note = "a note";
  const std::string header = kTwoBodyCsvHeader, line = two_body_csv_line(r);
  EXPECT_EQ(std::count(line.begin(), line.end(), ','), std::count(header.begin(), header.end(), ','));
  EXPECT_EQ(line.rfind("restitution,leapfrog,", 0), 0u);
}

TEST(TwoBodyStudy, OrderIsTheLogLogSlopeOfTheEnvelopeOverUsablePoints) {
  std::vector<TwoBodyRow> rows;
  for (double dt : {1e-6, 2e-6, 4e-6, 8e-6}) {
    TwoBodyRow r;
    r.case_name = "contact-time";
    r.engine = "euler";
    r.dt = dt;
    r.rel_error = 3.0 * dt * dt * 1e6;  // second order
    rows.push_back(r);
  }
  TwoBodyRow noted = rows.back();  // left out: a note, a NaN, an error at the rounding floor
  noted.dt = 16e-6;
  noted.rel_error = 1.0;
  noted.note = "unstable (non-finite state)";
  rows.push_back(noted);
  TwoBodyRow nan_row = rows.front();
  nan_row.rel_error = NAN;
  rows.push_back(nan_row);
  TwoBodyRow other_phase = rows.front();  // a smaller error at the same dt: the envelope keeps the larger
  other_phase.gap_phase = 0.5;
  other_phase.rel_error *= 0.1;
  rows.push_back(other_phase);
  TwoBodyRow floor_row = rows.front();
  floor_row.dt = 1e-9;
  floor_row.rel_error = 1e-13;
  rows.push_back(floor_row);
  const std::vector<ConvergenceOrder> orders = convergence_orders(rows);
  ASSERT_EQ(orders.size(), 1u);
  EXPECT_NEAR(orders[0].order, 2.0, 1e-12);
  EXPECT_EQ(orders[0].points, 4);
  EXPECT_DOUBLE_EQ(orders[0].error_at_largest_dt, 3.0 * 64e-12 * 1e6);
}

TEST(TwoBodyStudy, LeapfrogImpactApproachesTheClosedFormAndEulerGainsEnergy) {
  const std::vector<TwoBodyRow> fine = run_two_body(TwoBodyFamily::impact, Integrator::leapfrog, 0.05);
  const TwoBodyRow* e = find(fine, "restitution", "leapfrog");
  const TwoBodyRow* t = find(fine, "contact-time", "leapfrog");
  ASSERT_TRUE(e && t);
  EXPECT_TRUE(e->note.empty()) << e->note;
  EXPECT_LT(e->rel_error, 0.01);
  EXPECT_LT(t->rel_error, 0.01);
  EXPECT_NEAR(e->dt_over_critical, 0.05, 1e-12);
  // Forward Euler's spring gains energy at every step: it rebounds faster than it came in.
  const std::vector<TwoBodyRow> coarse = run_two_body(TwoBodyFamily::impact, Integrator::euler, 0.4);
  const TwoBodyRow* euler = find(coarse, "restitution", "euler");
  ASSERT_TRUE(euler);
  EXPECT_GT(euler->measured, 1.0);
}

TEST(TwoBodyStudy, RollingStopDistanceWithinItsStepError) {
  // The stored velocity is v^{-1/2} = v0 (the pair lab's start), which shifts the stop by
  // about a dt / 2 x t_stop: relative dt / t_stop.
  const std::vector<TwoBodyRow> rows = run_two_body(TwoBodyFamily::rolling, Integrator::leapfrog, 0.4);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_TRUE(rows[0].note.empty()) << rows[0].note;
  EXPECT_LT(rows[0].rel_error, 1e-3);
}

TEST(TwoBodyStudy, Box2dBouncesOnlyAboveItsRestitutionThreshold) {
  const std::vector<TwoBodyRow> rows = run_box2d_two_body(1e-3);
  const TwoBodyRow* plastic = find(rows, "restitution", "box2d");
  const TwoBodyRow* bounced = find(rows, "restitution", "box2d-threshold-0");
  ASSERT_TRUE(plastic && bounced);
  EXPECT_EQ(plastic->measured, 0.0);  // 0.4 m/s < restitutionThreshold 1 m/s
  EXPECT_NEAR(bounced->measured, bounced->closed_form, 1e-6);
  const TwoBodyRow* rolling = find(rows, "roll-stop-distance", "box2d");
  ASSERT_TRUE(rolling);
  EXPECT_GT(rolling->rel_error, 1.0) << "no rolling resistance: far beyond the stop distance";
}
