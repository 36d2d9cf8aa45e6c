// The dense hexagonal panel the benchmark tools time (rolldem-bench): the
// S.G. packing of any size, pre-compressed so that every contact is closed, its perimeter held so
// that they stay closed, under Table I's law with one of the paper's rolling cases.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

#include "hex_lattice.h"
#include "panel.h"

namespace rolldem {

inline constexpr double kBenchSkin = 5e-4;         // m, the broad phase's (Simulation's) skin
inline constexpr double kBenchCompression = 1e-4;  // spacing shrink that closes the contacts, -

// The median the benchmark tools report of their repeats (of an even count, the upper middle).
inline double median_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// Into `sim` (made with kBenchSkin): the law and `columns` x `rows` grains; returns how many.
inline std::size_t add_bench_panel(Simulation& sim, int columns, int rows, RollingCase rolling,
                                   double compression = kBenchCompression) {
  sim.grain_contact = sim.wall_contact = panel_contact(rolling);  // Table I with the rolling case
  HexLatticeDef def;
  def.columns = columns;
  def.rows = rows;
  def.compression = compression;
  def.hold_perimeter = true;
  sim.grains.reserve(std::size_t(columns) * std::size_t(rows));
  return add_hex_lattice(sim, def);
}

}  // namespace rolldem
