#include "integrator.h"

#include <algorithm>

namespace rolldem {

const char* integrator_name(Integrator method) {
  switch (method) {
    case Integrator::leapfrog: return "leapfrog";
    case Integrator::velocity_verlet: return "velocity-verlet";
    case Integrator::euler: return "euler";
  }
  return "?";
}

Vec2 BodyForce::at(double t) const {
  const double value = ramp_rate > 0.0 ? std::min(magnitude, ramp_rate * t) : magnitude;
  return value * direction;
}

namespace {

// One degree of freedom: returns the new velocity and books the work (the applied load's is
// external; the contact load's is the force pass's business).
template <Integrator M>
inline double advance_dof(double v_old, double inertia, double contact_load, double applied_load,
                          bool held, double dt, StepWork& work) {
  const double load = contact_load + applied_load;
  double v_new = v_old, v_whole_step = v_old;
  if (!held) {
    if constexpr (M == Integrator::velocity_verlet) {
      v_whole_step = v_old + 0.5 * dt * load / inertia;
      v_new = v_whole_step + 0.5 * dt * load / inertia;
    } else {
      v_new = v_old + dt * load / inertia;
    }
  }
  const double mean_displacement = 0.5 * (v_old + v_new) * dt;
  work.external += applied_load * mean_displacement;
  if (held) {
    // The support supplies whatever keeps the prescribed velocity: m dv/dt - (all loads).
    const double support = inertia * (v_new - v_old) / dt - contact_load - applied_load;
    work.boundary += support * mean_displacement;
  }
  if constexpr (M == Integrator::leapfrog)
    work.kinetic_mean += 0.25 * inertia * (v_old * v_old + v_new * v_new);
  else if constexpr (M == Integrator::velocity_verlet)
    work.kinetic_mean += 0.5 * inertia * v_whole_step * v_whole_step;
  else
    work.kinetic_mean += 0.5 * inertia * v_new * v_new;
  return v_new;
}

template <Integrator M>
StepWork integrate(Grains& g, const KickLoads& kick, double dt, int threads) {
  const std::size_t n = g.size();
  const bool kicked = kick.contact_fx != nullptr;
  const Vec2 body = kicked ? kick.body_acceleration : Vec2{};
  StepWork chunk_work[kWorkChunks];
#pragma omp parallel for schedule(static) num_threads(std::clamp(threads, 1, 64)) if (threads > 1)
  for (int k = 0; k < kWorkChunks; ++k) {
    StepWork work;
    const std::size_t end = n * static_cast<std::size_t>(k + 1) / kWorkChunks;
    for (std::size_t i = n * static_cast<std::size_t>(k) / kWorkChunks; i < end; ++i) {
      const std::uint8_t held = g.held[i];
      const double m = g.m[i];
      const double fx = kicked ? kick.contact_fx[i] : 0.0, fy = kicked ? kick.contact_fy[i] : 0.0,
                   moment = kicked ? kick.contact_moment[i] : 0.0;
      const double ax = kicked ? g.fx_ext[i] + m * body.x : 0.0,
                   ay = kicked ? g.fy_ext[i] + m * body.y : 0.0,
                   am = kicked ? g.moment_ext[i] : 0.0;
      g.vx[i] = advance_dof<M>(g.vx[i], m, fx, ax, held & hold_x, dt, work);
      g.vy[i] = advance_dof<M>(g.vy[i], m, fy, ay, held & hold_y, dt, work);
      g.omega[i] = advance_dof<M>(g.omega[i], g.I[i], moment, am, held & hold_theta, dt, work);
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

}  // namespace

StepWork integrate_step(Integrator method, Grains& grains, const KickLoads& kick, double dt,
                        int threads) {
  switch (method) {
    case Integrator::velocity_verlet:
      return integrate<Integrator::velocity_verlet>(grains, kick, dt, threads);
    case Integrator::euler: return integrate<Integrator::euler>(grains, kick, dt, threads);
    case Integrator::leapfrog: break;
  }
  return integrate<Integrator::leapfrog>(grains, kick, dt, threads);
}

StepWork leapfrog_step(Grains& g, Vec2 body_acceleration, double dt, int threads) {
  return integrate_step(Integrator::leapfrog, g,
                        {g.fx.data(), g.fy.data(), g.moment.data(), body_acceleration}, dt, threads);
}

}  // namespace rolldem
