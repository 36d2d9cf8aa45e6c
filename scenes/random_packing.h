// The panel's R.G. assembly (MODEL.md section 7): `count` grains with radii drawn at random
// from a few values, packed densely and without overlaps in the rectangle [0, width] x
// [0, height], reproducibly from a seed (bit for bit on one platform and build: one thread,
// std::mt19937_64 and the standard library's distributions, no time-dependent decisions).
//
// How it is made: soft-disk jamming after thermal annealing. Internally lengths are in units of
// the mean of `radii`; grains repel harmonically (unit stiffness) from each other and from the
// four sides; unit masses; double precision.
//  1. Radii. `balanced` (default): equal shares of each value (the remainder of count / k to
//     randomly chosen values), shuffled with std::mt19937_64(seed); so each grain's radius is
//     uniform over the values and the solid fraction is the count's expected one (R.G.: 0.8438,
//     exactly 0.84376-0.84388 by the remainder). `balanced = false`: independent draws; the
//     fraction then scatters by +-0.0055 (1 sigma) between seeds for R.G., and draws above about
//     0.846 cannot be packed at random in this box (see below): make_random_packing throws.
//  2. Centres uniform at random; the overlaps relaxed by FIRE at radii x anneal_scale_start.
//  3. Annealing: molecular dynamics (velocity Verlet, velocities rescaled to the temperature
//     every 10 steps) at kT = anneal_temperature while the radii grow linearly from
//     anneal_scale_start (0.97, solid fraction 0.79) to anneal_scale_end (1.01, 0.86),
//     anneal_steps steps of anneal_dt. A zero-temperature compression is not dense enough:
//     measured (quasi-static FIRE growth to jamming, R.G. radii, seeds 1-2), the grains jam at
//     0.836 in the box with four walls (0.840 with periodic sides, 0.844 fully periodic), below
//     the 0.8438 needed. The annealed packings jam at 0.8446-0.8458.
//  4. Jamming: FIRE over the positions and the radius scale s (one more degree of freedom,
//     Lubachevsky-Stillinger-like growth done quasi-statically) under a pressure that holds a
//     mean overlap of jam_overlap (1e-5 mean radii): s settles at the jamming scale s_J.
//  5. The radii are set to their true size (s = 1). If every centre distance is at least the
//     radius sum and every centre at least its radius from the sides (with a relative margin of
//     1e-7) the packing is kept: its contacts become gaps of at most (s_J - 1)(r_a + r_b),
//     microns. Otherwise the annealing goes on (extra_steps more, up to max_rounds rounds) and
//     step 4 is repeated.
//  5b. If s_J - 1 > compact_above (0.002: fewer grains than the box holds, which R.G. is not),
//     the packing would be loose everywhere; with compact_sideways it is instead compacted
//     sideways at its true size (the right side as a piston, FIRE) and centred, leaving two
//     equal free strips at the sides (RandomPacking::span < width).
//  6. The grains within 1% of their radius of the bottom or top line are moved onto it where no
//     neighbour is in the way, so the plates touch a layer of grains exactly.
//
// Measured for R.G. (default def; Release build, 2-core development machine, 30 seeds; seed 1
// in brackets): all fit in the first round; solid fraction 0.84376-0.84388 (0.84388); jamming
// scale s_J 1.0005-1.0012 (1.00066); no overlap, smallest gap 0.4-9 um (1.3 um); grain-grain
// near contacts (gap < 1% of the mean radius, 58 um) per grain 3.78-3.86 (3.84), frictionless
// isostatic being 4 without rattlers; grains with fewer than 2 near contacts 3.4-4.9% (3.8%);
// 48-62 grains on each plate (57 bottom, 52 top), covering 72-90% of the width with no hole
// wider than 2.9 cm; left and right sides within 10 um; 1.8-2.3 s (1.9 s), 75% of it annealing.
// The packing is amorphous and mixed: among the near contacts 33.8% join equal radii, as in a
// plain zero-temperature quench of the same grains (34.1%); no crystal is seeded. A dense random
// packing of these disks jams at 0.84-0.85, so 0.8438 in a box with four flat walls is near the
// top of that range, which is why the annealing is needed and why its margin is small
// (s_J - 1 ~ 1e-3).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "simulation.h"

