#include "simulation.h"

#include <algorithm>
#include <stdexcept>

namespace rolldem {

Simulation::Simulation(double skin) : broad_phase_(skin) {}

void Simulation::step(std::vector<ContactLoads>* record) {
  if (!(dt > 0.0)) throw std::logic_error("Simulation::dt must be > 0 before stepping");
  grains.check_external_loads();  // before the plates' friction reads them
  last_.pairs_rebuilt = update_pairs();
  ThreadBalance& balance = balance_for_threads();

  const bool euler = integrator == Integrator::euler;
  if (euler) previous_loads_ = grains.load_records;
  for (Wall& w : walls) {
    w.force = {};
    w.moment = 0.0;
  }
  const ForcePassStats pass = force_pass(
      grains, walls, store_,
      {&grain_contact, &wall_contact, dt, record, threads, &force_workspace_, simd, &balance,
       /*clear_loads=*/true});
  balance.adapt();
  const Vec2 body_acceleration = body_force.at(time_);
  // The plates' friction: by each of the integrator's threads on the grains it advances, just
  // before it does (integrator.h BeforeAdvance), the contacts' outcomes added in their order
  // after; serially here when the contacts are not in grain order. The same bits either way.
  PlateFrictionStats plate_stats;
  struct PlateTask {
    Simulation* sim;
    double body_accel_y;
  } plate_task{this, body_acceleration.y};
  BeforeAdvance before_advance;
  const bool plates_on_threads = !plates.contacts.empty() && plate_contacts_in_grain_order(plates);
  if (plates_on_threads) {
    plate_outcomes_.resize(plates.contacts.size());
    before_advance = {[](void* context, std::size_t begin, std::size_t end) {
                        const auto& task = *static_cast<const PlateTask*>(context);
                        Simulation& sim = *task.sim;
                        const auto [first, last] = plate_contacts_of_grains(sim.plates, begin, end);
                        apply_plate_contacts(sim.grains, sim.plates, task.body_accel_y, sim.dt,
                                             first, last, sim.plate_outcomes_.data());
                      },
                      &plate_task};
  } else if (!plates.contacts.empty()) {
    plate_stats = apply_plate_friction(grains, plates, body_acceleration.y, dt);
  }
  KickLoads kick{grains.load_records.data(), body_acceleration};
  if (euler)  // the first step has no step before it: x^1 = x^0 + dt v^0, no kick
    kick = steps_ == 0 ? KickLoads{} : KickLoads{previous_loads_.data(), body_force.at(time_ - dt)};
  // The next step's box test, on each thread as it advances its grains.
  outside_found_.assign(
      static_cast<std::size_t>(std::clamp(threads, 1, ThreadBalance::kMaxThreads)), OutsideFound{});
  struct BoxTestTask {
    GrainBoxCheck check;
    OutsideFound* found;
  } box_task{broad_phase_.box_check(simd), outside_found_.data()};
  const AfterAdvance after_advance{
      [](void* context, int thread, std::size_t first, std::size_t count, const double* x,
         const double* y, const double* r) {
        const auto& task = *static_cast<const BoxTestTask*>(context);
        if (task.check.any_outside(first, count, x, y, r)) task.found[thread].any = true;
      },
      &box_task};
  const StepWork work = integrate_step(integrator, grains, kick, dt, threads, simd, &balance,
                                       before_advance, after_advance);
  leapfrog_found_ = std::any_of(outside_found_.begin(), outside_found_.end(),
                                [](const OutsideFound& f) { return f.any; })
                        ? BroadPhase::BoxTestKnown::some_outside
                        : BroadPhase::BoxTestKnown::none_outside;
  grains.positions_touched = false;
  if (plates_on_threads) plate_stats = sum_plate_outcomes(plates, plate_outcomes_.data());
  for (const Footing& f : footings) advance_footing_rotation(f, walls[f.wall], dt);
  for (Wall& w : walls) advance_wall(w, dt);

  ledger_.kinetic = work.kinetic_mean;
  ledger_.dissipated += pass.dissipated + plate_stats.dissipated;
  last_.plate_load_top = plate_stats.load_top;
  last_.plate_load_bottom = plate_stats.load_bottom;
  ledger_.rolling_force_work += pass.rolling_force_work + plate_stats.rolling_force_work;
  ledger_.external_work += work.external;
  ledger_.boundary_work += work.boundary + pass.wall_work;
  last_.active_contacts = pass.active;
  last_.sliding_contacts = pass.sliding;
  time_ += dt;
  ++steps_;
}

ThreadBalance& Simulation::balance_for_threads() {
  const int count = std::clamp(threads, 1, ThreadBalance::kMaxThreads);
  for (ThreadBalance& b : balances_)
    if (b.threads() == count) return b;
  return balances_.emplace_back(count);
}

ThreadBalance Simulation::thread_balance() const {
  const int count = std::clamp(threads, 1, ThreadBalance::kMaxThreads);
  for (const ThreadBalance& b : balances_)
    if (b.threads() == count) return b;
  return ThreadBalance(count);
}

bool Simulation::update_pairs() {
  // The candidate pairs are kept once, as the store's keys: the broad phase edits them in
  // place, and the histories follow its edits. A re-insertion that changes no pair changes
  // nothing here either. A moving grain's box is swept along its velocity over kSweepSteps
  // steps, and re-inserted with a rebuild when it would leave within kAnticipationSteps.
  broad_phase_.set_sweep_time(kSweepSteps * dt);
  broad_phase_.set_anticipation_time(kAnticipationSteps * dt);
  const BroadPhase::BoxTestKnown known =
      grains.positions_touched ? BroadPhase::BoxTestKnown::nothing : leapfrog_found_;
  leapfrog_found_ = BroadPhase::BoxTestKnown::nothing;
  if (!broad_phase_.update(grains, walls, threads, store_.keys, simd, &balance_for_threads(),
                           known))
    return false;
  if (!broad_phase_.edits().empty()) {
    store_.history.follow(broad_phase_.edits());
    force_workspace_.invalidate();
  }
  return true;
}

void Simulation::run(std::int64_t steps) {
  for (std::int64_t s = 0; s < steps; ++s) step();
}

EnergyLedger Simulation::energy() const {
  EnergyLedger e = ledger_;
  if (steps_ == 0) e.kinetic = kinetic_energy(grains);
  e.stored = stored_energy(store_, grains, grain_contact, wall_contact) +
             plate_stored_energy(plates);
  return e;
}

void Simulation::restart_ledger() { ledger_ = EnergyLedger{ledger_.kinetic}; }

SimulationInternals Simulation::internals() const {
  SimulationInternals state{broad_phase_.state(), store_.history.records(), ledger_, last_, time_, steps_};
  state.broad_phase.pairs = store_.keys;  // the broad phase updates the store's keys
  return state;
}

void Simulation::restore(const SimulationInternals& state) {
  if (state.history.size() != state.broad_phase.pairs.size())
    throw std::invalid_argument("contact histories do not match the candidate pairs");
  broad_phase_.restore(state.broad_phase, grains.size(), walls.size());
  leapfrog_found_ = BroadPhase::BoxTestKnown::nothing;  // the boxes are the restored ones
  store_.keys = broad_phase_.take_pairs();
  store_.history.assign(state.history);
  force_workspace_.invalidate();
  ledger_ = state.ledger;
  last_ = state.last_step;
  time_ = state.time;
  steps_ = state.steps;
}

StabilityEstimate Simulation::stability(const PairList& extra,
                                        const StabilityEstimate* same_springs) const {
  PairList pairs;
  for (std::size_t c = 0; c < store_.size(); ++c)
    if (store_.history.u_n_prev[c] > 0.0) pairs.push_back(store_.keys[c]);
  pairs.insert(pairs.end(), extra.begin(), extra.end());
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  StabilityInput input{&grain_contact, &wall_contact};
  input.threads = threads;
  return estimate_stability(grains, walls, pairs, input, same_springs);
}

}  // namespace rolldem
