// Grains held vertically by a loading plate but free to move horizontally against it, resisted
// by Coulomb friction (the panel's top and bottom rows, section 6.1: "vertical sticking ... the
// horizontal movements ... relating to the plates are allowed with the sliding coefficient
// 0.5"). Each such grain carries a tangential spring-dashpot at its contact point with the
// plate, capped at mu N, where N is the vertical support force the plate gives the grain.
// Optionally (the slope's bottom, section 6.2: "their rolling movements are allowed with the
// same sliding, rolling friction coefficients and the same rolling friction moment coefficient")
// the grain's rolling on the plate meets the rest of the contact law, the plate read as an image
// grain (docs/design.md): a rolling force on du_r = r dtheta capped at mu_r N (eqs. 20-22), the
// total cap |F_s| + |F_r| <= mu N (eqs. 26-27), and a rolling moment on dtheta capped at e N
// (eqs. 23-25).
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "contact_law.h"
#include "grains.h"

namespace rolldem {

struct PlateContact {
  std::uint32_t grain = 0;
  int side = -1;        // +1: the plate is above the grain (top plate), -1: below it
  double spring = 0.0;  // tangential spring force, N
  double rolling_spring = 0.0;  // rolling-force spring, N
  double moment_spring = 0.0;   // rolling-moment spring, N m
};

struct PlateFriction {
  SpringDashpot law;      // k (N/m) and c (N s/m) of the grain-plate tangential contact
  double mu = 0.5;        // plate friction coefficient, -
  SpringDashpot rolling_force;  // k_r (N/m) and c_r (N s/m) of the rolling force
  double mu_r = 0.0;            // its cap mu_r N, - (0: no rolling force)
  // How the rolling force acts: at the contact point (paper) or as a torque only (torque).
  RollingForceMode rolling_mode = RollingForceMode::paper;
  SpringDashpot rolling;  // k_theta (N m/rad) and c_theta (N m s/rad) of the rolling moment
  double rolling_eccentricity = 0.0;  // e: cap |M| <= e N, m (0: no rolling moment)
  std::vector<PlateContact> contacts;
};

struct PlateFrictionStats {
  double dissipated = 0.0;    // J this step
  double load_top = 0.0;      // sum of N over grains under the top plate, N
  double load_bottom = 0.0;   // sum of N over grains on the bottom plate, N
  double rolling_force_work = 0.0;  // the rolling force's excess work (force_pass.h), J
};

// Call after the force pass and before the integrator: the held vertical DOF's support force
// N follows from the step's loads (constant prescribed velocity: N = -(contact + applied)).
// Adds the friction and rolling forces, their moment about the centre, and the rolling moment,
// to the grains' loads.
PlateFrictionStats apply_plate_friction(Grains& grains, PlateFriction& plates, double body_accel_y,
                                        double dt);

// The same in pieces, for the integrator's threads (Simulation): what one contact adds to each
// PlateFrictionStats sum, J and N.
struct PlateContactOutcome {
  double normal = 0.0;              // N, onto load_top or load_bottom by the contact's side
  double dissipated_sliding = 0.0;  // the friction and rolling force's, J
  double dissipated_moment = 0.0;   // the rolling moment's, J
  double rolling_work = 0.0;        // the rolling force's excess work, J
};
// Applies contacts [first, last) of `plates` as apply_plate_friction does (their grains' loads,
// their springs) and writes each one's outcome[c].
void apply_plate_contacts(Grains& grains, PlateFriction& plates, double body_accel_y, double dt,
                          std::size_t first, std::size_t last, PlateContactOutcome* outcome);
// The stats of every contact from `outcome` (one per contact), added in the contacts' order:
// the bits apply_plate_friction gives.
PlateFrictionStats sum_plate_outcomes(const PlateFriction& plates,
                                      const PlateContactOutcome* outcome);
// The contacts that act on grains [begin, end) when the contacts are in grain order (ascending,
// plate_contacts_in_grain_order): [first, last) of plates.contacts.
std::pair<std::size_t, std::size_t> plate_contacts_of_grains(const PlateFriction& plates,
                                                              std::size_t begin, std::size_t end);
bool plate_contacts_in_grain_order(const PlateFriction& plates);

// Elastic energy in the plate springs, J.
double plate_stored_energy(const PlateFriction& plates);

}  // namespace rolldem
