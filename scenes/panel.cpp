#include "panel.h"

#include <algorithm>
#include <limits>

#include "hex_lattice.h"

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
  return {0.006, 0.012, 0.018, 0.036};
}

Panel build_panel(Simulation& sim, const PanelDef& def) {
  HexLatticeDef lattice;
  if (def.grains == PanelGrains::large) {
    lattice.columns = 50;
    lattice.rows = 25;
    lattice.r = 0.010;
  }
  lattice.transpose = def.rows_horizontal;
  add_hex_lattice(sim, lattice);
  sim.grain_contact = def.contact;
  sim.wall_contact = def.contact;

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
  // The grains that touch a plate line (y_min below, y_max above) ride on it.
  const double touch = 1e-6 * lattice.r;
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
