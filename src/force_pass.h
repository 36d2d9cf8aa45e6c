// The force pass: for every candidate pair, geometry -> law -> loads on both bodies.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "contact_batch.h"
#include "contact_kinematics.h"
#include "contact_law.h"
#include "contact_store.h"
#include "grains.h"
#include "thread_balance.h"
#include "tree_sum.h"
#include "walls.h"

namespace rolldem {

// Loads of one contact on A and B, in global axes, moments about each grain's centre.
struct PairLoads {
  Vec2 force_a;
  double moment_a = 0.0;
  Vec2 force_b;
  double moment_b = 0.0;
};

// Eq. 36 and MODEL.md section 4. r_b is B's radius (r_A for a wall, its image grain).
//  paper:  A gets F_N n + (F_s + F_r) x and r_A (F_s + F_r) + M_r; B, evaluating the contact
//          with itself as A, gets -F_N n - F_s x + F_r x and r_B (F_s - F_r) - M_r.
//  torque: F_r acts only through the torques +r_eff F_r on A and -r_eff F_r on B,
//          r_eff = 2 r_A r_B / (r_A + r_B): no net force, no net torque.
inline PairLoads distribute_loads(const ContactFrame& f, double r_a, double r_b,
                                  const ContactLoads& l, RollingForceMode mode) {
  PairLoads out;
  const Vec2 normal_force = l.f_n * f.n;
  if (mode == RollingForceMode::paper) {
    out.force_a = normal_force + (l.f_s + l.f_r) * f.x;
    out.force_b = -normal_force + (l.f_r - l.f_s) * f.x;
    out.moment_a = r_a * (l.f_s + l.f_r) + l.m_r;
    out.moment_b = r_b * (l.f_s - l.f_r) - l.m_r;
  } else {
    const double r_eff = 2.0 * r_a * r_b / (r_a + r_b);
    out.force_a = normal_force + l.f_s * f.x;
    out.force_b = -out.force_a;
    out.moment_a = r_a * l.f_s + r_eff * l.f_r + l.m_r;
    out.moment_b = r_b * l.f_s - r_eff * l.f_r - l.m_r;
  }
  return out;
}

// Work the rolling force does on the bodies beyond what its spring accounts for (J): the
// spring takes -F_r du_r from the motion, but the loads of eq. 36 do work on other motions.
//  paper, two grains: F_r [(dc_A + dc_B).x + r_A dtheta_A - r_B dtheta_B] - F_r du_r
//                     (the momentum defect 2 F_r x working on the pair's mean motion);
//  paper, wall:       F_r (du_s - du_r) (F_r acts at the contact point, working on the slip);
//  torque:            F_r r_eff (dtheta_A - dtheta_B) - F_r du_r (zero for equal radii).
// `b` is ignored for a wall (dtheta_b is the wall's rotation).
double rolling_force_excess_work(const ContactFrame& f, const DiskMotion& a, const DiskMotion& b,
                                 bool wall, double f_r, RollingForceMode mode);

// The sum of one batch's energy terms (contact c of the store in slot c % kEnergyBatch, zero in
// the slots of open contacts and past the store's end), in a fixed pairwise tree: slot k with
// k + 8, then those eight by tree_sum8 (k with k + 4, then k + 2, then k + 1). The order is the
// one a vector of the 16 adds in, so the terms do not wait on each other one contact after
// another.
inline double energy_batch_sum(const double (&terms)[16]) {
  double half[8];
  for (int k = 0; k < 8; ++k) half[k] = terms[k] + terms[k + 8];
  return tree_sum8(half);
}

struct ForcePassStats {
  double dissipated = 0.0;       // J this step
  double rolling_force_work = 0.0;  // rolling_force_excess_work summed over contacts, J
  double wall_work = 0.0;        // work of the walls' prescribed motion on the grains, J
  std::size_t active = 0;        // contacts with u_n > 0
  std::size_t sliding = 0;       // of which a friction cap binds
};

// Buffers of the force pass, kept from step to step so that a step allocates nothing (Simulation
// owns one). The pass scatters each contact's loads straight onto its grains, in the order of the
// store, so each grain's loads are summed in that order: the serial scatter's bits. On T > 1
// threads the store is cut into T blocks of whole runs of kEnergyRun contacts, block k computed
// by thread k. A grain all of whose contributions come from one block is written by the thread
// computing that block, straight away; a grain touched by two blocks (near a cut: its A- and
// B-sides in different blocks) is *shared*: its contributions go to `deferred_loads`, and after
// the barrier one thread adds them in the order of the store. The energy terms are summed per
// batch of kEnergyBatch contacts (energy_batch_sum), the batch sums per run of kEnergyRun
// contacts (in store order, from zero), then the run sums in run order; the walls' reactions in
// store order after the team. Every number is therefore the same, bit for bit, for any thread
// count. The layout depends on the candidate pairs and the block count only: it is rebuilt when
// invalidate() was called (Simulation does so whenever its store adopts new pairs), or the
// store's size, the grain count, the block count or the cuts of the ThreadBalance changed.
struct ForcePassWorkspace {
  static constexpr std::size_t kEnergyRun = 256;  // contacts per energy run and block unit
  static constexpr std::size_t kEnergyBatch = 16;  // contacts per energy tree (energy_batch_sum)

  void invalidate() { layout_valid = false; }

