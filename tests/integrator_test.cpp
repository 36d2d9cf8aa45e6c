// The leapfrog (MODEL.md section 5): v^{n+1/2} = v^{n-1/2} + dt F^n/m, x^{n+1} = x^n + dt v^{n+1/2}.
// The stored velocity is the half-step velocity v^{n-1/2}: a run that wants v(0) = v0 starts
// from v^{-1/2} = v0 - a dt/2, and is then exact for constant acceleration at every step.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "integrator.h"
#include "simulation.h"
#include "state_digest.h"

using namespace rolldem;
using rolldem::testing_support::bits;

namespace {
MassProperties mass_of(double r) { return mass_properties(MassModel::sphere, 2000.0, r, 1.0); }
}  // namespace

TEST(Leapfrog, FreeFlightUnderGravityIsExactWithTheHalfStepStart) {
  const Vec2 gravity{0.3, -9.81}, x0{0.1, 2.0}, v0{1.5, 4.0};
  const double dt = 1e-3;
  Grains g;
  g.add(x0, 0.005, mass_of(0.005));
  g.vx[0] = v0.x - 0.5 * gravity.x * dt;  // v^{-1/2}
  g.vy[0] = v0.y - 0.5 * gravity.y * dt;
  g.omega[0] = 3.0;
  for (int n = 1; n <= 2000; ++n) {
    leapfrog_step(g, gravity, dt);
    const double t = n * dt;
    ASSERT_NEAR(g.x[0], x0.x + v0.x * t + 0.5 * gravity.x * t * t, 1e-11) << "step " << n;
    ASSERT_NEAR(g.y[0], x0.y + v0.y * t + 0.5 * gravity.y * t * t, 1e-11) << "step " << n;
    ASSERT_NEAR(g.vy[0], v0.y + gravity.y * (n - 0.5) * dt, 1e-11);  // now v^{n-1/2}
    ASSERT_NEAR(g.theta[0], 3.0 * t, 1e-11);
  }
}

TEST(Leapfrog, StoredVelocityIsTheHalfStepVelocity) {
  // Setting v = v0 (as Grains::add and the pair lab's initial velocities do) means
  // v^{-1/2} = v0: the trajectory is then x0 + v0 t + a t^2/2 + a dt t/2, ahead by a dt t/2.
  const double a = -9.81, dt = 1e-3;
  Grains g;
  g.add({0.0, 0.0}, 0.005, mass_of(0.005));
  g.vy[0] = 2.0;
  for (int n = 0; n < 500; ++n) leapfrog_step(g, {0.0, a}, dt);
  const double t = 500 * dt;
  EXPECT_NEAR(g.y[0], 2.0 * t + 0.5 * a * t * t + 0.5 * a * dt * t, 1e-13);
}

TEST(Leapfrog, SimulationAppliesTheBodyForceAtTheStartOfEachStep) {
  // A ramped body force |a| = min(max, rate t), evaluated at t^n for the kick of step n.
  Simulation sim;
  sim.grains.add({0.0, 0.0}, 0.005, mass_of(0.005));
  sim.body_force.direction = {0.0, -1.0};
  sim.body_force.magnitude = 10.0;
  sim.body_force.ramp_rate = 226.4;
  sim.dt = 1e-3;
  double v = 0.0;
  for (int n = 0; n < 100; ++n) {
    v += sim.dt * std::min(10.0, 226.4 * n * sim.dt);
    sim.step();
  }
  EXPECT_NEAR(sim.grains.vy[0], -v, 1e-12);
  EXPECT_NEAR(sim.time(), 0.1, 1e-15);
  const BodyForce f = sim.body_force;
  EXPECT_DOUBLE_EQ(f.at(0.01).y, -2.264);
  EXPECT_DOUBLE_EQ(f.at(1.0).y, -10.0);
  BodyForce constant;
  constant.magnitude = 9.81;
  EXPECT_DOUBLE_EQ(constant.at(0.0).y, -9.81);
}

