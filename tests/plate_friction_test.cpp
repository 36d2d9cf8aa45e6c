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
