// The leapfrog (MODEL.md section 5): v^{n+1/2} = v^{n-1/2} + dt F^n/m, x^{n+1} = x^n + dt v^{n+1/2}.
// The stored velocity is the half-step velocity v^{n-1/2}: a run that wants v(0) = v0 starts
// from v^{-1/2} = v0 - a dt/2, and is then exact for constant acceleration at every step.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "integrator.h"
#include "simulation.h"

using namespace rolldem;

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
  g.fx_ext[0] = 0.1;
  g.fy_ext[0] = 0.2;
  g.moment_ext[0] = -3e-4;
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
    g.fx_ext[i] = 0.01 * (k + 1);
    g.fy_ext[i] = -0.02;
    g.moment_ext[i] = 1e-5 * (k - 2);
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
  g.fx_ext[0] = 1.0;
  g.moment[0] = 3e-3;
  g.moment_ext[0] = 1e-3;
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
