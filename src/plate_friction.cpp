#include "plate_friction.h"

#include <algorithm>
#include <utility>

namespace rolldem {

namespace {

// One contact: its friction onto its grain's loads, its springs advanced; what it adds to the
// stats.
PlateContactOutcome apply_contact(Grains& g, const PlateFriction& plates, PlateContact& c,
                                  double body_accel_y, double dt) {
  PlateContactOutcome out;
  const std::size_t i = c.grain;
  // Support force of the plate on the grain; the plate can only push.
  const double fy_ext = g.has_external_loads() ? g.fy_ext[i] : 0.0;
  const double support = -(g.fy[i] + fy_ext + g.m[i] * body_accel_y);
  const double normal = std::max(0.0, c.side > 0 ? -support : support);
  out.normal = normal;
  // Slip of the grain's contact point (at side r e_y) on the plate, which moves vertically;
  // force and increments along +x.
  const double r = std::as_const(g).r[i];  // read only: no write access (grain_records.h)
  const double slip = (g.vx[i] - c.side * r * g.omega[i]) * dt;
  const CappedResult f = capped_spring_dashpot(plates.law, c.spring, slip, plates.mu * normal, dt);
  detail::TangentialForces t{f.value, 0.0, f.spring, 0.0, f.dissipated, f.capped};
  if (plates.mu_r > 0.0) {
    // du_r = r dtheta along the contact's tangent, which is +x below the grain, -x above it.
    const double roll = -c.side * r * g.omega[i] * dt;
    const CappedResult fr = capped_spring_dashpot(plates.rolling_force, c.rolling_spring, roll,
                                                  plates.mu_r * normal, dt);
    t.f_r = fr.value;
    t.spring_r = fr.spring;
    t.dissipated += fr.dissipated;
    detail::total_tangential_cap(t, plates.mu * normal, slip, roll, c.spring, c.rolling_spring,
                                 plates.law.k, plates.rolling_force.k);
    // Against a wall the two readings give the same moment; `paper` adds F_r as a force at the
    // contact point, which then works on the slip (force_pass.h).
    out.rolling_work = t.f_r * (slip - roll);
  }
  c.spring = t.spring_s;
  c.rolling_spring = t.spring_r;
  out.dissipated_sliding = t.dissipated;
  g.fx[i] += t.f_s + (plates.rolling_mode == RollingForceMode::paper ? t.f_r : 0.0);
  g.moment[i] -= c.side * r * (t.f_s + t.f_r);  // (side r e_y) x (F e_x)
  if (plates.rolling_eccentricity > 0.0) {
    const CappedResult m = capped_spring_dashpot(plates.rolling, c.moment_spring, g.omega[i] * dt,
                                                 plates.rolling_eccentricity * normal, dt);
    c.moment_spring = m.spring;
    out.dissipated_moment = m.dissipated;
    g.moment[i] += m.value;
  }
  return out;
}

// Adds one contact's outcome to the stats: only the terms the mechanisms in use give.
void add_outcome(PlateFrictionStats& stats, const PlateFriction& plates, const PlateContact& c,
                 const PlateContactOutcome& out) {
  (c.side > 0 ? stats.load_top : stats.load_bottom) += out.normal;
  if (plates.mu_r > 0.0 && plates.rolling_mode == RollingForceMode::paper)
    stats.rolling_force_work += out.rolling_work;
  stats.dissipated += out.dissipated_sliding;
  if (plates.rolling_eccentricity > 0.0) stats.dissipated += out.dissipated_moment;
}

}  // namespace

PlateFrictionStats apply_plate_friction(Grains& g, PlateFriction& plates, double body_accel_y,
                                        double dt) {
  PlateFrictionStats stats;
  for (PlateContact& c : plates.contacts)
    add_outcome(stats, plates, c, apply_contact(g, plates, c, body_accel_y, dt));
  return stats;
}

void apply_plate_contacts(Grains& g, PlateFriction& plates, double body_accel_y, double dt,
                          std::size_t first, std::size_t last, PlateContactOutcome* outcome) {
  for (std::size_t k = first; k < last; ++k)
    outcome[k] = apply_contact(g, plates, plates.contacts[k], body_accel_y, dt);
}

PlateFrictionStats sum_plate_outcomes(const PlateFriction& plates,
                                      const PlateContactOutcome* outcome) {
  PlateFrictionStats stats;
  for (std::size_t k = 0; k < plates.contacts.size(); ++k)
    add_outcome(stats, plates, plates.contacts[k], outcome[k]);
  return stats;
}

bool plate_contacts_in_grain_order(const PlateFriction& plates) {
  return std::is_sorted(plates.contacts.begin(), plates.contacts.end(),
                        [](const PlateContact& a, const PlateContact& b) { return a.grain < b.grain; });
}

std::pair<std::size_t, std::size_t> plate_contacts_of_grains(const PlateFriction& plates,
                                                              std::size_t begin, std::size_t end) {
  const auto at = [&](std::size_t grain) {
    return static_cast<std::size_t>(
        std::partition_point(plates.contacts.begin(), plates.contacts.end(),
                             [&](const PlateContact& c) { return c.grain < grain; }) -
        plates.contacts.begin());
  };
  return {at(begin), at(end)};
}

double plate_stored_energy(const PlateFriction& plates) {
  double sum = 0.0;
  for (const PlateContact& c : plates.contacts)
    sum += spring_energy(c.spring, plates.law.k) + spring_energy(c.rolling_spring, plates.rolling_force.k) +
           spring_energy(c.moment_spring, plates.rolling.k);
  return sum;
}

}  // namespace rolldem
