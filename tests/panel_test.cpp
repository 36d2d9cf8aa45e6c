// The panel scene: its geometry and boundaries as the paper states them, and a golden
// regression of a short S.G. run against a stored reference (tests/data/panel_golden.csv,
// tests/golden.h says how to regenerate it).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "golden.h"
#include "panel.h"
#include "state_digest.h"

using namespace rolldem;

namespace {

struct Built {
  Simulation sim{5e-4};
  Panel panel;
};

void build(Built& b, const PanelDef& def) { b.panel = build_panel(b.sim, def); }

}  // namespace

TEST(Panel, SmallGrainsGeometryAndBoundaries) {
  Built b;
  PanelDef def;
  build(b, def);
  EXPECT_EQ(b.sim.grains.size(), 4950u);
  EXPECT_NEAR(b.panel.width, 0.867, 0.0005);
  EXPECT_NEAR(b.panel.height, 0.50, 1e-9);
  // The long columns' end grains touch the plates: 50 on each.
  EXPECT_EQ(b.panel.top.size(), 50u);
  EXPECT_EQ(b.panel.bottom.size(), 50u);
  for (std::uint32_t i : b.panel.top) {
    EXPECT_EQ(b.sim.grains.held[i], hold_y);
    EXPECT_DOUBLE_EQ(b.sim.grains.vy[i], -def.rate);
  }
  for (std::uint32_t i : b.panel.bottom) EXPECT_EQ(b.sim.grains.vy[i], 0.0);
  EXPECT_EQ(b.sim.plates.contacts.size(), 100u);
  EXPECT_DOUBLE_EQ(b.sim.plates.mu, 0.5);
  // The plates are walls as well, the top one moving with the loading.
  ASSERT_EQ(b.sim.walls.size(), 2u);
  EXPECT_DOUBLE_EQ(b.sim.walls[b.panel.top_wall].velocity.y, -def.rate);
  EXPECT_DOUBLE_EQ(b.sim.wall_contact.mu_s, def.plate_mu);
}

TEST(Panel, LargeGrainsAndRowsOrientation) {
  Built large;
  PanelDef def;
  def.grains = PanelGrains::large;
  build(large, def);
  EXPECT_EQ(large.sim.grains.size(), 1225u);
  // 49 gaps of sqrt(3) r plus a diameter: 86.87 cm, the paper's "same profile".
  EXPECT_NEAR(large.panel.width, 49 * std::sqrt(3.0) * 0.010 + 0.020, 1e-9);
  Built rows;
  PanelDef r;
  r.rows_horizontal = true;
  build(rows, r);
  EXPECT_NEAR(rows.panel.width, 0.50, 1e-9);
  EXPECT_NEAR(rows.panel.height, 0.867, 0.0005);
  // Rows horizontal: a whole row of 50 rests on each plate.
  EXPECT_EQ(rows.panel.bottom.size(), 50u);
}

TEST(Panel, RollingCasesSwitchMechanismsOff) {
  EXPECT_FALSE(mechanisms_used(panel_contact(RollingCase::none)).rolling_force);
  EXPECT_FALSE(mechanisms_used(panel_contact(RollingCase::none)).rolling_moment);
  EXPECT_FALSE(mechanisms_used(panel_contact(RollingCase::A)).rolling_force);
  EXPECT_TRUE(mechanisms_used(panel_contact(RollingCase::A)).rolling_moment);
  EXPECT_EQ(panel_contact(RollingCase::B).k_r, 1e6);
  EXPECT_EQ(panel_contact(RollingCase::C).k_r, 1e8);
  EXPECT_EQ(panel_contact(RollingCase::C).k_theta, 2.5);
}

TEST(Panel, GoldenShortRun) {
  // S.G., case C, 2000 steps of 8e-7 s at 0.3 m/s (0.48 mm), c_theta clamped to 6.4e-4 as the
  // scene does at this dt. Compared: the top-plate load every 250 steps and every 97th grain's
  // final state, to 1e-9 relative (the run is deterministic; the tolerance only absorbs
  // different but valid compilers' contractions).
  Built b;
  PanelDef def;
  def.rate = 0.3;
  def.contact.c_theta = 6.4e-4;
  build(b, def);
  b.sim.dt = 8e-7;
  std::vector<double> values;
  for (int s = 1; s <= 2000; ++s) {
    b.sim.step();
    if (s % 250 == 0) values.push_back(panel_load(b.sim, b.panel));
  }
  const Grains& g = b.sim.grains;
  for (std::size_t i = 0; i < g.size(); i += 97)
    for (double v : {g.x[i], g.y[i], g.theta[i], g.vx[i], g.vy[i], g.omega[i]}) values.push_back(v);

  expect_matches_golden(values, "panel_golden.csv", 1e-9);
  EXPECT_GT(values[0], 0.0) << "the plate carries load";
}

TEST(Panel, SameBitsOnOneTwoAndThreeThreads) {
  // L.G., case C, to 0.3 mm: the plates' friction applied by the integrator's threads, each on
  // the grains it advances (Simulation::step), the force pass's blocks and the leapfrog's
  // chunks: the state (state_digest.h), the plates' loads step by step and all three plate
  // springs, bit for bit.
  using testing_support::Digest;
  using testing_support::Digests;
  const auto run = [](int threads, double* first_top_load) {
    Built b;
    PanelDef def;
    def.grains = PanelGrains::large;
    def.rate = 1.0;
    def.contact.c_theta = 2e-3;
    build(b, def);
    EXPECT_TRUE(plate_contacts_in_grain_order(b.sim.plates)) << "the threads' path";
    b.sim.threads = threads;
    b.sim.dt = 1e-6;
    Digest loads, springs;
    for (int s = 0; s < 300; ++s) {
      b.sim.step();
      if (s == 0) *first_top_load = b.sim.last_step().plate_load_top;
      loads.add(b.sim.last_step().plate_load_top);
      loads.add(b.sim.last_step().plate_load_bottom);
    }
    for (const PlateContact& c : b.sim.plates.contacts)
      for (double v : {c.spring, c.rolling_spring, c.moment_spring}) springs.add(v);
    Digests out = testing_support::digests(b.sim);
    out.emplace_back("plate loads, step by step", loads.value());
    out.emplace_back("plate springs, all three", springs.value());
    return out;
  };
  double top_load = 0.0;
  const Digests one = run(1, &top_load);
  ASSERT_GT(top_load, 0.0) << "the top plate carries load";
  for (int threads : {2, 3}) {
    const Digests got = run(threads, &top_load);
    ASSERT_EQ(got.size(), one.size());
    for (std::size_t k = 0; k < one.size(); ++k)
      EXPECT_EQ(got[k].second, one[k].second) << one[k].first << " differs with " << threads
                                              << " threads";
  }
}