TEST(Leapfrog, AppliedForceAndMoment) {
  const double dt = 1e-4;
  Grains g;
  g.add({0.0, 0.0}, 0.005, mass_of(0.005));
  const double m = g.m[0], I = g.I[0];
  g.vx[0] = 0.2;
  g.vy[0] = -0.1;
  g.omega[0] = 1.0;
  // Contact loads of the step plus constant applied loads.
  g.fx[0] = 0.5;
  g.fy[0] = -0.25;
  g.moment[0] = 1e-4;
  g.set_external_load(0, {0.1, 0.2}, -3e-4);
  const Vec2 accel{0.0, -9.81};
  const StepWork w = leapfrog_step(g, accel, dt);
  const double vx = 0.2 + dt * (0.5 + 0.1) / m, vy = -0.1 + dt * (-0.25 + 0.2 + m * accel.y) / m;
  const double omega = 1.0 + dt * (1e-4 - 3e-4) / I;
  EXPECT_DOUBLE_EQ(g.vx[0], vx);
  EXPECT_DOUBLE_EQ(g.vy[0], vy);
  EXPECT_DOUBLE_EQ(g.omega[0], omega);
  EXPECT_DOUBLE_EQ(g.x[0], dt * vx);
  EXPECT_DOUBLE_EQ(g.y[0], dt * vy);
  EXPECT_DOUBLE_EQ(g.theta[0], dt * omega);
  // External work over the centred displacement (v_old + v_new) dt / 2; contact loads excluded.
  const double external = 0.1 * 0.5 * (0.2 + vx) * dt + (0.2 + m * accel.y) * 0.5 * (-0.1 + vy) * dt +
                          -3e-4 * 0.5 * (1.0 + omega) * dt;
  EXPECT_NEAR(w.external, external, 1e-15 * std::abs(external) + 1e-20);
  EXPECT_DOUBLE_EQ(w.boundary, 0.0);
  EXPECT_NEAR(w.kinetic_mean,
              0.25 * m * (0.04 + 0.01 + vx * vx + vy * vy) + 0.25 * I * (1.0 + omega * omega), 1e-15);
}

TEST(Leapfrog, KineticEnergyChangeEqualsExternalWork) {
  // With only applied loads, KE(v^{n+1/2}) - KE(v^{-1/2}) = sum of the booked work, exactly.
  Grains g;
  for (int k = 0; k < 5; ++k) {
    const std::size_t i = g.add({0.01 * k, 0.0}, 0.004 + 0.001 * k, mass_of(0.004 + 0.001 * k));
    g.vx[i] = 0.1 * k - 0.2;
    g.vy[i] = 0.3;
    g.omega[i] = 2.0 - k;
    g.set_external_load(i, {0.01 * (k + 1), -0.02}, 1e-5 * (k - 2));
  }
  const double ke0 = kinetic_energy(g);
  double work = 0.0;
  for (int n = 0; n < 1000; ++n) {
    g.clear_loads();
    work += leapfrog_step(g, {0.0, -9.81}, 1e-4).external;
  }
  const double ke1 = kinetic_energy(g);
  EXPECT_NEAR(ke1 - ke0, work, 1e-12 * (ke0 + std::abs(work)));
  EXPECT_GT(std::abs(work), 1e-3 * ke0);
}

