#include "force_pass.h"

#include <cmath>
#include <limits>

namespace rolldem {

ContactMechanisms mechanisms_used(const ContactParams& p) {
  ContactMechanisms m;
  m.rolling_force = p.mu_r > 0.0 && (p.k_r > 0.0 || p.c_r > 0.0);
  m.rolling_moment = p.rolling_eccentricity > 0.0 && (p.k_theta > 0.0 || p.c_theta > 0.0);
  return m;
}

double rolling_force_excess_work(const ContactFrame& f, const DiskMotion& a, const DiskMotion& b,
                                 bool wall, double f_r, RollingForceMode mode) {
  const double spring_share = f_r * f.inc.du_r;
  if (mode == RollingForceMode::torque) {
    const double r_b = wall ? a.r : b.r;
    const double r_eff = 2.0 * a.r * r_b / (a.r + r_b);
    return f_r * r_eff * f.inc.dtheta_r - spring_share;
  }
  if (wall) return f_r * f.inc.du_s - spring_share;
  return f_r * (dot(a.displacement + b.displacement, f.x) + a.r * a.dtheta - b.r * b.dtheta) -
         spring_share;
}

namespace {

constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();

DiskMotion motion_of(const Grains& g, std::size_t i, double dt) {
  return {{g.x[i], g.y[i]}, {g.vx[i] * dt, g.vy[i] * dt}, g.omega[i] * dt, g.r[i]};
}

template <ContactMechanisms M>
ForcePassStats force_pass_impl(Grains& g, Walls& walls, ContactStore& store,
                               const ForcePassInput& in) {
  ForcePassStats stats;
  const double dt = in.dt;
  if (in.record) in.record->assign(store.size(), ContactLoads{});
  // Local copies: the stores into the grain arrays cannot alias them, so what the law derives
  // from the parameters alone (1/k, 1/dt) stays out of the loop.
  const ContactParams pg = *in.grain_contact;
  const ContactParams pw = *in.wall_contact;
  for (std::size_t c = 0; c < store.size(); ++c) {
    const PairKey key = store.keys[c];
    ContactHistory& h = store.history[c];
    const std::size_t i = key.a;
    const DiskMotion a = motion_of(g, i, dt);
    ContactFrame frame;
    Vec2 relative_displacement;
    const ContactParams* params = &pg;
    Wall* wall = nullptr;
    DiskMotion b;
    if (!key.is_wall()) {
      const std::size_t j = key.b;
      const Vec2 branch = a.centre - Vec2{g.x[j], g.y[j]};
      const double reach = a.r + g.r[j];
      if (dot(branch, branch) >= reach * reach && !(h.u_n_prev > 0.0)) {
        h = {0.0, 0.0, 0.0, kUnknown};  // apart, and already apart last step
        continue;
      }
      b = motion_of(g, j, dt);
      frame = disk_disk_frame(a, b);
      relative_displacement = a.displacement - b.displacement;
    } else {
      wall = &walls[key.wall_index()];
      params = &pw;
      const WallPoint wp = closest_point(*wall, a.centre);
      if (wp.distance >= a.r && !(h.u_n_prev > 0.0)) {
        h = {0.0, 0.0, 0.0, kUnknown};
        continue;
      }
      const WallMotion wm{wp.normal, wp.point, wall_point_displacement(*wall, a.centre, dt),
                          wall->omega * dt};
      frame = disk_wall_frame(a, wm);
      relative_displacement = a.displacement - wm.point_displacement;
      b.r = a.r;  // the wall's image grain
    }
    // A pair met for the first time already overlapping: its previous overlap from the motion.
    if (std::isnan(h.u_n_prev)) h.u_n_prev = frame.inc.u_n + dot(relative_displacement, frame.n);

    const ContactResult result = contact_law<M>(*params, frame.inc, h, dt);
    h = result.history;
    stats.dissipated += result.loads.dissipated;
    if (in.record) (*in.record)[c] = result.loads;
    if (frame.inc.u_n <= 0.0) {
      h.u_n_prev = kUnknown;
      continue;
    }
    ++stats.active;
    stats.sliding += result.loads.sliding;
    if constexpr (M.rolling_force)
      stats.rolling_force_work += rolling_force_excess_work(frame, a, b, wall != nullptr,
                                                            result.loads.f_r, params->rolling_force);
    const PairLoads loads = distribute_loads(frame, a.r, b.r, result.loads, params->rolling_force);
    g.fx[i] += loads.force_a.x;
    g.fy[i] += loads.force_a.y;
    g.moment[i] += loads.moment_a;
    if (!wall) {
      const std::size_t j = key.b;
      g.fx[j] += loads.force_b.x;
      g.fy[j] += loads.force_b.y;
      g.moment[j] += loads.moment_b;
    } else {
      // The wall takes the opposite of what A gets, moments taken about its pivot.
      const double moment_about_pivot = cross(a.centre - wall->pivot, loads.force_a) + loads.moment_a;
      wall->force = wall->force - loads.force_a;
      wall->moment -= moment_about_pivot;
      // Power of the wall's prescribed motion on A, over the coming step.
      stats.wall_work +=
          (dot(loads.force_a, wall->velocity) + moment_about_pivot * wall->omega) * dt;
    }
  }
  return stats;
}

}  // namespace

ForcePassStats force_pass(Grains& grains, Walls& walls, ContactStore& store,
                          const ForcePassInput& input) {
  const ContactMechanisms a = mechanisms_used(*input.grain_contact);
  const ContactMechanisms b = mechanisms_used(*input.wall_contact);
  const bool rolling_force = a.rolling_force || b.rolling_force;
  const bool rolling_moment = a.rolling_moment || b.rolling_moment;
  if (rolling_force && rolling_moment)
    return force_pass_impl<ContactMechanisms{true, true}>(grains, walls, store, input);
  if (rolling_force)
    return force_pass_impl<ContactMechanisms{true, false}>(grains, walls, store, input);
  if (rolling_moment)
    return force_pass_impl<ContactMechanisms{false, true}>(grains, walls, store, input);
  return force_pass_impl<ContactMechanisms{false, false}>(grains, walls, store, input);
}

}  // namespace rolldem
