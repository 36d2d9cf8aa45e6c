#include "settle.h"

#include <cmath>
#include <cstdio>

namespace rolldem {

SettleResult settle(Simulation& sim, const SettleOptions& o) {
  SettleResult r;
  const double alpha = o.damping_rate > 0.0 ? o.damping_rate : 0.05 / sim.dt;
  const double factor = std::exp(-alpha * sim.dt);
  Grains& g = sim.grains;
  const long long start = sim.step_count();
  while (sim.step_count() - start < o.max_steps) {
    sim.step();
    for (std::size_t i = 0; i < g.size(); ++i) {
      g.vx[i] *= factor;
      g.vy[i] *= factor;
      g.omega[i] *= factor;
    }
    if ((sim.step_count() - start) % o.check_every != 0) continue;
    const double kinetic = kinetic_energy(g);
    if (!std::isfinite(kinetic)) {
      r.message = "non-finite state while settling";
      break;
    }
    if (kinetic > r.peak_kinetic) r.peak_kinetic = kinetic;
    r.final_kinetic = kinetic;
    if (r.peak_kinetic > 0.0 && kinetic < o.kinetic_ratio * r.peak_kinetic) {
      r.settled = true;
      break;
    }
  }
  r.steps = sim.step_count() - start;
  r.seconds = static_cast<double>(r.steps) * sim.dt;
  if (!r.settled && r.message.empty()) {
    char b[200];
    std::snprintf(b, sizeof b,
                  "not settled after %lld steps (kinetic energy %.3g J, %.3g of its peak)",
                  r.steps, r.final_kinetic,
                  r.peak_kinetic > 0.0 ? r.final_kinetic / r.peak_kinetic : 0.0);
    r.message = b;
  }
  sim.restart_ledger();
  return r;
}

}  // namespace rolldem