TEST(Leapfrog, HeldDofsKeepTheirVelocity) {
  const double dt = 1e-4;
  Grains g;
  g.add({0.0, 0.0}, 0.005, mass_of(0.005));
  const double m = g.m[0];
  g.held[0] = hold_x | hold_theta;
  g.vx[0] = 0.3;
  g.vy[0] = 0.0;
  g.omega[0] = 2.0;
  g.fx[0] = 5.0;
  g.moment[0] = 3e-3;
  g.set_external_load(0, {1.0, 0.0}, 1e-3);
  const Vec2 accel{2.0, -9.81};
  double boundary = 0.0;
  for (int n = 1; n <= 100; ++n) {
    const double vy_old = g.vy[0];
    const StepWork w = leapfrog_step(g, accel, dt);
    boundary += w.boundary;
    EXPECT_EQ(g.vx[0], 0.3);
    EXPECT_EQ(g.omega[0], 2.0);
    EXPECT_DOUBLE_EQ(g.vy[0], vy_old + dt * accel.y);  // the free DOF is integrated
    EXPECT_NEAR(g.x[0], 0.3 * n * dt, 1e-15);
    EXPECT_NEAR(g.theta[0], 2.0 * n * dt, 1e-15);
  }
  // The supports supply minus every load on the held DOFs, over their displacement.
  const double per_step = -(5.0 + 1.0 + m * accel.x) * 0.3 * dt - (3e-3 + 1e-3) * 2.0 * dt;
  EXPECT_NEAR(boundary, 100 * per_step, 1e-12 * std::abs(100 * per_step));
  // A fully held grain moves at its prescribed velocity whatever acts on it.
  Grains h;
  h.add({1.0, 1.0}, 0.005, mass_of(0.005));
  h.held[0] = hold_all;
  h.vy[0] = -0.01;
  h.fy[0] = 1e6;
  leapfrog_step(h, {0.0, -9.81}, dt);
  EXPECT_EQ(h.vy[0], -0.01);
  EXPECT_EQ(h.vx[0], 0.0);
  EXPECT_DOUBLE_EQ(h.y[0], 1.0 - 0.01 * dt);
}

// ---- The three schemes on a free oscillator m x'' = -k x (m = 1 kg, k = omega^2) ----

namespace {

// Runs x(0) = 1, v(0) = 0 for `steps` steps of `dt` through integrate_step with the force
// -k x evaluated at each step's positions, kicked as the scheme's contract says (integrator.h):
// leapfrog and Verlet with the loads of the step, Euler with those of the step before (none at
// the first). Leapfrog and Verlet start from v^{-1/2} = v(0) - a(0) dt/2. Returns the largest
// |x| and the final x.
struct Oscillation {
  double max_abs_x = 0.0, x_end = 0.0;
};
Oscillation oscillate(Integrator method, double omega, double dt, long steps) {
  Grains g;
  g.add({1.0, 0.0}, 0.005, {1.0, 1.0});
  const double k = omega * omega;
  g.vx[0] = method == Integrator::euler ? 0.0 : 0.5 * dt * k;
  double previous_fx = 0.0;
  Oscillation out;
  for (long n = 0; n < steps; ++n) {
    g.clear_loads();
    g.fx[0] = -k * g.x[0];
    KickLoads kick{g.load_records.data(), {}};
    const double kick_loads[kLoadRecordDoubles] = {previous_fx, 0.0, 0.0, 0.0};  // a load record
    if (method == Integrator::euler) kick = n == 0 ? KickLoads{} : KickLoads{kick_loads, {}};
    previous_fx = g.fx[0];
    integrate_step(method, g, kick, dt);
    out.max_abs_x = std::max(out.max_abs_x, std::abs(g.x[0]));
  }
  out.x_end = g.x[0];
  return out;
}

constexpr Integrator kAllIntegrators[] = {Integrator::leapfrog, Integrator::velocity_verlet,
                                          Integrator::euler};

}  // namespace

TEST(Integrators, NamesAreTheFlagValues) {
  EXPECT_STREQ(integrator_name(Integrator::leapfrog), "leapfrog");
  EXPECT_STREQ(integrator_name(Integrator::velocity_verlet), "velocity-verlet");
  EXPECT_STREQ(integrator_name(Integrator::euler), "euler");
  EXPECT_EQ(Simulation().integrator, Integrator::leapfrog);
}

TEST(Integrators, LeapfrogAndVerletAreStableBelowTwoOverOmegaAndUnstableAbove) {
  // Central difference: x^{n+1} - (2 - h^2 w^2) x^n + x^{n-1} = 0 has |roots| = 1 iff h w <= 2;
  // the amplitude stays below 1/sqrt(1 - (h w/2)^2) (the modified energy's bound).
  const double omega = 1.0;
  for (Integrator method : {Integrator::leapfrog, Integrator::velocity_verlet}) {
    const double below = 1.99 / omega, above = 2.01 / omega;
    const Oscillation stable = oscillate(method, omega, below, 20000);
    EXPECT_LE(stable.max_abs_x, 1.0 / std::sqrt(1.0 - 0.25 * 1.99 * 1.99) * (1.0 + 1e-9))
        << integrator_name(method);
    EXPECT_GT(oscillate(method, omega, above, 2000).max_abs_x, 1e6) << integrator_name(method);
  }
}

