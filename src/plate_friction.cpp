#include "plate_friction.h"

#include <algorithm>

namespace rolldem {

PlateFrictionStats apply_plate_friction(Grains& g, PlateFriction& plates, double body_accel_y,
                                        double dt) {
  PlateFrictionStats stats;
  for (PlateContact& c : plates.contacts) {
    const std::size_t i = c.grain;
    // Support force of the plate on the grain; the plate can only push.
    const double fy_ext = g.has_external_loads() ? g.fy_ext[i] : 0.0;
    const double support = -(g.fy[i] + fy_ext + g.m[i] * body_accel_y);
    const double normal = std::max(0.0, c.side > 0 ? -support : support);
    (c.side > 0 ? stats.load_top : stats.load_bottom) += normal;
    // Slip of the grain's contact point (at side r e_y) on the plate, which moves vertically;
    // force and increments along +x.
    const double slip = (g.vx[i] - c.side * g.r[i] * g.omega[i]) * dt;
    const CappedResult f = capped_spring_dashpot(plates.law, c.spring, slip, plates.mu * normal, dt);
    detail::TangentialForces t{f.value, 0.0, f.spring, 0.0, f.dissipated, f.capped};
    if (plates.mu_r > 0.0) {
      // du_r = r dtheta along the contact's tangent, which is +x below the grain, -x above it.
      const double roll = -c.side * g.r[i] * g.omega[i] * dt;
      const CappedResult fr = capped_spring_dashpot(plates.rolling_force, c.rolling_spring, roll,
                                                    plates.mu_r * normal, dt);
      t.f_r = fr.value;
      t.spring_r = fr.spring;
      t.dissipated += fr.dissipated;
      detail::total_tangential_cap(t, plates.mu * normal, slip, roll, c.spring, c.rolling_spring,
                                   plates.law.k, plates.rolling_force.k);
      // Against a wall the two readings give the same moment; `paper` adds F_r as a force at the
      // contact point, which then works on the slip (force_pass.h).
      if (plates.rolling_mode == RollingForceMode::paper)
        stats.rolling_force_work += t.f_r * (slip - roll);
    }
    c.spring = t.spring_s;
    c.rolling_spring = t.spring_r;
    stats.dissipated += t.dissipated;
    g.fx[i] += t.f_s + (plates.rolling_mode == RollingForceMode::paper ? t.f_r : 0.0);
    g.moment[i] -= c.side * g.r[i] * (t.f_s + t.f_r);  // (side r e_y) x (F e_x)
    if (plates.rolling_eccentricity > 0.0) {
      const CappedResult m = capped_spring_dashpot(plates.rolling, c.moment_spring, g.omega[i] * dt,
                                                   plates.rolling_eccentricity * normal, dt);
      c.moment_spring = m.spring;
      stats.dissipated += m.dissipated;
      g.moment[i] += m.value;
    }
  }
  return stats;
}

double plate_stored_energy(const PlateFriction& plates) {
  double sum = 0.0;
  for (const PlateContact& c : plates.contacts)
    sum += spring_energy(c.spring, plates.law.k) + spring_energy(c.rolling_spring, plates.rolling_force.k) +
           spring_energy(c.moment_spring, plates.rolling.k);
  return sum;
}

}  // namespace rolldem
