// Settling a packing under its body force before loading starts (the slopes, section 6.2).
// Table II's dashpots are ~0.3% of critical per contact and damp the long waves of a 50 cm
// packing hardly at all (a mode of angular frequency w decays at about c w^2 / 2k, 0.2 1/s for
// the slowest one), so settling adds an artificial background damping -alpha m v on every
// grain (velocities scaled by exp(-alpha dt) after each step) and removes it once settled.
// Settled: the kinetic energy has fallen below `kinetic_ratio` times the largest it reached.
#pragma once

#include <string>

#include "simulation.h"

namespace rolldem {

struct SettleOptions {
  double damping_rate = 0.0;     // alpha, 1/s; 0: 0.05 / dt (5% of the velocity a step)
  double kinetic_ratio = 1e-4;   // settled when kinetic energy / its peak falls below this, -
  long long max_steps = 50000;   // give up beyond this many steps
  int check_every = 20;          // steps between checks of the kinetic energy
};

struct SettleResult {
  bool settled = false;
  long long steps = 0;
  double seconds = 0.0;          // simulated time, s
  double peak_kinetic = 0.0;     // J
  double final_kinetic = 0.0;    // J
  std::string message;           // why it failed, when it did
};

// Steps `sim` (dt set) with the background damping until settled, then restarts its ledger.
SettleResult settle(Simulation& sim, const SettleOptions& options);

}  // namespace rolldem
