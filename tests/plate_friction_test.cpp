// Plate friction (src/plate_friction.h): the rolling moment a plate puts on a grain it holds,
// against the closed form of a spinning grain braked at its cap e N.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <utility>
#include <vector>

#include "simulation.h"

using namespace rolldem;

TEST(PlateFriction, RollingMomentBrakesASpinningGrainAtItsCap) {
  // A grain held in x and y on the bottom plate under gravity, spinning at omega0, no sliding
  // friction (mu = 0): the moment spring reaches its cap e N = e m g within a micro-radian, so
  // omega = omega0 - (e m g / I) t until the grain stops, and all its kinetic energy is lost.
  Simulation sim;
  const MassProperties mass = mass_properties(MassModel::sphere, 2000.0, 0.005, 1.0);
  const std::size_t i = sim.grains.add({0.0, 0.005}, 0.005, mass);
  sim.grains.held[i] = hold_x | hold_y;
  const double omega0 = 1.0, g = 9.81, e = 5e-5;
  sim.grains.omega[i] = omega0;
  sim.body_force.magnitude = g;
  sim.plates.mu = 0.0;
  sim.plates.rolling = {1.0, 0.0};
  sim.plates.rolling_eccentricity = e;
  sim.plates.contacts.push_back({static_cast<std::uint32_t>(i), -1, 0.0});
  sim.dt = 1e-5;
  const double braking = e * mass.m * g / mass.I;  // rad/s^2
  const double stop = omega0 / braking;            // s
  sim.run(static_cast<long long>(std::round(0.5 * stop / sim.dt)));
  EXPECT_NEAR(sim.grains.omega[i], 0.5 * omega0, 2e-3 * omega0);
  sim.run(static_cast<long long>(std::round(stop / sim.dt)));
  // Stopped: what is left is the moment spring's oscillation, below e N / sqrt(k I).
  EXPECT_LT(std::abs(sim.grains.omega[i]), e * mass.m * g / std::sqrt(mass.I));
  const EnergyLedger ledger = sim.energy();
  EXPECT_NEAR(ledger.dissipated, 0.5 * mass.I * omega0 * omega0, 1e-2 * 0.5 * mass.I * omega0 * omega0);
}

TEST(PlateFriction, RollingForceBrakesASpinningGrainAtItsCapInBothReadings) {
  // Held in x and y, spinning at omega0, no sliding spring (k = c = 0, so F_s = 0) and no moment
  // spring: the (stiff) rolling force on du_r = r dtheta reaches its cap mu_r N at once, braking the
  // grain by the torque r mu_r m g; it acts at the contact point (paper) or as a torque (torque),
  // the same moment either way: omega = omega0 - (r mu_r m g / I) t until it stops.
  for (const RollingForceMode mode : {RollingForceMode::paper, RollingForceMode::torque}) {
    Simulation sim;
    const double r = 0.005, omega0 = 1.0, g = 9.81, mu_r = 0.05;
    const MassProperties mass = mass_properties(MassModel::sphere, 2000.0, r, 1.0);
    const std::size_t i = sim.grains.add({0.0, r}, r, mass);
    sim.grains.held[i] = hold_x | hold_y;
    sim.grains.omega[i] = omega0;
    sim.body_force.magnitude = g;
    sim.plates.law = {0.0, 0.0};
    sim.plates.mu = 0.5;
    sim.plates.rolling_force = {2e5, 0.0};  // stiff: the cap is reached within a micro-radian
    sim.plates.mu_r = mu_r;
    sim.plates.rolling_mode = mode;
    sim.plates.contacts.push_back({static_cast<std::uint32_t>(i), -1, 0.0});
    sim.dt = 1e-6;
    const double stop = omega0 * mass.I / (r * mu_r * mass.m * g);  // s
    sim.run(static_cast<long long>(std::round(0.5 * stop / sim.dt)));
    EXPECT_NEAR(sim.grains.omega[i], 0.5 * omega0, 2e-3 * omega0);
    EXPECT_NEAR(sim.energy().dissipated, 0.375 * mass.I * omega0 * omega0,
                1e-2 * 0.375 * mass.I * omega0 * omega0);  // 1/2 I (omega0^2 - omega0^2 / 4)
    EXPECT_NEAR(sim.energy().rolling_force_work, 0.0, 1e-15);  // no slip: no excess work
  }
}

