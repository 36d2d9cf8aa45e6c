#include "slope.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "hex_lattice.h"

namespace rolldem {

ContactParams slope_contact(SlopeMode mode) {
  ContactParams p;  // Table II
  p.normal_law = NormalLaw::linear;
  p.k_n = 5e6;
  p.k_s = 2e6;
  p.k_r = 2e2;
  p.k_theta = 1.0;
  p.c_n = p.c_s = p.c_r = p.c_theta = 0.4;
  p.mu_s = 0.5;
  p.mu_r = 0.05;
  p.rolling_eccentricity = 5e-5;
  if (mode == SlopeMode::avalanche) p.c_n = p.c_s = p.c_r = p.c_theta = 0.0;
  if (mode == SlopeMode::cracking) {  // Table III
    p.k_n = 5e8;
    p.k_s = 2e8;
  }
  return p;
}

SlopeDef slope_paper_def(SlopeMode mode) {
  SlopeDef d;
  d.mode = mode;
  d.contact = slope_contact(mode);
  if (mode == SlopeMode::avalanche) {
    d.body_force = 10.0;
    d.body_force_ramp = 226.4;
  }
  if (mode == SlopeMode::cracking) {
    d.b = 0.605;
    d.H = 0.355;
    d.L = 0.30;
    d.a = 0.20;
    d.rate = 6.9;
  }
  return d;
}

std::vector<double> slope_paper_snapshots(SlopeMode mode) {
  if (mode == SlopeMode::avalanche) return {0.033, 0.048, 0.078, 0.108};
  if (mode == SlopeMode::cracking) return {0.021, 0.024};
  return {0.03, 0.06, 0.09};
}

Slope build_slope(Simulation& sim, const SlopeDef& def) {
  Slope slope;
  slope.width = def.b + def.L;
  const double r = def.r;
  // A lattice over the bounding rectangle (rows horizontal), then the grains inside the slope.
  HexLatticeDef lattice;
  lattice.r = r;
  lattice.rho = def.rho;
  lattice.transpose = true;
  lattice.columns = static_cast<int>(std::floor((def.H - 2.0 * r) / (std::sqrt(3.0) * r))) + 1;
  lattice.rows = static_cast<int>(std::floor(slope.width / (2.0 * r) + 1e-9));
  Simulation scratch;
  add_hex_lattice(scratch, lattice);
  const MassProperties mass = mass_properties(lattice.mass_model, def.rho, r, lattice.thickness);
  const double face_length = std::hypot(def.b, def.H);
  const double eps = 1e-9 * r;
  for (std::size_t i = 0; i < scratch.grains.size(); ++i) {
    const double x = scratch.grains.x[i], y = scratch.grains.y[i];
    // Distance behind the face line (0,0)-(b,H), positive inside the slope.
    const double behind_face = (def.H * x - def.b * y) / face_length;
    const bool inside = x + r <= slope.width + eps && y + r <= def.H + eps && behind_face >= r - eps;
    if (inside) sim.grains.add({x, y}, r, mass);
  }
  Grains& g = sim.grains;
  sim.grain_contact = sim.wall_contact = def.contact;

  // Boundaries: the bottom row on the bottom surface, the last grain of each row at the right.
  sim.plates.law = {def.contact.k_s, def.contact.c_s};
  sim.plates.mu = def.contact.mu_s;
  sim.plates.rolling_force = {def.contact.k_r, def.contact.c_r};
  sim.plates.mu_r = def.contact.mu_r;
  sim.plates.rolling_mode = def.contact.rolling_force;
  sim.plates.rolling = {def.contact.k_theta, def.contact.c_theta};
  sim.plates.rolling_eccentricity = def.contact.rolling_eccentricity;
  double right_most = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < g.size(); ++i) {
    right_most = std::max(right_most, g.x[i]);
    slope.crest = std::max(slope.crest, g.y[i] + r);
  }
  for (std::size_t i = 0; i < g.size(); ++i) {
    const auto id = static_cast<std::uint32_t>(i);
    if (g.y[i] - r <= eps) {
      g.held[i] |= hold_y;
      slope.bottom.push_back(id);
      sim.plates.contacts.push_back({id, -1, 0.0});
    }
    // The row's last grain: the long rows' touches x = b + L, the short rows' is a radius short.
    if (g.x[i] >= right_most - r - eps) {
      g.held[i] |= hold_x;
      slope.right.push_back(id);
    }
  }

  Wall bottom, right, footing;
  bottom.p0 = {-slope.width, 0.0};
  bottom.p1 = {2.0 * slope.width, 0.0};
  right.p0 = {slope.width, -def.H};
  right.p1 = {slope.width, 2.0 * def.H};
  // The footing, parked a diameter above the crest until place_footing.
  const double parked = slope.crest + 2.0 * r;
  footing.p0 = {def.b, parked};
  footing.p1 = {def.b + def.a, parked};
  footing.pivot = {def.b + 0.5 * def.a, parked};
  sim.walls.push_back(bottom);
  sim.walls.push_back(right);
  slope.footing_wall = sim.walls.size();
  sim.walls.push_back(footing);
  const double inertia = def.footing_inertia > 0.0
                             ? def.footing_inertia
                             : bar_inertia(def.a / (2.0 * r) * mass.m, def.a);
  sim.footings.push_back({slope.footing_wall, inertia});

  sim.body_force.direction = {0.0, -1.0};
  sim.body_force.magnitude = def.body_force;
  sim.body_force.ramp_rate = def.body_force_ramp;
  return slope;
}

std::vector<double> place_footing(Simulation& sim, Slope& slope, const SlopeDef& def) {
  const Grains& g = sim.grains;
  Wall& w = sim.walls[slope.footing_wall];
  const double x0 = w.p0.x, x1 = w.p1.x;
  // Height of the underside at which grain i would just touch it (centre over the span: its
  // top; beyond an end by dx < r: where the end point meets the disk).
  auto touch_height = [&](std::size_t i) {
    const double dx = g.x[i] < x0 ? x0 - g.x[i] : g.x[i] > x1 ? g.x[i] - x1 : 0.0;
    return dx < g.r[i] ? g.y[i] + std::sqrt(g.r[i] * g.r[i] - dx * dx)
                       : -std::numeric_limits<double>::infinity();
  };
  double height = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < g.size(); ++i) height = std::max(height, touch_height(i));
  std::vector<double> levers;
  for (std::size_t i = 0; i < g.size(); ++i)
    if (g.x[i] >= x0 && g.x[i] <= x1 && g.y[i] + g.r[i] >= height - g.r[i])
      levers.push_back(g.x[i] - w.pivot.x);
  const double shift = height - w.pivot.y;
  w.p0.y += shift;
  w.p1.y += shift;
  w.pivot.y += shift;
  w.velocity = {0.0, -def.rate};
  slope.footing_y0 = w.pivot.y;
  return levers;
}

double footing_displacement(const Simulation& sim, const Slope& slope) {
  return slope.footing_y0 - sim.walls[slope.footing_wall].pivot.y;
}

double footing_reaction(const Simulation& sim, const Slope& slope) {
  return sim.walls[slope.footing_wall].force.y;
}

}  // namespace rolldem
