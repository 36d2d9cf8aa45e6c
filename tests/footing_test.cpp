// The footing (src/footing.h): a wall turning freely about its pivot A under the grains'
// moment, checked against closed forms on one and two held grains under it.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "footing.h"
#include "simulation.h"

using namespace rolldem;

namespace {

constexpr double kR = 0.005;      // grain radius, m
constexpr double kK = 5e6;        // k_n, N/m
constexpr double kWidth = 0.15;   // footing width, m
constexpr double kInertia = 1e-4; // I_A, kg m^2

// A footing from (-w/2, 0) to (w/2, 0) turning about A = (0, 0), on held grains at the
// horizontal offsets `levers` (m), each overlapping it by `overlaps` (m). Normal spring only.
Simulation footing_on_grains(const std::vector<double>& levers, const std::vector<double>& overlaps) {
  Simulation sim(1e-3);
  ContactParams p;
  p.normal_law = NormalLaw::linear;
  p.k_n = kK;
  p.c_n = p.k_s = p.c_s = p.mu_s = 0.0;
  p.k_r = p.c_r = p.mu_r = 0.0;
  p.k_theta = p.c_theta = p.rolling_eccentricity = 0.0;
  sim.grain_contact = sim.wall_contact = p;
  const MassProperties mass = mass_properties(MassModel::sphere, 2000.0, kR, 1.0);
  for (std::size_t k = 0; k < levers.size(); ++k) {
    const std::size_t i = sim.grains.add({levers[k], -kR + overlaps[k]}, kR, mass);
    sim.grains.held[i] = hold_all;
  }
  Wall w;
  w.p0 = {-0.5 * kWidth, 0.0};
  w.p1 = {0.5 * kWidth, 0.0};
  w.pivot = {0.0, 0.0};
  sim.walls.push_back(w);
  sim.footings.push_back({0, kInertia});
  return sim;
}

}  // namespace

TEST(Footing, BarInertia) { EXPECT_DOUBLE_EQ(bar_inertia(0.3, 0.2), 0.3 * 0.04 / 12.0); }

TEST(Footing, ReactionAndMomentOfOneGrainAboutA) {
  // One grain at lever e pushing up with k delta: M_A = e k delta (counter-clockwise for e > 0),
  // and the first step turns the plate at omega = dt M_A / I_A.
  const double e = 0.04, delta = 1e-5, dt = 1e-7;
  Simulation sim = footing_on_grains({e}, {delta});
  sim.dt = dt;
  sim.step();
  const Wall& w = sim.walls[0];
  EXPECT_NEAR(w.force.y, kK * delta, 1e-9 * kK * delta);
  EXPECT_NEAR(w.force.x, 0.0, 1e-12);
  EXPECT_NEAR(w.moment, e * kK * delta, 1e-9 * e * kK * delta);
  EXPECT_NEAR(w.omega, dt * e * kK * delta / kInertia, 1e-9 * std::abs(w.omega));
  EXPECT_NEAR(footing_kinetic_energy(sim.footings[0], w), 0.5 * kInertia * w.omega * w.omega, 0.0);
}

TEST(Footing, TwoGrainsMomentBalance) {
  // Equal overlaps at +-e: no moment, the plate never turns. Unequal: M_A = e k (d1 - d2).
  const double e = 0.05;
  Simulation even = footing_on_grains({-e, e}, {2e-5, 2e-5});
  even.dt = 1e-7;
  even.run(500);
  EXPECT_NEAR(even.walls[0].moment, 0.0, 1e-12);
  EXPECT_EQ(even.walls[0].theta, 0.0);
  EXPECT_NEAR(even.walls[0].force.y, 2 * kK * 2e-5, 1e-6);

  Simulation uneven = footing_on_grains({-e, e}, {1e-5, 3e-5});
  uneven.dt = 1e-7;
  uneven.step();
  EXPECT_NEAR(uneven.walls[0].moment, e * kK * (3e-5 - 1e-5), 1e-9);
  EXPECT_NEAR(uneven.walls[0].force.y, kK * 4e-5, 1e-9);
}

TEST(Footing, RotationUnderAnEccentricLoadFollowsTheClosedForm) {
  // One grain at lever e: turning by theta lifts the plate there by e theta, so while they touch
  // I theta'' = e k (delta - e theta) and theta(t) = (delta / e)(1 - cos w t), w = e sqrt(k / I).
  // The contact opens at theta = delta / e (a quarter period, w t = pi/2) and the plate then
  // coasts at the angular velocity it has: theta = (delta / e)(1 + w t - pi/2).
  const double e = 0.05, delta = 1e-5, dt = 1e-7;
  Simulation sim = footing_on_grains({e}, {delta});
  sim.dt = dt;
  const double w = e * std::sqrt(kK / kInertia);
  const double scale = delta / e;
  const int half_period = static_cast<int>(std::round(std::numbers::pi / w / dt));
  for (int s = 1; s <= half_period; ++s) {
    sim.step();
    const double phase = w * s * dt;
    const double expected = phase < 0.5 * std::numbers::pi ? scale * (1.0 - std::cos(phase))
                                                           : scale * (1.0 + phase - 0.5 * std::numbers::pi);
    // The leapfrog starts omega at t = -dt/2: an O(w dt) = 1e-3 phase lag.
    ASSERT_NEAR(sim.walls[0].theta, expected, 2e-3 * scale) << "step " << s;
  }
  EXPECT_EQ(sim.walls[0].force.y, 0.0);  // open by now
  EXPECT_NEAR(sim.walls[0].omega, scale * w, 1e-3 * scale * w);
}

TEST(Footing, RotationLimitSeparatesStableFromUnstable) {
  // Two preloaded grains at the same lever e, one under the plate and one on it: no net moment,
  // a bilateral torsional spring 2 k e^2. A small initial spin stays bounded below the limit
  // 2 / w and grows without bound above it.
  const double e = 0.05, delta = 1e-5;
  const Footing footing{0, kInertia};
  const double limit = footing_rotation_dt_limit(footing, kK, {e, e});
  const double w = e * std::sqrt(2.0 * kK / kInertia);
  EXPECT_NEAR(limit, 2.0 / w, 1e-15);
  EXPECT_TRUE(std::isinf(footing_rotation_dt_limit(footing, kK, {})));
  for (const double fraction : {0.95, 1.05}) {
    Simulation sim = footing_on_grains({e}, {delta});
    const std::size_t above = sim.grains.add({e, kR - delta}, kR, {sim.grains.m[0], sim.grains.I[0]});
    sim.grains.held[above] = hold_all;
    sim.walls[0].omega = 1e-3 * delta / e * w;  // amplitude 1e-3 delta / e
    sim.dt = fraction * limit;
    double largest = 0.0;
    for (int s = 0; s < 400; ++s) {
      sim.step();
      largest = std::max(largest, std::abs(sim.walls[0].theta));
    }
    if (fraction < 1.0)
      EXPECT_LT(largest, 1e-2 * delta / e) << "stable below the limit";
    else
      EXPECT_GT(largest, delta / e) << "unstable above the limit";
  }
}
