#include "integrator.h"

#include <algorithm>

namespace rolldem {

Vec2 BodyForce::at(double t) const {
  const double value = ramp_rate > 0.0 ? std::min(magnitude, ramp_rate * t) : magnitude;
  return value * direction;
}

namespace {

// One degree of freedom: returns the new velocity and books the work.
inline double advance_dof(double v_old, double inertia, double contact_load, double applied_load,
                          bool held, double dt, StepWork& work) {
  const double v_new = held ? v_old : v_old + dt * (contact_load + applied_load) / inertia;
  const double mean_displacement = 0.5 * (v_old + v_new) * dt;
  work.external += applied_load * mean_displacement;
  if (held) {
    // The support supplies whatever keeps the prescribed velocity: m dv/dt - (all loads).
    const double support = inertia * (v_new - v_old) / dt - contact_load - applied_load;
    work.boundary += support * mean_displacement;
  }
  work.kinetic_mean += 0.25 * inertia * (v_old * v_old + v_new * v_new);
  return v_new;
}

}  // namespace

StepWork leapfrog_step(Grains& g, Vec2 body_acceleration, double dt, int threads) {
  const std::size_t n = g.size();
  StepWork chunk_work[kWorkChunks];
#pragma omp parallel for schedule(static) num_threads(std::clamp(threads, 1, 64)) if (threads > 1)
  for (int k = 0; k < kWorkChunks; ++k) {
    StepWork work;
    const std::size_t end = n * static_cast<std::size_t>(k + 1) / kWorkChunks;
    for (std::size_t i = n * static_cast<std::size_t>(k) / kWorkChunks; i < end; ++i) {
      const std::uint8_t held = g.held[i];
      const double m = g.m[i];
      g.vx[i] = advance_dof(g.vx[i], m, g.fx[i], g.fx_ext[i] + m * body_acceleration.x,
                            held & hold_x, dt, work);
      g.vy[i] = advance_dof(g.vy[i], m, g.fy[i], g.fy_ext[i] + m * body_acceleration.y,
                            held & hold_y, dt, work);
      g.omega[i] = advance_dof(g.omega[i], g.I[i], g.moment[i], g.moment_ext[i],
                               held & hold_theta, dt, work);
      g.x[i] += dt * g.vx[i];
      g.y[i] += dt * g.vy[i];
      g.theta[i] += dt * g.omega[i];
    }
    chunk_work[k] = work;
  }
  StepWork total;
  for (const StepWork& w : chunk_work) {
    total.kinetic_mean += w.kinetic_mean;
    total.external += w.external;
    total.boundary += w.boundary;
  }
  return total;
}

}  // namespace rolldem