TEST(Integrators, EulerGrowsAtAnyStepByTheClosedFormFactor) {
  // [x, v]^{n+1} = [[1, h], [-h w^2, 1]] [x, v]^n: eigenvalues 1 +- i h w, so every mode's
  // amplitude grows by sqrt(1 + (h w)^2) a step, for any h > 0.
  const double omega = 1.0;
  for (double h : {1e-3, 1e-2, 0.1}) {
    const long steps = static_cast<long>(std::ceil(200.0 / h));  // ~32 periods
    const Oscillation o = oscillate(Integrator::euler, omega, h, steps);
    const double growth = std::pow(1.0 + h * h * omega * omega, 0.5 * steps);
    EXPECT_GT(o.max_abs_x, 1.05) << "h = " << h;
    // The largest |x| is the last peak: at most `growth` (x(0) = 1 is a peak), at least the
    // growth up to half a period (pi / (w h) steps) before the end.
    const double half_period_growth = std::pow(1.0 + h * h * omega * omega, 0.5 * std::numbers::pi / (omega * h) + 1.0);
    EXPECT_LE(o.max_abs_x, growth * (1.0 + 1e-9)) << "h = " << h;
    EXPECT_GE(o.max_abs_x, growth / half_period_growth) << "h = " << h;
  }
}

TEST(Integrators, OrderOfConvergenceOnTheOscillator) {
  // Error of x(T) at T = 0.3 period (not a whole period, where x = cos is flat in the phase
  // and the leapfrog's phase error of order 2 shows as order 4): leapfrog and Verlet second
  // order, Euler first order.
  const double omega = 2.0 * std::numbers::pi, T = 0.3;
  for (Integrator method : kAllIntegrators) {
    double errors[2];
    for (int k = 0; k < 2; ++k) {
      const long steps = 200L << k;
      errors[k] = std::abs(oscillate(method, omega, T / steps, steps).x_end - std::cos(omega * T));
    }
    const double order = std::log2(errors[0] / errors[1]);
    std::printf("  [order] %s on the oscillator: %.4f\n", integrator_name(method), order);
    EXPECT_NEAR(order, method == Integrator::euler ? 1.0 : 2.0, 0.05) << integrator_name(method);
  }
}

TEST(Integrators, VerletHasTheLeapfrogsPositionsAndBooksTheWholeStepEnergy) {
  const double omega = 3.0, dt = 0.01;
  const Oscillation lf = oscillate(Integrator::leapfrog, omega, dt, 1000);
  const Oscillation vv = oscillate(Integrator::velocity_verlet, omega, dt, 1000);
  EXPECT_NEAR(vv.x_end, lf.x_end, 1e-12);
  // One kick of 1 kg at v^{-1/2} = 0.2, a = -0.5: KE^0 = (0.2 - 0.25 dt)^2 / 2 for Verlet,
  // (0.2^2 + (0.2 - 0.5 dt)^2) / 4 for leapfrog, (0.2 - 0.5 dt)^2 / 2 for Euler.
  for (Integrator method : kAllIntegrators) {
    Grains g;
    g.add({0.0, 0.0}, 0.005, {1.0, 1.0});
    g.vx[0] = 0.2;
    const double loads[kLoadRecordDoubles] = {-0.5, 0.0, 0.0, 0.0};  // a load record
    const StepWork w = integrate_step(method, g, {loads, {}}, 0.1);
    const double v1 = 0.2 - 0.05, v_half = 0.2 - 0.025;
    const double want = method == Integrator::leapfrog ? 0.25 * (0.04 + v1 * v1)
                        : method == Integrator::velocity_verlet ? 0.5 * v_half * v_half
                                                                : 0.5 * v1 * v1;
    EXPECT_DOUBLE_EQ(w.kinetic_mean, want) << integrator_name(method);
    EXPECT_DOUBLE_EQ(g.x[0], 0.1 * v1) << integrator_name(method);
  }
}

