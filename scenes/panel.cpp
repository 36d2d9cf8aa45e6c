#include "panel.h"

#include <algorithm>
#include <limits>

#include "hex_lattice.h"
#include "random_packing.h"

namespace rolldem {

ContactParams panel_contact(RollingCase rolling) {
  ContactParams p;  // Table I
  p.normal_law = NormalLaw::exponential;
  switch (rolling) {
    case RollingCase::none:
      p.k_r = p.c_r = 0.0;
      p.k_theta = p.c_theta = 0.0;
      break;
    case RollingCase::A:
      p.k_r = p.c_r = 0.0;
      break;
    case RollingCase::B:
      p.k_r = 1e6;
      break;
    case RollingCase::C:
      p.k_r = 1e8;
      break;
  }
  return p;
}

std::vector<double> panel_paper_snapshots(PanelGrains grains) {
  if (grains == PanelGrains::large) return {0.018};
  if (grains == PanelGrains::random) return {0.012, 0.12, 0.30, 0.432};
  return {0.006, 0.012, 0.018, 0.036};
}

double panel_load(const Simulation& sim, const Panel& panel) {
  return sim.last_step().plate_load_top + sim.walls[panel.top_wall].force.y;
}

Panel build_panel(Simulation& sim, const PanelDef& def) {
  double r_min = 0.005;
  if (def.grains == PanelGrains::random) {
    RandomPackingDef packing;
    packing.seed = def.seed;
    add_random_packing(sim, packing);
    r_min = *std::min_element(packing.radii.begin(), packing.radii.end());
  } else {
    HexLatticeDef lattice;
    if (def.grains == PanelGrains::large) {
      lattice.columns = 50;
      lattice.rows = 25;
      lattice.r = 0.010;
    }
    lattice.transpose = def.rows_horizontal;
    add_hex_lattice(sim, lattice);
    r_min = lattice.r;
  }
  sim.grain_contact = def.contact;

  Grains& g = sim.grains;
  Panel panel;
  double y_min = std::numeric_limits<double>::infinity(), y_max = -y_min;
  double x_min = y_min, x_max = y_max;
  for (std::size_t i = 0; i < g.size(); ++i) {
    y_min = std::min(y_min, g.y[i] - g.r[i]);
    y_max = std::max(y_max, g.y[i] + g.r[i]);
    x_min = std::min(x_min, g.x[i] - g.r[i]);
    x_max = std::max(x_max, g.x[i] + g.r[i]);
  }
  panel.width = x_max - x_min;
  panel.height = y_max - y_min;
  // The plates themselves: rigid walls along the panel's top and bottom, reaching out a panel
  // width on either side, so that no grain can cross them; grains touch them with the contact
  // law, the sliding coefficient being the plate's. The top one moves down with the loading.
  ContactParams plate_law = def.contact;
  plate_law.mu_s = def.plate_mu;
  sim.wall_contact = plate_law;
  Wall bottom_plate, top_plate;
  bottom_plate.p0 = {x_min - panel.width, y_min};
  bottom_plate.p1 = {x_max + panel.width, y_min};
  bottom_plate.pivot = {0.5 * (x_min + x_max), y_min};
  top_plate.p0 = {x_min - panel.width, y_max};
  top_plate.p1 = {x_max + panel.width, y_max};
  top_plate.pivot = {0.5 * (x_min + x_max), y_max};
  top_plate.velocity = {0.0, -def.rate};
  panel.bottom_wall = sim.walls.size();
  sim.walls.push_back(bottom_plate);
  panel.top_wall = sim.walls.size();
  sim.walls.push_back(top_plate);

  // The grains that touch a plate line (y_min below, y_max above) ride on it: held vertically
  // ("vertical sticking"), sliding on it with Coulomb friction.
  const double touch = 1e-6 * r_min;
  sim.plates.law = {def.contact.k_s, def.contact.c_s};
  sim.plates.mu = def.plate_mu;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const bool bottom = g.y[i] - g.r[i] <= y_min + touch;
    const bool top = g.y[i] + g.r[i] >= y_max - touch;
    if (!bottom && !top) continue;
    g.held[i] = hold_y;
    g.vy[i] = top ? -def.rate : 0.0;
    (top ? panel.top : panel.bottom).push_back(static_cast<std::uint32_t>(i));
    sim.plates.contacts.push_back({static_cast<std::uint32_t>(i), top ? +1 : -1, 0.0});
  }
  return panel;
}

}  // namespace rolldem
