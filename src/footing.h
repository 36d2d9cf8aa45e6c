// A rigid footing: a wall whose point A (its pivot) follows a prescribed translation while the
// plate turns freely about A under the moment the grains put on it (the slope's footing,
// section 6.2: "an increasing vertical displacement prescribed to point A at the plate, so that
// the footing is also allowed to rotate around it"). Grains meet it with the contact law, as
// any wall; the force pass leaves the grains' reaction (force, and moment about A) in the wall.
//
// Rotation about A by the leapfrog, like a grain (MODEL.md section 5):
//   omega^{n+1/2} = omega^{n-1/2} + dt M_A^n / I_A,   theta^{n+1} = theta^n + dt omega^{n+1/2}
// where M_A^n is the moment about A of the grains' loads at step n. The centre of mass sits at
// A, so the footing's weight has no moment about A and its mass enters only through I_A; A's
// support carries the translation (whatever force keeps the prescribed velocity).
#pragma once

#include <cstddef>
#include <vector>

#include "walls.h"

namespace rolldem {

struct Footing {
  std::size_t wall = 0;  // index of the footing's wall in Simulation::walls
  double inertia = 0.0;  // moment of inertia about A, I_A, kg m^2 (> 0)
};

// A uniform bar of width `width` (m) and mass `mass` (kg) turning about its centre: I = m w^2 / 12.
double bar_inertia(double mass, double width);

// Call after the force pass has filled the wall's reaction and before the walls advance:
// sets the wall's angular velocity to omega^{n+1/2} (the prescribed translation is untouched).
void advance_footing_rotation(const Footing& footing, Wall& wall, double dt);

// Kinetic energy of the footing's rotation at its present half-step angular velocity, J.
double footing_kinetic_energy(const Footing& footing, const Wall& wall);

// The largest dt (s) at which the footing's rotation on the given contacts stays stable when
// the grains under it were immovable: the plate on torsional springs k_n (x_i - x_A)^2, so
// omega^2 = k_n sum (x_i - x_A)^2 / I_A and dt < 2 / omega. `levers`: the horizontal distances
// (m) of the contact points from A; k_n in N/m. Infinity when there is no contact.
double footing_rotation_dt_limit(const Footing& footing, double k_n,
                                 const std::vector<double>& levers);

}  // namespace rolldem
