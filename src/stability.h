// The largest stable time step of the leapfrog for the contact network at hand.
//
// Linearising the law about sticking contacts (no cap binds: the stiffest state) gives
// M x'' = -K x - C x'. For one mode with omega^2 = lambda_K and damping rate gamma = lambda_C,
// the leapfrog with the paper's lagged dashpot velocity is stable iff (Jury's criterion on
// x_{n+1} = (2 - h^2 w^2 - g h) x_n - (1 - g h) x_{n-1}):
//     h^2 lambda_K + 2 h lambda_C < 4,  i.e.  h < (sqrt(lambda_C^2 + 4 lambda_K) - lambda_C) / lambda_K
// rolldem finds lambda_K and lambda_C, the largest eigenvalues of M^-1 K and M^-1 C over the
// whole network, by power iteration on the very load distribution the force pass uses (so every
// stiffness k_n (exponential: its tangent), k_s, k_r, k_theta, the rotational inertia and the
// rolling-force mode enter). With both present, the limit is where the largest eigenvalue of
// h^2 M^-1 K + 2 h M^-1 C reaches 4 (found by bisection in h): Jury's criterion mode by mode,
// which the two maxima taken together undercut when they sit in different modes.
// Measured against bisection on blow-up in docs/speed-accuracy-stability.md.
// Eq. 38 of the paper, 0.75 min sqrt(m/k_n), is reported beside it to show where it fails.
#pragma once

#include <string>
#include <vector>

#include "broad_phase.h"
#include "contact_law.h"
#include "grains.h"
#include "walls.h"

namespace rolldem {

struct StabilityEstimate {
  double lambda_stiffness = 0.0;   // largest eigenvalue of M^-1 K, 1/s^2
  double lambda_damping = 0.0;     // largest eigenvalue of M^-1 C, 1/s
  double gershgorin_stiffness = 0.0;  // Gershgorin bound on the former (>= it), 1/s^2
  // The limits (s) use the eigenvalues raised by 1%: power iteration falls short of the top of
  // a clustered spectrum (measured 0.46% on a lattice), so the margin keeps them safe.
  double dt_critical = 0.0;        // stable limit from both, s
  double dt_springs_only = 0.0;    // 2 / sqrt(lambda_stiffness), s
  double dt_dashpots_only = 0.0;   // 2 / lambda_damping, s
  double dt_paper_eq38 = 0.0;      // 0.75 min sqrt(m / k_n), s
  // The limit without the dashpots that sit inside a Coulomb cap (sliding, rolling force,
  // rolling moment): beyond dt_critical but below this, such a dashpot cannot blow up; it
  // saturates at its cap and alternates sign (a chatter of amplitude cap dt / I), s. Its
  // amplitude is bounded, the energy it creates is not: on the S.G. panel with c_theta 0.4
  // N m s/rad the energy created passes the energy put in within 3000 steps above 0.63 x this,
  // within 10,000 above 0.41 x (docs/speed-accuracy-stability.md).
  double lambda_damping_uncapped = 0.0;  // largest eigenvalue of M^-1 C_normal, 1/s
  double dt_uncapped = 0.0;
  std::string limited_by;          // "springs", "dashpots" or "springs and dashpots"
};

struct StabilityInput {
  const ContactParams* grain_contact = nullptr;
  const ContactParams* wall_contact = nullptr;
  int max_iterations = 400;       // power iterations per operator
  double tolerance = 1e-6;        // relative change that ends the iteration
  // Threads of the operator's products (the power iterations'): the same bits on any count.
  int threads = 1;
};

// `pairs`: the contacts to consider, each taken as closed in its present geometry (a pair not
// yet touching counts as touching, so a lab can ask before the impact). `same_springs`: an
// estimate of the same network whose springs and normal dashpots are these, only the capped
// dashpots (c_s, c_r, c_theta) changed since, as when a scene clamps c_theta: what depends on
// the springs and the normal dashpots alone (lambda_stiffness, gershgorin_stiffness,
// lambda_damping_uncapped, dt_uncapped) is taken from it, the same bits a fresh estimate finds,
// and only the rest computed (the main job's setup 0.79 -> 0.72 s).
StabilityEstimate estimate_stability(const Grains& grains, const Walls& walls,
                                     const PairList& pairs, const StabilityInput& input,
                                     const StabilityEstimate* same_springs = nullptr);

// The paper's eq. 38: 0.75 min_i sqrt(m_i / k_n), s.
double paper_eq38_dt(const Grains& grains, double k_n);

}  // namespace rolldem
