// Grains held vertically by a loading plate but free to move horizontally against it, resisted
// by Coulomb friction (the panel's top and bottom rows, section 6.1: "vertical sticking ... the
// horizontal movements ... relating to the plates are allowed with the sliding coefficient
// 0.5"). Each such grain carries a tangential spring-dashpot at its contact point with the
// plate, capped at mu N, where N is the vertical support force the plate gives the grain.
// Optionally (the slope's bottom, section 6.2: "their rolling movements are allowed with ...
// the same rolling friction moment coefficient") a rolling-moment spring-dashpot resists the
// grain's rotation on the plate, capped at e N (eqs. 23-25 with the plate as B).
#pragma once

#include <cstdint>
#include <vector>

#include "contact_law.h"
#include "grains.h"

namespace rolldem {

struct PlateContact {
  std::uint32_t grain = 0;
  int side = -1;        // +1: the plate is above the grain (top plate), -1: below it
  double spring = 0.0;  // tangential spring force, N
  double moment_spring = 0.0;  // rolling-moment spring, N m
};

struct PlateFriction {
  SpringDashpot law;      // k (N/m) and c (N s/m) of the grain-plate tangential contact
  double mu = 0.5;        // plate friction coefficient, -
  SpringDashpot rolling;  // k_theta (N m/rad) and c_theta (N m s/rad) of the rolling moment
  double rolling_eccentricity = 0.0;  // e: cap |M| <= e N, m (0: rotation unresisted)
  std::vector<PlateContact> contacts;
};

struct PlateFrictionStats {
  double dissipated = 0.0;    // J this step
  double load_top = 0.0;      // sum of N over grains under the top plate, N
  double load_bottom = 0.0;   // sum of N over grains on the bottom plate, N
};

// Call after the force pass and before the integrator: the held vertical DOF's support force
// N follows from the step's loads (constant prescribed velocity: N = -(contact + applied)).
// Adds the friction force and its moment about the centre, and the rolling moment, to the
// grains' loads.
PlateFrictionStats apply_plate_friction(Grains& grains, PlateFriction& plates, double body_accel_y,
                                        double dt);

// Elastic energy in the plate springs, J.
double plate_stored_energy(const PlateFriction& plates);

}  // namespace rolldem