namespace rolldem {

struct RandomPackingDef {
  int count = 3679;
  std::vector<double> radii{0.00435, 0.0058, 0.00725};  // m, each drawn with probability 1/k
  double width = 0.80, height = 0.60;                    // m
  std::uint64_t seed = 1;
  bool balanced = true;  // equal shares of the radii, shuffled (see above); false: independent draws
  // Grains added to a Simulation (add_random_packing), as HexLatticeDef.
  double rho = 2000.0;  // kg/m^3
  MassModel mass_model = MassModel::sphere;
  double thickness = 1.0;  // m, disk mass model only
  // Generation (reduced units: lengths over the mean of `radii`, unit stiffness and mass).
  double anneal_scale_start = 0.97;  // radius scale where the annealing starts
  double anneal_scale_end = 1.01;    // and where it ends
  double anneal_temperature = 1e-3;  // kT of the annealing, in stiffness x (mean radius)^2
  int anneal_steps = 20000;          // MD steps of the first annealing round
  double anneal_dt = 0.4;            // MD time step (a contact lasts about 2.2)
  int extra_steps = 10000;           // MD steps of each further round
  int max_rounds = 6;                // rounds before giving up (std::runtime_error)
  double jam_overlap = 1e-5;         // mean overlap the jammed packing holds, in mean radii
  bool compact_sideways = true;      // step 5b: compact a loose packing sideways
  double compact_above = 0.002;      // when s_J - 1 exceeds this
  // Statistics: a near contact is a gap below near_gap x mean radius; a grain touches a
  // plate within touch_tolerance.
  double near_gap = 0.01;
  double touch_tolerance = 1e-6;  // m
};

struct RandomPacking {
  std::vector<Vec2> centres;    // m, in the order of the draw
  std::vector<double> radii;    // m
  double width = 0.0, height = 0.0;  // m
  double solid_fraction = 0.0;  // sum(pi r^2) / (width height)
  double jamming_scale = 0.0;   // s_J: the radii could grow by this factor before jamming
  double span = 0.0;            // width the packing spans (< width after step 5b), m
  double min_gap = 0.0;         // smallest surface gap between two grains, m (>= 0)
  double min_wall_gap = 0.0;    // smallest gap between a grain and a side of the rectangle, m
  double coordination = 0.0;    // grain-grain near contacts per grain (2 x pairs / count)
  std::size_t near_pairs = 0;   // grain-grain near contacts
  std::size_t rattlers = 0;     // grains with fewer than 2 near contacts (grains and sides)
  std::vector<std::uint32_t> bottom, top;  // grains touching y = 0 / y = height
  int rounds = 0;               // annealing rounds used
};

// Builds the packing (throws std::invalid_argument for a bad def, std::runtime_error if it
// does not fit after max_rounds annealing rounds).
RandomPacking make_random_packing(const RandomPackingDef& def);

// Surface-gap statistics of a packing as RandomPacking reports them (near contacts, rattlers,
// plates, smallest gaps); make_random_packing fills them with this.
void measure_random_packing(RandomPacking& packing, double near_gap, double touch_tolerance);

// Adds the grains of `packing` to `sim` at rest (mass from def.rho, mass_model, thickness);
// returns how many.
std::size_t add_random_packing(Simulation& sim, const RandomPacking& packing,
                               const RandomPackingDef& def);
// make_random_packing, then add_random_packing; returns the packing.
RandomPacking add_random_packing(Simulation& sim, const RandomPackingDef& def);

}  // namespace rolldem
