#include "plate_friction.h"

#include <algorithm>

namespace rolldem {

PlateFrictionStats apply_plate_friction(Grains& g, PlateFriction& plates, double body_accel_y,
                                        double dt) {
  PlateFrictionStats stats;
  for (PlateContact& c : plates.contacts) {
    const std::size_t i = c.grain;
    // Support force of the plate on the grain; the plate can only push.
    const double support = -(g.fy[i] + g.fy_ext[i] + g.m[i] * body_accel_y);
    const double normal = std::max(0.0, c.side > 0 ? -support : support);
    (c.side > 0 ? stats.load_top : stats.load_bottom) += normal;
    // Slip of the grain's contact point (at side r e_y) on the plate, which moves vertically.
    const double slip = (g.vx[i] - c.side * g.r[i] * g.omega[i]) * dt;
    const CappedResult f = capped_spring_dashpot(plates.law, c.spring, slip, plates.mu * normal, dt);
    c.spring = f.spring;
    stats.dissipated += f.dissipated;
    g.fx[i] += f.value;
    g.moment[i] -= c.side * g.r[i] * f.value;  // (side r e_y) x (F e_x)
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
    sum += spring_energy(c.spring, plates.law.k) + spring_energy(c.moment_spring, plates.rolling.k);
  return sum;
}

}  // namespace rolldem