namespace {
// A grain resting on the wall y = 0 under gravity, undamped, released 30% above its static
// overlap: it rings on the normal spring (a one-sided spring it never leaves).
Simulation resting_grain(Integrator method, double dt) {
  Simulation sim;
  const double r = 0.005, k_n = 1e4, g = 9.81;
  const MassProperties mass = mass_of(r);
  sim.grains.add({0.0, r - 0.7 * mass.m * g / k_n}, r, mass);
  Wall w;
  w.p0 = {-1.0, 0.0};
  w.p1 = {1.0, 0.0};
  sim.walls.push_back(w);
  ContactParams p;
  p.normal_law = NormalLaw::linear;
  p.k_n = k_n;
  p.c_n = p.k_s = p.c_s = p.k_r = p.c_r = p.k_theta = p.c_theta = 0.0;
  sim.grain_contact = sim.wall_contact = p;
  sim.body_force.magnitude = g;
  sim.dt = dt;
  sim.integrator = method;
  return sim;
}
}  // namespace

TEST(Integrators, EulerGainsEnergyInTheEngineWhereLeapfrogAndVerletKeepIt) {
  // omega = sqrt(k_n/m) = 3090 rad/s; dt = 0.05/omega, 5 periods (628 steps). Leapfrog and
  // Verlet keep the amplitude (within 1/sqrt(1 - (h w/2)^2) - 1 = 3e-4); Euler's grows by
  // (1 + (h w)^2)^{n/2} = e^{0.78} = 2.2 and stays below the static overlap (no lift-off).
  const double omega = std::sqrt(1e4 / mass_of(0.005).m), dt = 0.05 / omega;
  const long steps = static_cast<long>(5 * 2 * std::numbers::pi / 0.05);
  for (Integrator method : kAllIntegrators) {
    Simulation sim = resting_grain(method, dt);
    const double y0 = sim.grains.y[0];
    double lowest = y0, worst_drift = 0.0, first_period_drift = 0.0;
    sim.step();
    const double balance0 = sim.energy().balance();
    const long period = static_cast<long>(2 * std::numbers::pi / 0.05);
    for (long n = 1; n < steps; ++n) {
      sim.step();
      lowest = std::min(lowest, sim.grains.y[0]);
      worst_drift = std::max(worst_drift, std::abs(sim.energy().balance() - balance0));
      if (n < period) first_period_drift = worst_drift;
    }
    const double static_y = 0.005 - mass_of(0.005).m * 9.81 / 1e4;
    const double amplitude_ratio = (static_y - lowest) / (y0 - static_y);
    // The ledger's balance (energy.h): an O((h w)^2) swing within a period for the symplectic
    // schemes that stays bounded; Euler's created energy makes it grow period after period.
    std::printf("  [ledger] %s: balance drift over 5 periods %.3g x that of the first\n",
                integrator_name(method), worst_drift / first_period_drift);
    if (method == Integrator::euler) {
      // The last lowest point: within half a period (63 steps) of the end's growth.
      EXPECT_LE(amplitude_ratio, std::pow(1.0025, 0.5 * steps) * 1.01) << "Euler";
      EXPECT_GE(amplitude_ratio, std::pow(1.0025, 0.5 * (steps - 64)) * 0.99) << "Euler";
      EXPECT_GT(worst_drift, 3.0 * first_period_drift) << "Euler";
    } else {
      EXPECT_NEAR(amplitude_ratio, 1.0, 0.01) << integrator_name(method);
      EXPECT_LT(worst_drift, 1.05 * first_period_drift) << integrator_name(method);
    }
  }
}