TEST(PlateFriction, ContactsInPiecesGiveTheWholePassBits) {
  // The integrator's threads apply the contacts of their own grains (plate_contacts_of_grains,
  // apply_plate_contacts) and the caller adds their outcomes in order (sum_plate_outcomes):
  // the loads, springs and stats of apply_plate_friction, bit for bit, with every mechanism on
  // (some contacts at their caps, a grain under both plates, one with no contact).
  Grains grains;
  PlateFriction plates;
  plates.law = {2e5, 3.0};
  plates.mu = 0.5;
  plates.rolling_force = {1e5, 1.0};
  plates.mu_r = 0.05;
  plates.rolling = {2.5, 1e-3};
  plates.rolling_eccentricity = 1e-4;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int i = 0; i < 40; ++i) {
    const std::size_t g =
        grains.add({0.01 * i, 0.0}, 0.005, mass_properties(MassModel::sphere, 2000.0, 0.005, 1.0));
    grains.vx[g] = unit(rng);
    grains.omega[g] = 300.0 * unit(rng);
    grains.fx[g] = 50.0 * unit(rng);
    grains.fy[g] = 200.0 * unit(rng);
    grains.moment[g] = unit(rng);
    if (i == 17) continue;  // no plate
    const int side = i % 3 == 0 ? +1 : -1;
    plates.contacts.push_back({static_cast<std::uint32_t>(g), side, 0.01 * unit(rng),
                               0.01 * unit(rng), 1e-4 * unit(rng)});
    if (i == 23) plates.contacts.push_back({static_cast<std::uint32_t>(g), -side, 0.0});
  }
  ASSERT_TRUE(plate_contacts_in_grain_order(plates));
  Grains whole_grains = grains;
  PlateFriction whole_plates = plates;
  const double dt = 1e-6, g_y = -9.81;
  const PlateFrictionStats want = apply_plate_friction(whole_grains, whole_plates, g_y, dt);

  std::vector<PlateContactOutcome> outcome(plates.contacts.size());
  std::size_t next = 0;
  for (const auto& [begin, end] : {std::pair{0, 13}, std::pair{13, 24}, std::pair{24, 40}}) {
    const auto [first, last] = plate_contacts_of_grains(plates, begin, end);
    EXPECT_EQ(first, next) << "the pieces tile the contacts";
    for (std::size_t k = first; k < last; ++k) {
      EXPECT_GE(plates.contacts[k].grain, static_cast<std::uint32_t>(begin));
      EXPECT_LT(plates.contacts[k].grain, static_cast<std::uint32_t>(end));
    }
    apply_plate_contacts(grains, plates, g_y, dt, first, last, outcome.data());
    next = last;
  }
  EXPECT_EQ(next, plates.contacts.size());
  const PlateFrictionStats got = sum_plate_outcomes(plates, outcome.data());

  const auto same_bits = [](double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; };
  EXPECT_TRUE(same_bits(got.load_top, want.load_top));
  EXPECT_TRUE(same_bits(got.load_bottom, want.load_bottom));
  EXPECT_TRUE(same_bits(got.dissipated, want.dissipated));
  EXPECT_TRUE(same_bits(got.rolling_force_work, want.rolling_force_work));
  EXPECT_GT(want.dissipated, 0.0);
  EXPECT_NE(want.rolling_force_work, 0.0);
  for (std::size_t i = 0; i < grains.size(); ++i) {
    EXPECT_TRUE(same_bits(grains.fx[i], whole_grains.fx[i])) << "grain " << i;
    EXPECT_TRUE(same_bits(grains.moment[i], whole_grains.moment[i])) << "grain " << i;
  }
  for (std::size_t k = 0; k < plates.contacts.size(); ++k) {
    const PlateContact &a = plates.contacts[k], &b = whole_plates.contacts[k];
    EXPECT_TRUE(same_bits(a.spring, b.spring) && same_bits(a.rolling_spring, b.rolling_spring) &&
                same_bits(a.moment_spring, b.moment_spring))
        << "contact " << k;
  }
  plates.contacts[3].grain = 0;  // out of grain order
  EXPECT_FALSE(plate_contacts_in_grain_order(plates));
}
