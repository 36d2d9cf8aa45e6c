// The panel in uniaxial compression (section 6.1; MODEL.md section 7): a hexagonal packing of
// S.G. or L.G. grains, or the R.G. random packing, between rigid plates. The grains touching a plate are held vertically
// and follow it (the top one moves down at `rate`, the bottom one stays), and slide on it with
// Coulomb friction; the plates are also walls that every other grain meets with the contact law
// (sliding coefficient plate_mu), so nothing crosses them; the sides are free; gravity is off.
// Load = the vertical force on the top plate: from the held grains and from wall contacts.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "simulation.h"

namespace rolldem {

enum class PanelGrains { small, large, random };
enum class RollingCase { none, A, B, C };

// Table I with the paper's rolling case: none (k_r = 0, k_theta = 0), A (k_r = 0,
// k_theta = 2.5), B (k_r = 1e6, k_theta = 2.5), C (k_r = 1e8, k_theta = 2.5). A mechanism a
// case switches off loses its dashpot too (c_r or c_theta = 0): "no rolling resistance".
ContactParams panel_contact(RollingCase rolling);

struct PanelDef {
  PanelGrains grains = PanelGrains::small;
  bool rows_horizontal = false;  // MODEL.md section 7: close-packed lines vertical by default
  ContactParams contact = panel_contact(RollingCase::C);
  double plate_mu = 0.5;         // grain-plate sliding coefficient, -
  double rate = 0.3;             // top plate speed, m/s
  std::uint64_t seed = 1;        // R.G. packing (scenes/random_packing.h)
};

// What the scene built: which grains ride on which plate, and the panel's extent.
struct Panel {
  std::vector<std::uint32_t> top, bottom;  // grains held by the top / bottom plate
  double width = 0.0, height = 0.0;        // m
  std::size_t bottom_wall = 0, top_wall = 1;  // indices in Simulation::walls
};

// The vertical force the top plate carries (N): the held grains' support plus the wall contacts.
double panel_load(const Simulation& sim, const Panel& panel);

// Adds the grains and the plate boundary to `sim` (empty on entry).
Panel build_panel(Simulation& sim, const PanelDef& def);

// The paper's snapshot displacements (m): S.G. 0.6, 1.2, 1.8, 3.6 cm; L.G. 1.8 cm; R.G. 1.2, 12,
// 30, 43.2 cm.
std::vector<double> panel_paper_snapshots(PanelGrains grains);

}  // namespace rolldem