TEST(Integrators, EveryThreadCountGivesTheSameBits) {
  for (Integrator method : kAllIntegrators) {
    std::vector<double> reference;
    for (int threads : {1, 3, 8}) {
      Simulation sim;
      ContactParams p;  // a soft law, stable at dt (sqrt(m/k_n) = 3e-4 s)
      p.normal_law = NormalLaw::linear;
      p.k_n = 1e4;
      p.c_n = 0.01;
      p.k_s = 4e3;
      p.c_s = 0.01;
      p.k_r = p.c_r = p.k_theta = p.c_theta = 0.0;
      sim.grain_contact = sim.wall_contact = p;
      for (int k = 0; k < 150; ++k) {
        const std::size_t i = sim.grains.add({0.0099 * (k % 15), 0.0099 * (k / 15)}, 0.005, mass_of(0.005));
        sim.grains.vx[i] = 0.01 * ((k * 7) % 5 - 2);
        sim.grains.omega[i] = 0.3 * ((k * 3) % 7 - 3);
      }
      sim.dt = 2e-5;
      sim.threads = threads;
      sim.integrator = method;
      sim.run(200);
      std::vector<double> state(sim.grains.x.begin(), sim.grains.x.end());
      state.insert(state.end(), sim.grains.omega.begin(), sim.grains.omega.end());
      state.push_back(sim.energy().balance());
      if (reference.empty()) reference = state;
      ASSERT_EQ(state, reference) << integrator_name(method) << ", threads " << threads;
    }
  }
}

// Each thread's grains in integrate_step are whole work chunks of its balance's cut: from 0 to
// n, nondecreasing, on multiples of eight (the box test reads the same ranges, broad_phase.h).
TEST(Integrators, FirstGrainAdvancedCutsWholeChunksOfTheBalance) {
  for (const std::size_t n : {std::size_t{0}, std::size_t{5}, std::size_t{990}, std::size_t{4950}}) {
    for (int threads : {1, 2, 3, 64}) {
      ThreadBalance balance(threads);
      std::vector<double> shares(static_cast<std::size_t>(threads));
      for (int t = 0; t < threads; ++t) shares[t] = 1.0 + t % 3;
      balance.set_shares(shares);
      for (const ThreadBalance* b : {static_cast<const ThreadBalance*>(nullptr),
                                     static_cast<const ThreadBalance*>(&balance)}) {
        EXPECT_EQ(first_grain_advanced(b, threads, 0, n), 0u);
        EXPECT_EQ(first_grain_advanced(b, threads, threads, n), n);
        for (int t = 0; t < threads; ++t) {
          const std::size_t first = first_grain_advanced(b, threads, t, n);
          EXPECT_LE(first, first_grain_advanced(b, threads, t + 1, n));
          EXPECT_EQ(first % 8, 0u) << "n " << n << ", thread " << t << " of " << threads;
        }
      }
      if (threads == 2 && n == 4950) {  // shares 1 : 2, to a chunk
        const double cut = static_cast<double>(first_grain_advanced(&balance, 2, 1, n));
        EXPECT_NEAR(cut / n, 1.0 / 3.0, 1.0 / kWorkChunks);
      }
    }
  }
}

namespace {

// n grains at random places, moving and spinning at random, some of their degrees held, with
// random external loads (`external`) or none, and random contact loads for a kick.
struct RandomStep {
  Grains grains;
  GrainLoadFields loads;  // the kick's: fx, fy, moment, N, N, N m
};
RandomStep random_step(std::uint64_t seed, std::size_t n, bool external) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  RandomStep r;
  r.loads.load_records.assign(kLoadRecordDoubles * n, 0.0);
  r.loads.point_load_fields();
  Grains& g = r.grains;
  for (std::size_t i = 0; i < n; ++i) {
    g.add({unit(rng), unit(rng)}, 0.005, mass_of(0.005 * (1.0 + 0.1 * unit(rng))));
    g.vx[i] = unit(rng);
    g.vy[i] = unit(rng);
    g.omega[i] = 50.0 * unit(rng);
    g.held[i] = static_cast<std::uint8_t>(rng() % 8);
    if (external) {
      const double fx_ext = 0.01 * unit(rng), fy_ext = 0.01 * unit(rng);
      g.set_external_load(i, {fx_ext, fy_ext}, 1e-5 * unit(rng));
    }
    r.loads.fx[i] = unit(rng);
    r.loads.fy[i] = unit(rng);
    r.loads.moment[i] = 1e-3 * unit(rng);
  }
  return r;
}

