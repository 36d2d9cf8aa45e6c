#include "stable_dt_search.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

#include "hex_lattice.h"

namespace rolldem {

namespace {

double mechanical_energy(const EnergyLedger& e) { return e.kinetic + e.stored; }

double energy_put_in(const EnergyLedger& e, double initial) {
  return initial + std::abs(e.boundary_work) + std::abs(e.external_work) +
         std::abs(e.rolling_force_work);
}

bool coordinates_finite(const Grains& g) {
  for (std::size_t i = 0; i < g.size(); ++i)
    if (!std::isfinite(g.x[i]) || !std::isfinite(g.y[i]) || !std::isfinite(g.theta[i])) return false;
  return true;
}

}  // namespace

TrialResult run_trial(const SimulationFactory& build, const SimulationConfigure& configure,
                      double dt, const BlowUpCriterion& criterion) {
  const std::unique_ptr<Simulation> sim = build();
  if (configure) configure(*sim);
  sim->dt = dt;
  // The references are taken after the first step: a fresh contact store holds no contact
  // yet, so the springs of contacts closed at the start appear in the ledger only then.
  sim->step();
  sim->restart_ledger();
  const EnergyLedger e0 = sim->energy();
  const double initial = mechanical_energy(e0), balance0 = e0.balance();
  TrialResult r;
  for (r.steps_run = 1; r.steps_run < criterion.steps;) {
    sim->step();
    ++r.steps_run;
    if (r.steps_run % criterion.check_every != 0 && r.steps_run != criterion.steps) continue;
    const EnergyLedger e = sim->energy();
    const double energy = mechanical_energy(e), input = energy_put_in(e, initial);
    if (!std::isfinite(energy) || !coordinates_finite(sim->grains)) {
      r.stable = false;
      r.why = "non-finite state";
      break;
    }
    const double created = std::abs(e.balance() - balance0);
    r.energy_ratio = std::max(r.energy_ratio, energy / input);
    r.balance_ratio = std::max(r.balance_ratio, created / input);
    char b[160] = "";
    if (energy > criterion.energy_factor * input)
      std::snprintf(b, sizeof b, "kinetic + stored energy %.3g times the energy put in", energy / input);
    else if (created > criterion.balance_factor * input)
      std::snprintf(b, sizeof b, "energy created %.3g times the energy put in", created / input);
    if (b[0] != '\0') {
      r.stable = false;
      r.why = b;
      break;
    }
  }
  return r;
}

StableDtSearch search_stable_dt(const std::function<TrialResult(double dt)>& trial,
                                double dt_guess, double relative_tolerance, double growth,
                                int max_brackets) {
  StableDtSearch s;
  const auto start = std::chrono::steady_clock::now();
  auto probe = [&](double dt) {
    const TrialResult r = trial(dt);
    ++s.trials;
    s.steps += r.steps_run;
    if (r.stable) {
      s.dt_stable = dt;
      s.at_stable = r;
    } else {
      s.dt_unstable = dt;
    }
    return r.stable;
  };
  // Bracket: walk from the guess until one side of the limit is found too.
  const bool guess_stable = probe(dt_guess);
  double dt = dt_guess;
  for (int k = 0; k < max_brackets && (s.dt_stable == 0.0 || s.dt_unstable == 0.0); ++k) {
    dt = guess_stable ? dt * growth : dt / growth;
    probe(dt);
  }
  s.bracketed = s.dt_stable > 0.0 && s.dt_unstable > 0.0;
  // Bisect in log dt: each trial halves log(dt_unstable / dt_stable).
  while (s.bracketed && s.dt_unstable / s.dt_stable - 1.0 > relative_tolerance)
    probe(std::sqrt(s.dt_stable * s.dt_unstable));
  s.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return s;
}

StableDtSearch measure_stable_dt(const SimulationFactory& build,
                                 const SimulationConfigure& configure,
                                 const BlowUpCriterion& criterion, double dt_guess,
                                 double relative_tolerance) {
  return search_stable_dt(
      [&](double dt) { return run_trial(build, configure, dt, criterion); }, dt_guess,
      relative_tolerance);
}

StabilityEstimate setup_estimate(Simulation& sim, double near_contact) {
  sim.update_pairs();
  PairList near;
  const Grains& g = sim.grains;
  for (const PairKey& key : sim.contacts().keys) {
    if (key.is_wall()) continue;
    const double gap = std::hypot(g.x[key.a] - g.x[key.b], g.y[key.a] - g.y[key.b]) -
                       (g.r[key.a] + g.r[key.b]);
    if (gap <= near_contact * (g.r[key.a] + g.r[key.b])) near.push_back(key);
  }
  return sim.stability(near);
}

std::unique_ptr<Simulation> build_sticking_lattice(const StickingLatticeDef& def) {
  auto sim = std::make_unique<Simulation>(5e-4);
  ContactParams p = def.contact;
  // Caps out of reach: |F_s|, |F_T| <= mu_s F_N, |F_r| <= mu_r F_N, |M_r| <= e F_N.
  p.mu_s = p.mu_r = 1e6;
  p.rolling_eccentricity = 1e6;
  sim->grain_contact = sim->wall_contact = p;
  HexLatticeDef lattice;
  lattice.columns = def.columns;
  lattice.rows = def.rows;
  lattice.compression = def.compression;
  lattice.hold_perimeter = true;
  lattice.mass_model = def.mass_model;
  add_hex_lattice(*sim, lattice);
  // One negligible step books the closed contacts in the store (the estimate reads them).
  sim->dt = 1e-12;
  sim->step();
  sim->dt = 0.0;
  std::mt19937_64 rng(def.seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Grains& g = sim->grains;
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (g.held[i]) continue;
    g.vx[i] = def.velocity_kick * unit(rng);
    g.vy[i] = def.velocity_kick * unit(rng);
    g.omega[i] = def.spin_kick * unit(rng);
  }
  return sim;
}

}  // namespace rolldem
