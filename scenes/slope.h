// The slope loaded by a rigid footing (section 6.2; MODEL.md section 7). Figure 12 is not in
// the text; the geometry is read as: toe at the origin, the slope face rising over a horizontal
// run b to the height H, the flat crest of width L behind it, the right boundary at x = b + L,
// the footing of width a on the crest starting at its edge (x = b). Grains of r = 5 mm in the
// hexagonal packing with close-packed rows horizontal (so the whole bottom row rests on the
// bottom surface and the crest is flat); a grain is kept when its disk lies inside the slope.
// Boundaries: the bottom row held vertically, sliding and rolling on the bottom with the
// contact law's friction (sliding, rolling force, total cap, rolling moment; src/plate_friction.h); the last grain of every row held horizontally (the right boundary);
// walls along the bottom and the right side so that no other grain crosses them. The footing is
// a wall turning freely about its point A (its mid-point, src/footing.h), placed on the crest once
// the slope has settled; A then moves down at `rate`.
#pragma once

#include <cstdint>
#include <vector>

#include "simulation.h"

namespace rolldem {

enum class SlopeMode { landslide, avalanche, cracking };

// Table II (landslide, linear normal law), the same without dashpots (avalanche:
// c_n = c_s = c_r = c_theta = 0) and Table III (cracking: k_n = 5e8, k_s = 2e8).
ContactParams slope_contact(SlopeMode mode);

struct SlopeDef {
  SlopeMode mode = SlopeMode::landslide;
  double b = 0.50;              // horizontal run of the slope face, m
  double H = 0.50;              // height, m
  double L = 0.25;              // crest width behind the face, m
  double a = 0.15;              // footing width, m (<= L)
  double r = 0.005;             // grain radius, m
  double rho = 2000.0;          // grain density, kg/m^3
  ContactParams contact = slope_contact(SlopeMode::landslide);
  double rate = 0.69;           // speed of point A, m/s
  double body_force = 9.81;     // final body-force acceleration (downwards), m/s^2
  double body_force_ramp = 0.0; // its growth rate from the start of loading, m/s^3 (0: constant)
  double footing_inertia = 0.0; // I_A, kg m^2; 0: a bar of the mass of one row of grains
                                // under it, (a / 2r) m_grain a^2 / 12
};

// The paper's case: geometry, table, body force, rate.
SlopeDef slope_paper_def(SlopeMode mode);

// The paper's snapshot displacements of A (m): landslide 3, 6, 9 cm; avalanche 3.3, 4.8, 7.8,
// 10.8 cm; cracking 2.1, 2.4 cm.
std::vector<double> slope_paper_snapshots(SlopeMode mode);

struct Slope {
  std::vector<std::uint32_t> bottom, right;  // held grains (a corner grain is in both)
  double width = 0.0;                        // b + L, m
  double crest = 0.0;                        // top of the highest row, m
  std::size_t footing_wall = 0;              // index in Simulation::walls
  double footing_y0 = 0.0;                   // height of the footing's underside at loading start, m
};

// Adds the grains, the boundaries and the footing (parked above the crest, at rest) to `sim`
// (empty on entry). Sets the contact laws, the plate friction, the body force and the footing.
Slope build_slope(Simulation& sim, const SlopeDef& def);

// Lowers the footing onto the crest as it stands (touching the highest grain under it, no
// overlap) and starts A's motion at `rate`. Returns the horizontal distances from A of the
// grains of the crest row under it (for footing_rotation_dt_limit).
std::vector<double> place_footing(Simulation& sim, Slope& slope, const SlopeDef& def);

// Vertical displacement of A since loading started (m, positive down).
double footing_displacement(const Simulation& sim, const Slope& slope);
// Vertical force the grains put on the footing, N (the reaction at A).
double footing_reaction(const Simulation& sim, const Slope& slope);

}  // namespace rolldem
