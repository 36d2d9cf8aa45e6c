// Energy accounting (J). The balance kinetic + stored + dissipated - external_work -
// boundary_work - rolling_force_work stays at its initial value up to the integrator's error:
// O(dt^2) without dissipation; O(dt) with it, because losses are booked on the step's lagged
// increment (the paper's dashpot rate du^n/dt) while the leapfrog's kinetic energy changes over
// the centred one. For a damped impact the drift is 1/2 m v0^2 gamma dt (1 + e^2), gamma = c/2m:
// 6e-4 of the impact energy at 2000 steps a contact (docs/closed-forms.md, tested).
// rolling_force_work is the work the rolling force does beyond what its spring books
// (MODEL.md section 4): reported, not hidden.
#pragma once

#include "contact_law.h"
#include "contact_store.h"
#include "grains.h"

namespace rolldem {

struct EnergyLedger {
  double kinetic = 0.0;        // at the current step (mean of the two half steps)
  double stored = 0.0;         // elastic energy in all contact springs
  double dissipated = 0.0;     // cumulative: dashpots, Coulomb slip, springs lost on opening
  double external_work = 0.0;  // cumulative work of body forces and applied loads
  double boundary_work = 0.0;  // cumulative work of held degrees of freedom and moving walls
  double rolling_force_work = 0.0;  // cumulative excess work of the rolling force (force_pass.h)
  double balance() const {
    return kinetic + stored + dissipated - external_work - boundary_work - rolling_force_work;
  }
};

// Elastic energy held by the springs of every closed contact of the store.
double stored_energy(const ContactStore& store, const Grains& grains,
                     const ContactParams& grain_contact, const ContactParams& wall_contact);

// Kinetic energy of the velocities as they are (half step in the leapfrog).
double kinetic_energy(const Grains& grains);

}  // namespace rolldem