  // Internals of force_pass (force_pass.cpp).
  struct Loads {
    double fx = 0.0, fy = 0.0, moment = 0.0;  // on one body of a contact, N, N, N m
  };
  struct RunSums {
    double dissipated = 0.0;    // J
    double rolling_work = 0.0;  // rolling_force_excess_work, J
    std::size_t active = 0;     // contacts closed (u_n > 0)
    std::size_t sliding = 0;    // of which a friction cap binds
  };
  struct WallContactLoads {
    Loads on_a;           // A's loads, for the wall's reaction
    bool closed = false;  // u_n > 0 this step
  };
  std::size_t layout_contacts = 0;  // store size the layout was built for
  std::size_t layout_grains = 0;    // grain count it was built for
  int layout_blocks = 0;            // block count it was built for (from the thread count)
  std::uint64_t layout_cuts = 0;    // ThreadBalance::version it was built for
  bool layout_valid = false;
  std::vector<std::size_t> block_first;      // block k: contacts [block_first[k], [k + 1]) of
                                             // the store (blocks + 1 entries)
  std::vector<std::uint32_t> wall_contacts;  // contacts with a wall, ascending
  std::vector<WallContactLoads> wall_loads;  // one per wall_contacts entry
  std::vector<RunSums> runs;                 // one per run of kEnergyRun contacts
  // On several blocks, each block's runs' sums as it goes, in lines of its own: block k's from
  // block_runs[block_runs_first[k]], copied into `runs` at the block's end (force_pass.cpp).
  std::vector<RunSums> block_runs;
  std::vector<std::size_t> block_runs_first;
  // Shared grains (only with threads): each contribution 2 c + side (side 0: the grain is the
  // contact's A, 1: its B), ascending; its loads; and per shared grain (shared_grains[s]) the
  // slots shared_slots[shared_offsets[s] .. shared_offsets[s + 1]), ascending.
  std::vector<std::uint32_t> deferred;
  std::vector<Loads> deferred_loads;
  std::vector<std::uint32_t> shared_grains, shared_offsets, shared_slots;
  // Per grain, while building: the block writing it (or, for a grain no contact touches, one
  // beside it), kSharedGrain if several do. Set from the blocks' ranges of A, marked only in the
  // windows near the cuts: grains [grain_begin, grain_end), which only contacts
  // [contact_begin, contact_end) of the store may touch (force_pass.cpp).
  std::vector<std::uint8_t> owner;
  struct Window {
    std::size_t grain_begin, grain_end, contact_begin, contact_end;
  };
  std::vector<Window> windows;
  // For ForcePassInput::clear_loads, the grains block k's thread zeroes:
  // clear_ranges[clear_first[k] .. clear_first[k + 1]), runs of consecutive grains, ascending.
  // The grains it writes alone, those no contact touches in its range of A, and an even share
  // (by index) of the shared ones (written only after the barrier) and of those no contact
  // touches in a window. It zeroes them as its contacts reach them: before run r, those below
  // run_reach[r], 1 + the highest grain that run or any before it touches.
  struct GrainRange {
    std::uint32_t block, begin, end;
  };
  std::vector<GrainRange> clear_ranges;
  std::vector<std::size_t> clear_first;
  std::vector<std::uint32_t> run_reach;  // one per run of kEnergyRun contacts
  // Per batch of kEnergyBatch contacts (batch c / kEnergyBatch): for how many more steps the
  // fast path runs it with the sliding branches (ContactKernel's `sliding`): kSlidingMemory
  // after a step in which a contact there slid, counting down to 0. A guess, kept through new
  // layouts; a wrong one costs time, no bit (a lane found sliding without the branches goes to
  // the scalar law).
  static constexpr std::uint8_t kSlidingMemory = 16;
  std::vector<std::uint8_t> sliding_guess;
};

struct ForcePassInput {
  const ContactParams* grain_contact = nullptr;  // grain-grain law
  const ContactParams* wall_contact = nullptr;   // grain-wall law
  double dt = 0.0;                               // s
  // When set, receives the law's loads of every candidate pair (zero when open), in the
  // order of the store. For the pair lab and tests; the hot path passes nullptr.
  std::vector<ContactLoads>* record = nullptr;
  // Threads for the pass (thread_team.h), 1 to 64 (values outside are clamped). Every result,
  // bit for bit, is the same whatever the number (ForcePassWorkspace says why).
  int threads = 1;
  // Buffers kept between calls; nullptr: the pass uses (and allocates) its own.
  ForcePassWorkspace* workspace = nullptr;
  // Which build of the SIMD fast path runs the grain-grain contacts (contact_batch.h); scalar:
  // none. Every choice gives the same bits.
  SimdLevel simd = SimdLevel::best;
  // Where the blocks are cut, and what records each block's time (thread_balance.h); nullptr,
  // or a balance for another thread count: even cuts, untimed.
  ThreadBalance* balance = nullptr;
  // Zero grains.fx/fy/moment first, each grain on the thread that writes it (so that its
  // cache lines stay on that core), rather than add to what they hold.
  bool clear_loads = false;
};

// Adds contact loads to grains.fx/fy/moment (cleared first with `clear_loads`, else by the
// caller) and to walls' force and moment; updates the histories. Velocities are those of the
// half step before the positions. Every load and wall reaction is the sum, in the order of the
// store, of the contacts' shares; the energy terms per batch, the batches per run, then the runs
// (ForcePassWorkspace).
ForcePassStats force_pass(Grains& grains, Walls& walls, ContactStore& store,
                          const ForcePassInput& input);

// Which mechanisms a parameter set actually uses (a zero coefficient or cap switches one off).
ContactMechanisms mechanisms_used(const ContactParams& p);

}  // namespace rolldem
