// Plate friction (src/plate_friction.h): the rolling moment a plate puts on a grain it holds,
// against the closed form of a spinning grain braked at its cap e N.
#include <gtest/gtest.h>

#include <cmath>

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