// How many grains of `a` and `b` (as many) differ in some bit of a position or velocity.
int state_mismatches(const Grains& a, const Grains& b) {
  int mismatches = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    mismatches += bits(a.x[i]) != bits(b.x[i]) || bits(a.y[i]) != bits(b.y[i]) ||
                  bits(a.theta[i]) != bits(b.theta[i]) || bits(a.vx[i]) != bits(b.vx[i]) ||
                  bits(a.vy[i]) != bits(b.vy[i]) || bits(a.omega[i]) != bits(b.omega[i]);
  return mismatches;
}

}  // namespace

TEST(Integrators, EveryBuildGivesTheSameBitsAsTheScalarFormula) {
  // Enough grains that each of the kWorkChunks ranges holds whole groups of eight lanes, and the
  // last a rest; random loads and held degrees of freedom; kicked and not (Euler's first step).
  const std::size_t n = kWorkChunks * 8 * 3 + 37;
  const RandomStep random = random_step(3, n, true);
  const Grains& initial = random.grains;
  const auto& fx = random.loads.fx;
  const auto& fy = random.loads.fy;
  const auto& moment = random.loads.moment;
  const double dt = 1e-5;
  const Vec2 gravity{0.0, -9.81};
  for (Integrator method : kAllIntegrators)
    for (bool kicked : {true, false}) {
      SCOPED_TRACE(std::string(integrator_name(method)) + (kicked ? ", kicked" : ", no kick"));
      const KickLoads kick =
          kicked ? KickLoads{random.loads.load_records.data(), gravity} : KickLoads{};
      Grains reference = initial;
      const StepWork want =
          integrate_step(method, reference, kick, dt, 1, SimdLevel::baseline);
      if (method == Integrator::leapfrog && kicked) {
        // The scalar formula of MODEL.md section 5, bit for bit.
        for (std::size_t i = 0; i < n; ++i) {
          const double load = fx[i] + (initial.fx_ext[i] + initial.m[i] * gravity.x);
          const double vx =
              (initial.held[i] & hold_x) ? initial.vx[i] : initial.vx[i] + dt * load / initial.m[i];
          ASSERT_EQ(bits(reference.vx[i]), bits(vx)) << "grain " << i;
          ASSERT_EQ(bits(reference.x[i]), bits(initial.x[i] + dt * vx)) << "grain " << i;
          // And y, theta from their own loads (each read from its slot of the load records).
          const double load_y = fy[i] + (initial.fy_ext[i] + initial.m[i] * gravity.y);
          const double vy = (initial.held[i] & hold_y) ? initial.vy[i]
                                                       : initial.vy[i] + dt * load_y / initial.m[i];
          ASSERT_EQ(bits(reference.vy[i]), bits(vy)) << "grain " << i;
          const double load_theta = moment[i] + initial.moment_ext[i];
          const double omega = (initial.held[i] & hold_theta)
                                   ? initial.omega[i]
                                   : initial.omega[i] + dt * load_theta / initial.I[i];
          ASSERT_EQ(bits(reference.omega[i]), bits(omega)) << "grain " << i;
        }
      }
      // Two threads cut evenly, three by shares of 5, 1 and 2 (thread_balance.h).
      ThreadBalance uneven(3);
      uneven.set_shares({5.0, 1.0, 2.0});
      int levels = 0;
      for (SimdLevel level : {SimdLevel::scalar, SimdLevel::avx2, SimdLevel::avx512}) {
        if (!simd_level_supported(level)) continue;
        for (int threads : {2, 3}) {
          ++levels;
          SCOPED_TRACE(threads == 2 ? "2 threads, even" : "3 threads, uneven");
          Grains g = initial;
          const StepWork got = integrate_step(method, g, kick, dt, threads, level, &uneven);
          EXPECT_EQ(state_mismatches(g, reference), 0) << simd_level_name(level);
          EXPECT_EQ(bits(got.kinetic_mean), bits(want.kinetic_mean)) << simd_level_name(level);
          EXPECT_EQ(bits(got.external), bits(want.external)) << simd_level_name(level);
          EXPECT_EQ(bits(got.boundary), bits(want.boundary)) << simd_level_name(level);
        }
      }
      EXPECT_GE(levels, 1);
      if (kicked) {
        EXPECT_NE(want.boundary, 0.0) << "held degrees of freedom were loaded";
      }
    }
}

