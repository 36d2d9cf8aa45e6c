// The panel's hexagonal packing (MODEL.md section 7): columns of touching grains 2r apart
// along the column, sqrt(3) r between columns, alternating `rows` and `rows - 1` grains, the
// shorter columns offset by r. Used by the benchmark, the stability tests and the panel.
#pragma once

#include "simulation.h"

namespace rolldem {

struct HexLatticeDef {
  int columns = 100;            // S.G.: 100 columns
  int rows = 50;                // grains in the long columns (short ones have rows - 1)
  double r = 0.005;             // m
  double rho = 2000.0;          // kg/m^3
  MassModel mass_model = MassModel::sphere;
  double thickness = 1.0;       // m, disk mass model only
  double compression = 0.0;     // spacing shrunk by this fraction (closes contacts), -
  bool hold_perimeter = false;  // hold every DOF of the outer grains (confines the packing)
  bool transpose = false;       // swap x and y: the close-packed lines run horizontally
};

// Adds the grains to `sim` (positions from the lower-left grain at (r, r)); returns how many.
std::size_t add_hex_lattice(Simulation& sim, const HexLatticeDef& def);

}  // namespace rolldem
