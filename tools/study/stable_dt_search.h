// The measured stability limit of a configuration (docs/speed-accuracy-stability.md): the
// largest dt at which a short run does not blow up, found by bisection, to set beside
// rolldem's estimate (src/stability.h) and the paper's eq. 38.
//
// Blow-up criterion. A trial builds a fresh simulation, lets the caller configure it (an
// integrator, say), sets dt and runs `steps` steps; every `check_every` steps it reads the
// energy ledger (src/energy.h): the mechanical energy E = kinetic + stored, the energy put in
//     E_in = E(0) + |boundary work| + |external work| + |rolling-force work|,
// and the energy the integrator created, |B - B(0)|, B the ledger's balance (E + dissipated -
// works); the references E(0), B(0) and the works' origin are taken after the first step,
// which books the contacts closed at the start (a fresh contact store holds none). The trial blows up when E or a grain coordinate is not finite, when E > energy_factor
// E_in, or when |B - B(0)| > balance_factor E_in. The last catches what the first two miss: an
// unstable mode that opens its contacts, or whose springs a Coulomb cap saturates, stops
// growing in E because slip and opening dissipate what it creates, yet it goes on creating
// energy (on the S.G. panel at 1.1 x the limit the balance is off by 2.8 E_in after 300 steps,
// at 0.9 x by 0.002 E_in; on a lattice at 1.03 x by 500 E_in while E stays below 4 E_in).
// A stable leapfrog never shows E above 2 E_in: in a mode x_n = A cos(n phi) the half-step
// velocity's amplitude is exactly A omega (sin(phi/2) = h omega / 2), so kinetic and stored
// energy each stay within the mode's energy m A^2 omega^2 / 2 even as h omega -> 2; the balance
// of a stable run drifts by O(dt) only with dashpots (src/energy.h). Beyond the limit the
// amplitude grows by |z| = 1 + 2 sqrt(2 eps) + O(eps) a step for h omega = 2 (1 + eps), so a
// trial 1% above the limit blows up within ~60 steps from a 1e-6 seed of the unstable mode.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "simulation.h"

namespace rolldem {

struct BlowUpCriterion {
  long long steps = 3000;       // steps per trial
  double energy_factor = 10.0;  // blow-up: kinetic + stored > this times the energy put in, -
  double balance_factor = 1.0;  // blow-up: energy created > this times the energy put in, -
  int check_every = 10;         // steps between energy checks (the last step is always checked)
};

struct TrialResult {
  bool stable = true;
  long long steps_run = 0;      // steps before the blow-up was seen, or all of them
  double energy_ratio = 0.0;    // largest E / E_in seen, -
  double balance_ratio = 0.0;   // largest |B - B(0)| / E_in seen, -
  std::string why;              // what blew up ("" when stable)
};

// Builds a fresh simulation of the configuration (dt unset; the returned one owns everything).
using SimulationFactory = std::function<std::unique_ptr<Simulation>()>;
// Adjusts a built simulation before dt is set and the trial runs (e.g. its integrator); may be
// empty.
using SimulationConfigure = std::function<void(Simulation&)>;

// One run of `criterion.steps` steps at `dt` (s).
TrialResult run_trial(const SimulationFactory& build, const SimulationConfigure& configure,
                      double dt, const BlowUpCriterion& criterion);

struct StableDtSearch {
  double dt_stable = 0.0;       // largest dt found stable: the measured limit, s
  double dt_unstable = 0.0;     // smallest dt found to blow up, s (dt_stable < it)
  bool bracketed = false;       // false: no stable or no unstable dt within the search range
  int trials = 0;
  long long steps = 0;          // over all trials
  double wall_seconds = 0.0;
  TrialResult at_stable;        // the trial at dt_stable
};

// Brackets the limit from `dt_guess` (s) by factors of `growth` up or down (at most
// `max_brackets` times), then bisects geometrically until dt_unstable / dt_stable - 1 <=
// `relative_tolerance`. `trial(dt)` must be monotone: stable below the limit, unstable above.
StableDtSearch search_stable_dt(const std::function<TrialResult(double dt)>& trial,
                                double dt_guess, double relative_tolerance = 0.01,
                                double growth = 1.5, int max_brackets = 30);

// search_stable_dt over run_trial.
StableDtSearch measure_stable_dt(const SimulationFactory& build,
                                 const SimulationConfigure& configure,
                                 const BlowUpCriterion& criterion, double dt_guess,
                                 double relative_tolerance = 0.01);

// rolldem's estimate as a scene takes it at its set-up state (scenes/scene_run.cpp): the closed
// contacts plus every grain pair whose gap is below `near_contact` times its radius sum.
StabilityEstimate setup_estimate(Simulation& sim, double near_contact = 1e-2);

// ---------------------------------------------------------------- the sticking lattice

// A hexagonal patch (scenes/hex_lattice.h) of S.G. grains, pre-compressed so that every contact
// is closed, its perimeter held (no periodic images: the held ring confines the compression),
// every Coulomb cap far out of reach so that all contacts stick, and the free grains kicked with
// random velocities and spins so that every mode is excited. The kicks' amplitudes (~dt_m v,
// ~1e-9 m at 1e-6 s periods) stay far below the overlaps, so the network stays linear.
struct StickingLatticeDef {
  int columns = 16;             // columns of the patch
  int rows = 16;                // grains in the long columns
  double compression = 1e-4;    // spacing shrunk by this fraction: overlaps 2 r 1e-4 = 1e-6 m, -
  MassModel mass_model = MassModel::sphere;
  ContactParams contact;        // stiffnesses and dashpots as given; the caps are lifted
  double velocity_kick = 1e-3;  // largest initial speed per component, m/s
  double spin_kick = 0.2;       // largest initial spin, rad/s
  std::uint64_t seed = 17;      // of the kicks
};

// Built and kicked, its contacts closed in the store (one 1e-12 s step); dt unset.
std::unique_ptr<Simulation> build_sticking_lattice(const StickingLatticeDef& def);

}  // namespace rolldem
