// The slope scene (scenes/slope.h): grain counts of the paper's two geometries, the boundaries,
// the footing's placement, settling, a short loaded run on a small slope, and its golden
// regression (tests/data/slope_golden.csv, tests/golden.h says how to regenerate it).
#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>

#include "golden.h"

#include "settle.h"
#include "slope.h"

using namespace rolldem;

namespace {

// A small slope of the landslide's material: b = H = 10 cm, L = 8 cm, a = 4 cm.
SlopeDef small_slope() {
  SlopeDef def = slope_paper_def(SlopeMode::landslide);
  def.b = def.H = 0.10;
  def.L = 0.08;
  def.a = 0.04;
  // c_theta as rolldem-slope clamps it at dt ~ 5e-6 s (Table II's 0.4 is far beyond the
  // explicit limit of the moment dashpot).
  def.contact.c_theta = 1e-4;
  return def;
}

// The toe of so small a slope keeps creeping outwards (the bottom row rolls): a looser ratio.
SettleOptions small_slope_settling() {
  SettleOptions settling;
  settling.kinetic_ratio = 1e-3;
  settling.max_steps = 20000;
  return settling;
}

}  // namespace

TEST(Slope, PaperGeometriesGrainCountsAndDisksInside) {
  // Measured counts of this reading of Figure 12 (the paper gives 3710 for both): the hexagonal
  // packing holds about area / (2 sqrt(3) r^2) grains, 2887 and 2470 here.
  for (const auto& [mode, count] : {std::pair{SlopeMode::landslide, 2809u}, {SlopeMode::cracking, 2365u}}) {
    Simulation sim;
    const SlopeDef def = slope_paper_def(mode);
    const Slope slope = build_slope(sim, def);
    EXPECT_EQ(sim.grains.size(), count);
    const Grains& g = sim.grains;
    const double face = std::hypot(def.b, def.H);
    for (std::size_t i = 0; i < g.size(); ++i) {
      EXPECT_GE(g.x[i] - g.r[i], -1e-12);
      EXPECT_LE(g.x[i] + g.r[i], slope.width + 1e-12);
      EXPECT_LE(g.y[i] + g.r[i], def.H + 1e-12);
      EXPECT_GE((def.H * g.x[i] - def.b * g.y[i]) / face, g.r[i] - 1e-12);
    }
  }
}

TEST(Slope, ModesTakeTheirTables) {
  const SlopeDef land = slope_paper_def(SlopeMode::landslide);
  EXPECT_EQ(land.contact.normal_law, NormalLaw::linear);
  EXPECT_DOUBLE_EQ(land.contact.k_n, 5e6);
  EXPECT_DOUBLE_EQ(land.contact.k_s, 2e6);
  EXPECT_DOUBLE_EQ(land.contact.rolling_eccentricity, 5e-5);
  EXPECT_DOUBLE_EQ(land.rate, 0.69);
  const SlopeDef flow = slope_paper_def(SlopeMode::avalanche);
  EXPECT_EQ(flow.contact.c_n + flow.contact.c_s + flow.contact.c_r + flow.contact.c_theta, 0.0);
  EXPECT_DOUBLE_EQ(flow.body_force, 10.0);
  EXPECT_DOUBLE_EQ(flow.body_force_ramp, 226.4);
  const SlopeDef crack = slope_paper_def(SlopeMode::cracking);
  EXPECT_DOUBLE_EQ(crack.contact.k_n, 5e8);
  EXPECT_DOUBLE_EQ(crack.contact.k_s, 2e8);
  EXPECT_DOUBLE_EQ(crack.rate, 6.9);
  EXPECT_DOUBLE_EQ(crack.b + crack.L, 0.905);
}

TEST(Slope, BoundariesAndFooting) {
  Simulation sim;
  const SlopeDef def = slope_paper_def(SlopeMode::landslide);
  const Slope slope = build_slope(sim, def);
  const Grains& g = sim.grains;
  // Bottom row: all 74 grains of the row that fit behind the toe, held vertically, on the plate.
  ASSERT_EQ(slope.bottom.size(), 74u);
  ASSERT_EQ(sim.plates.contacts.size(), slope.bottom.size());
  for (std::uint32_t i : slope.bottom) {
    EXPECT_NEAR(g.y[i], g.r[i], 1e-12);
    EXPECT_TRUE(g.held[i] & hold_y);
  }
  EXPECT_DOUBLE_EQ(sim.plates.mu, def.contact.mu_s);
  // Right boundary: the last grain of each of the 57 rows, held horizontally.
  ASSERT_EQ(slope.right.size(), 57u);
  for (std::uint32_t i : slope.right) {
    EXPECT_TRUE(g.held[i] & hold_x);
    EXPECT_GE(g.x[i] + 2.0 * g.r[i], slope.width - 1e-12);
  }
  // The footing: from the crest edge over a, turning about its mid-point, parked above.
  const Wall& w = sim.walls[slope.footing_wall];
  EXPECT_DOUBLE_EQ(w.p0.x, def.b);
  EXPECT_DOUBLE_EQ(w.p1.x, def.b + def.a);
  EXPECT_DOUBLE_EQ(w.pivot.x, def.b + 0.5 * def.a);
  EXPECT_GT(w.p0.y, slope.crest);
  ASSERT_EQ(sim.footings.size(), 1u);
  const double row_mass = def.a / (2.0 * def.r) * g.m[0];
  EXPECT_DOUBLE_EQ(sim.footings[0].inertia, bar_inertia(row_mass, def.a));
}

