#include "hex_lattice.h"

#include <cmath>

namespace rolldem {

std::size_t add_hex_lattice(Simulation& sim, const HexLatticeDef& def) {
  const double spacing = 2.0 * def.r * (1.0 - def.compression);
  const double column_gap = std::sqrt(3.0) * def.r * (1.0 - def.compression);
  const MassProperties mass = mass_properties(def.mass_model, def.rho, def.r, def.thickness);
  std::size_t added = 0;
  for (int col = 0; col < def.columns; ++col) {
    const bool long_column = col % 2 == 0;
    const int count = long_column ? def.rows : def.rows - 1;
    const double y0 = def.r + (long_column ? 0.0 : 0.5 * spacing);
    for (int k = 0; k < count; ++k) {
      Vec2 position{def.r + col * column_gap, y0 + k * spacing};
      if (def.transpose) position = {position.y, position.x};
      const std::size_t i = sim.grains.add(position, def.r, mass);
      const bool edge = col == 0 || col == def.columns - 1 || k == 0 || k == count - 1;
      if (def.hold_perimeter && edge) sim.grains.held[i] = hold_all;
      ++added;
    }
  }
  return added;
}

}  // namespace rolldem
