// Leapfrog (central difference) time integration, MODEL.md section 5:
//   v^{n+1/2} = v^{n-1/2} + dt (F^n / m + g),   x^{n+1} = x^n + dt v^{n+1/2}
// Held degrees of freedom keep their prescribed velocity.
#pragma once

#include "grains.h"
#include "vec2.h"

namespace rolldem {

// A body-force acceleration that ramps linearly from zero: |a(t)| = min(max, rate t), along
// `direction`; rate = 0 means the full value from the start (plain gravity).
struct BodyForce {
  Vec2 direction{0.0, -1.0};  // unit vector
  double magnitude = 0.0;     // final acceleration, m/s^2
  double ramp_rate = 0.0;     // growth rate, m/s^3 (0: constant)
  Vec2 at(double t) const;
};

// Energy bookkeeping of one step (J). The work is taken over the step's centred displacement
// (v^{n-1/2} + v^{n+1/2}) dt / 2, which is exactly what changes the leapfrog's kinetic energy.
struct StepWork {
  double kinetic_mean = 0.0;  // (KE^{n-1/2} + KE^{n+1/2}) / 2
  double external = 0.0;      // work of body forces and applied loads
  double boundary = 0.0;      // work of the supports of held degrees of freedom
};

// Advances every grain by one step using grains.fx/fy/moment (contact loads) plus the
// applied loads and the body force, on `threads` OpenMP threads (1 to 64). The grains are cut
// into kWorkChunks ranges that depend on the grain count alone; each range sums its work grain
// after grain and the ranges' sums are added in order, so every number is the same, bit for
// bit, for any thread count.
StepWork leapfrog_step(Grains& grains, Vec2 body_acceleration, double dt, int threads = 1);
inline constexpr int kWorkChunks = 64;

}  // namespace rolldem