// Grains without external load arrays (Grains::has_external_loads) step to the same bits as the
// same grains with zero ones, in every build and on several threads: the kick adds a zero in
// their place.
TEST(Integrators, NoExternalLoadsGiveTheBitsOfZeroOnes) {
  const std::size_t n = kWorkChunks * 8 * 2 + 13;
  RandomStep random = random_step(5, n, false);
  const Grains& without = random.grains;
  for (std::size_t i = 0; i < n; ++i) {  // some loads -0, where 0 + -0 and -0 differ
    if (i % 5 == 0) random.loads.fx[i] = -0.0;
    if (i % 7 == 0) random.loads.moment[i] = -0.0;
  }
  Grains with = without;
  with.set_external_load(0, {0.0, 0.0}, 0.0);
  ASSERT_FALSE(without.has_external_loads());
  ASSERT_TRUE(with.has_external_loads());
  ASSERT_EQ(with.fx_ext.size(), n);
  for (Integrator method : kAllIntegrators)
    for (SimdLevel level : {SimdLevel::scalar, SimdLevel::avx2, SimdLevel::avx512}) {
      if (!simd_level_supported(level)) continue;
      for (int threads : {1, 2}) {
        SCOPED_TRACE(std::string(integrator_name(method)) + ", " + simd_level_name(level) + ", " +
                     std::to_string(threads) + " threads");
        const KickLoads kick{random.loads.load_records.data(), {0.3, -9.81}};
        Grains a = with, b = without;
        const StepWork wa = integrate_step(method, a, kick, 1e-5, threads, level);
        const StepWork wb = integrate_step(method, b, kick, 1e-5, threads, level);
        EXPECT_EQ(state_mismatches(a, b), 0);
        EXPECT_EQ(bits(wa.kinetic_mean), bits(wb.kinetic_mean));
        EXPECT_EQ(bits(wa.external), bits(wb.external));
        EXPECT_EQ(bits(wa.boundary), bits(wb.boundary));
        EXPECT_NE(wb.external, 0.0) << "the body force did work";
      }
    }
}

TEST(Integrators, RefusesExternalLoadArraysOfAnotherLength) {
  Grains g;
  g.add({0.0, 0.0}, 0.005, mass_of(0.005));
  g.add({0.1, 0.0}, 0.005, mass_of(0.005));
  g.fy_ext.assign(2, 0.0);  // fx_ext and moment_ext left empty
  EXPECT_THROW(leapfrog_step(g, {}, 1e-5), std::logic_error);
  g.set_external_load(1, {1.0, 0.0}, 0.0);  // fills the empty ones: one a grain again
  g.fx_ext.pop_back();
  EXPECT_THROW(leapfrog_step(g, {}, 1e-5), std::logic_error);
  g.fx_ext.push_back(1.0);
  EXPECT_NO_THROW(leapfrog_step(g, {}, 1e-5));
  Simulation sim;  // which checks before its plates' friction reads them
  sim.grains = g;
  sim.grains.moment_ext.clear();
  sim.dt = 1e-5;
  EXPECT_THROW(sim.step(), std::logic_error);
}

TEST(Integrators, EulersFirstStepDriftsWithTheInitialVelocityAndNoKick) {
  Simulation sim;
  sim.grains.add({0.0, 0.0}, 0.005, mass_of(0.005));
  sim.grains.vy[0] = 2.0;
  sim.body_force.magnitude = 9.81;
  sim.dt = 1e-3;
  sim.integrator = Integrator::euler;
  sim.step();
  EXPECT_DOUBLE_EQ(sim.grains.y[0], 2e-3);
  EXPECT_DOUBLE_EQ(sim.grains.vy[0], 2.0);
  sim.step();  // v^1 = v^0 + dt g, x^2 = x^1 + dt v^1
  EXPECT_DOUBLE_EQ(sim.grains.vy[0], 2.0 - 9.81e-3);
  EXPECT_DOUBLE_EQ(sim.grains.y[0], 2e-3 + 1e-3 * (2.0 - 9.81e-3));
}
