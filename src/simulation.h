// One simulation: grains and walls of record (double), the Box2D broad phase that proposes
// candidate pairs, the contact store, and the step loop.
#pragma once

#include <cstdint>
#include <vector>

#include "broad_phase.h"
#include "contact_law.h"
#include "contact_store.h"
#include "energy.h"
#include "footing.h"
#include "force_pass.h"
#include "grains.h"
#include "integrator.h"
#include "plate_friction.h"
#include "stability.h"
#include "walls.h"

namespace rolldem {

struct StepStats {
  std::size_t active_contacts = 0;
  std::size_t sliding_contacts = 0;
  bool pairs_rebuilt = false;
  double plate_load_top = 0.0;     // N, vertical force the top plate carries
  double plate_load_bottom = 0.0;  // N
};

// What a step carries over besides Simulation's public members; with them, the whole state
// (src/checkpoint.h writes both). The contact store's keys are the broad phase's pairs.
struct SimulationInternals {
  BroadPhaseState broad_phase;
  std::vector<ContactHistory> history;  // one per broad_phase.pairs entry, in its order
  EnergyLedger ledger;
  StepStats last_step;
  double time = 0.0;     // s
  std::int64_t steps = 0;
};

class Simulation {
 public:
  explicit Simulation(double skin = 1e-3);  // broad-phase skin, m

  Grains grains;
  Walls walls;
  ContactParams grain_contact;   // grain-grain law
  ContactParams wall_contact;    // grain-wall law
  BodyForce body_force;          // gravity or a ramped body force
  PlateFriction plates;          // grains held vertically and sliding on loading plates
  std::vector<Footing> footings; // walls turning freely about their pivot (src/footing.h)
  double dt = 0.0;               // s (must be set > 0 before stepping)
  // Threads of the step's loops (thread_team.h), 1 (serial) to 64. Results are identical bit
  // for bit whatever the number (force_pass.h, integrator.h, broad_phase.h).
  int threads = 1;
  // Which build of the vectorized loops runs (simd_level.h: the force pass's fast path, the
  // integrator, the broad phase's box test); the same bits for every choice.
  SimdLevel simd = SimdLevel::best;
  // Time integration scheme (integrator.h). A change between steps takes effect at the next.
  Integrator integrator = Integrator::leapfrog;

  // One step of `integrator`. `record` (optional) receives every candidate pair's law output.
  void step(std::vector<ContactLoads>* record = nullptr);
  void run(std::int64_t steps);
  // Brings the candidate pairs up to date with the present positions (step() starts with it; a
  // scene calls it to inspect its initial contacts). Returns whether the pairs were rebuilt.
  bool update_pairs();

  double time() const { return time_; }
  std::int64_t step_count() const { return steps_; }
  const StepStats& last_step() const { return last_; }
  const ContactStore& contacts() const { return store_; }
  // The candidate pairs are contacts().keys: the broad phase updates them in place, and its own
  // pairs() stays empty.
  const BroadPhase& broad_phase() const { return broad_phase_; }
  // How the threaded loops are cut among `threads` threads now (thread_balance.h): even until a
  // step has run on that many.
  ThreadBalance thread_balance() const;
  // Energy ledger at the current step (stored energy computed on demand).
  EnergyLedger energy() const;
  // Starts the cumulative terms of the ledger (dissipated, works) from zero again, e.g. when
  // loading starts after a settling phase whose artificial damping the ledger does not book.
  void restart_ledger();

  SimulationInternals internals() const;
  // Continues from `state` (the public members restored by the caller); throws
  // std::invalid_argument when it does not fit the present grains and walls.
  void restore(const SimulationInternals& state);

  // Stability of the present network: the closed contacts, plus `extra` pairs taken as closed;
  // `same_springs` as for estimate_stability.
  StabilityEstimate stability(const PairList& extra = {},
                              const StabilityEstimate* same_springs = nullptr) const;

  // Steps of motion a re-inserted grain's broad-phase box is swept over (BroadPhase::
  // set_sweep_time). The grains thrown off the main job's failing panel, at 10-100 m/s, left
  // their boxes every ~20 steps: 71 re-insertions a step on 80% of its steps, 42-47 us of Box2D
  // moves and 41-48 of queries each time. Swept over 64 steps: 22 (over 32: 31; 256 and more add
  // candidate pairs: +6% at 256, +36% at 1024), the main job's steps 11% shorter on 1 thread
  // and 16% on 2 (docs/benchmarks.md, session 11).
  static constexpr int kSweepSteps = 64;
  // Steps ahead a rebuild of the pairs looks for grains about to leave their boxes, and
  // re-inserts them with the ones that have (BroadPhase::set_anticipation_time). The main job
  // rebuilt its pairs on 80% of its steps (102061 of 127693), each flying grain leaving its box
  // at its own step; looking 16 steps ahead it rebuilds on 7415, with 12% more re-insertions
  // (8 steps: 13007 and +5%; 32: 4769 and +35%), and runs ~12% faster on 2 threads
  // (docs/benchmarks.md, session 13).
  static constexpr int kAnticipationSteps = 16;

 private:
  BroadPhase broad_phase_;
  ContactStore store_;
  ForcePassWorkspace force_workspace_;  // invalidated whenever store_ adopts new pairs
  // The next step's box test, run by the leapfrog's threads on the positions they write
  // (GrainBoxCheck::any_outside through integrator.h's AfterAdvance): whether a thread found a
  // grain outside its box (each flag in a line of its own, written by its thread only), and what
  // the last step's leapfrog found, which update_pairs() trusts while grains' positions_touched
  // stays clear. Measured (docs/benchmarks.md, session 24): the box test at
  // each step's start cost 5% of the dense panel's step and 6% of the 1e6 panel's.
  struct alignas(64) OutsideFound {
    bool any = false;
  };
  std::vector<OutsideFound> outside_found_;
  BroadPhase::BoxTestKnown leapfrog_found_ = BroadPhase::BoxTestKnown::nothing;
  // How the threaded loops are cut, from the force pass's timings (thread_balance.h): one
  // balance for each thread count stepped with, so that a run whose `threads` changes back and
  // forth (rolldem-bench --threads 1,2) does not learn the cuts again at each change.
  std::vector<ThreadBalance> balances_;
  // The balance for `threads` (clamped to 1 .. ThreadBalance::kMaxThreads), made even on first
  // use (a reference that a balance made for another count may invalidate).
  ThreadBalance& balance_for_threads();
  // Forward Euler's kick: the contact loads of the step before (load records, N, N, N m), copied
  // from grains before the force pass overwrites them (grains, and so checkpoints, hold them
  // between steps).
  AlignedVector<double> previous_loads_;
  // The plates' friction of the step, contact by contact, when the integrator's threads apply
  // it (Simulation::step).
  std::vector<PlateContactOutcome> plate_outcomes_;
  EnergyLedger ledger_;
  StepStats last_;
  double time_ = 0.0;
  std::int64_t steps_ = 0;
};

}  // namespace rolldem
