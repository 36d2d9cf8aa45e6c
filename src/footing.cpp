#include "footing.h"

#include <cmath>
#include <limits>

namespace rolldem {

double bar_inertia(double mass, double width) { return mass * width * width / 12.0; }

void advance_footing_rotation(const Footing& footing, Wall& wall, double dt) {
  wall.omega += dt * wall.moment / footing.inertia;
}

double footing_kinetic_energy(const Footing& footing, const Wall& wall) {
  return 0.5 * footing.inertia * wall.omega * wall.omega;
}

double footing_rotation_dt_limit(const Footing& footing, double k_n,
                                 const std::vector<double>& levers) {
  double stiffness = 0.0;  // torsional, N m/rad
  for (double lever : levers) stiffness += k_n * lever * lever;
  if (!(stiffness > 0.0)) return std::numeric_limits<double>::infinity();
  return 2.0 / std::sqrt(stiffness / footing.inertia);
}

}  // namespace rolldem