TEST(Slope, FootingPlacedOnTheCrestTouchesWithoutOverlap) {
  Simulation sim;
  const SlopeDef def = small_slope();
  Slope slope = build_slope(sim, def);
  const std::vector<double> levers = place_footing(sim, slope, def);
  const Wall& w = sim.walls[slope.footing_wall];
  double nearest = 1e300;
  for (std::size_t i = 0; i < sim.grains.size(); ++i)
    nearest = std::min(nearest, closest_point(w, {sim.grains.x[i], sim.grains.y[i]}).distance);
  EXPECT_NEAR(nearest, def.r, 1e-12);
  EXPECT_DOUBLE_EQ(w.velocity.y, -def.rate);
  EXPECT_EQ(levers.size(), 4u);  // the crest row's grains under 4 cm
  EXPECT_DOUBLE_EQ(footing_displacement(sim, slope), 0.0);
}

TEST(Slope, SettlesThenLoadsWithBoundariesHeld) {
  Simulation sim;
  const SlopeDef def = small_slope();
  Slope slope = build_slope(sim, def);
  sim.dt = 5e-6;
  const SettleResult settled = settle(sim, small_slope_settling());
  ASSERT_TRUE(settled.settled) << settled.message;
  EXPECT_LT(settled.final_kinetic, 1e-3 * settled.peak_kinetic);
  EXPECT_EQ(sim.energy().dissipated, 0.0);  // the ledger starts again at loading
  place_footing(sim, slope, def);
  const Grains before = sim.grains;
  double largest_reaction = 0.0;
  for (int s = 0; s < 2000; ++s) {  // 6.9 mm of A's travel
    sim.step();
    largest_reaction = std::max(largest_reaction, footing_reaction(sim, slope));
  }
  EXPECT_NEAR(footing_displacement(sim, slope), 2000 * sim.dt * def.rate, 1e-12);
  EXPECT_GT(largest_reaction, 10.0);
  const Grains& g = sim.grains;
  for (std::size_t i = 0; i < g.size(); ++i) {
    ASSERT_TRUE(std::isfinite(g.x[i]) && std::isfinite(g.y[i]) && std::isfinite(g.theta[i]));
  }
  for (std::uint32_t i : slope.bottom) EXPECT_DOUBLE_EQ(g.y[i], before.y[i]);
  for (std::uint32_t i : slope.right) EXPECT_DOUBLE_EQ(g.x[i], before.x[i]);
  EXPECT_TRUE(std::isfinite(sim.walls[slope.footing_wall].theta));
}

TEST(Slope, FootingRunIdenticalForOneAndTwoThreads) {
  // The footing turns by the wall moment the force pass relays in store order (force_pass.h):
  // the same bits whatever the thread count.
  auto run = [](int threads) {
    Simulation sim;
    const SlopeDef def = small_slope();
    Slope slope = build_slope(sim, def);
    sim.threads = threads;
    sim.dt = 5e-6;
    place_footing(sim, slope, def);
    double reaction_sum = 0.0;  // N
    for (int s = 0; s < 80; ++s) {
      sim.step();
      reaction_sum += footing_reaction(sim, slope);
    }
    return std::pair{sim.walls[slope.footing_wall].theta, reaction_sum};
  };
  const auto one = run(1), two = run(2);
  EXPECT_NE(one.second, 0.0);
  EXPECT_EQ(one.first, two.first);
  EXPECT_EQ(one.second, two.second);
}

TEST(Slope, GoldenShortRun) {
  // The small slope settled (ratio 1e-3) and loaded for 1500 steps of 5e-6 s (5.2 mm of A's
  // travel): the reaction and the footing's rotation every 100 steps, and every 7th grain's final
  // state, to 1e-9 relative (deterministic; the tolerance absorbs compilers' contractions).
  Simulation sim;
  const SlopeDef def = small_slope();
  Slope slope = build_slope(sim, def);
  sim.dt = 5e-6;
  ASSERT_TRUE(settle(sim, small_slope_settling()).settled);
  place_footing(sim, slope, def);
  std::vector<double> values;
  for (int s = 1; s <= 1500; ++s) {
    sim.step();
    if (s % 100 == 0) {
      values.push_back(footing_reaction(sim, slope));
      values.push_back(sim.walls[slope.footing_wall].theta);
    }
  }
  const Grains& g = sim.grains;
  for (std::size_t i = 0; i < g.size(); i += 7)
    for (double v : {g.x[i], g.y[i], g.theta[i], g.vx[i], g.vy[i], g.omega[i]}) values.push_back(v);
  expect_matches_golden(values, "slope_golden.csv", 1e-9);
}
