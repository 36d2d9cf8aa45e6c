// The force pass: for every candidate pair, geometry -> law -> loads on both bodies.
#pragma once

#include <cstdint>
#include <vector>

#include "contact_kinematics.h"
#include "contact_law.h"
#include "contact_store.h"
#include "grains.h"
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

struct ForcePassStats {
  double dissipated = 0.0;       // J this step
  double rolling_force_work = 0.0;  // rolling_force_excess_work summed over contacts, J
  double wall_work = 0.0;        // work of the walls' prescribed motion on the grains, J
  std::size_t active = 0;        // contacts with u_n > 0
  std::size_t sliding = 0;       // of which a friction cap binds
};

// Buffers of the threaded force pass, kept from step to step so that a step allocates nothing
// (Simulation owns one). The store is cut into one block of contacts per thread, at grain
// boundaries (block k holds the contacts whose A is one of its grains), and the pass runs in
// three phases whose results do not depend on where the blocks are cut:
//  1. per contact, each thread over its block (then, done early, over the ends of the blocks
//     still in progress): kinematics, law, history update, and the loads on each side into
//     `side` (zero for an open contact), the energy terms into `tally`;
//  2. per grain, each thread over the grains of its block: the grain adds the loads of its
//     contacts in the order of the store (the adjacency below), as a serial scatter would;
//  3. a relay over the blocks in order: each thread continues the step's energy sums and the
//     walls' reactions over its block where the block before left them, so that they too are
//     summed contact after contact in the order of the store.
// Every number is therefore the same, bit for bit, for any thread count, and the same as the
// serial pass before the threads. The adjacency depends only on the candidate pairs: it is
// rebuilt when invalidate() was called (Simulation does so whenever its store adopts new pairs)
// or the sizes no longer match.
struct ForcePassWorkspace {
  void invalidate() { adjacency_valid = false; }

  // Internals of force_pass (force_pass.cpp).
  struct SideLoads {
    double fx = 0.0, fy = 0.0, moment = 0.0;  // on one body of a contact, N, N, N m
  };
  struct Tally {
    double dissipated = 0.0;    // J
    double rolling_work = 0.0;  // rolling_force_excess_work, J
  };
  // Grain -> its contacts: the entries of grain i are entries[offsets[i] .. offsets[i + 1]),
  // each 2 c + side (side 0: the grain is the contact's A, 1: its B), ascending in c.
  std::vector<std::uint32_t> offsets, entries;
  std::vector<std::uint32_t> wall_contacts;  // contacts with a wall, ascending
  std::size_t adjacency_contacts = 0;        // store size the adjacency was built for
  bool adjacency_valid = false;
  std::vector<SideLoads> side;               // 2 per contact: A's loads, then B's
  std::vector<Tally> tally;                  // per contact
  std::vector<std::uint8_t> state;           // per contact: 1 when closed
};

struct ForcePassInput {
  const ContactParams* grain_contact = nullptr;  // grain-grain law
  const ContactParams* wall_contact = nullptr;   // grain-wall law
  double dt = 0.0;                               // s
  // When set, receives the law's loads of every candidate pair (zero when open), in the
  // order of the store. For the pair lab and tests; the hot path passes nullptr.
  std::vector<ContactLoads>* record = nullptr;
  // OpenMP threads for the pass, 1 to 64 (values outside are clamped). Every result, bit for
  // bit, is the same whatever the number: each sum is formed in the order of the store (above).
  int threads = 1;
  // Buffers kept between calls; nullptr: the pass uses (and allocates) its own.
  ForcePassWorkspace* workspace = nullptr;
};

// Adds contact loads to grains.fx/fy/moment (which the caller clears) and to walls' force and
// moment; updates the histories. Velocities are those of the half step before the positions.
// Every load and statistic is the sum, in the order of the store, of the contacts' shares.
ForcePassStats force_pass(Grains& grains, Walls& walls, ContactStore& store,
                          const ForcePassInput& input);

// Which mechanisms a parameter set actually uses (a zero coefficient or cap switches one off).
ContactMechanisms mechanisms_used(const ContactParams& p);

}  // namespace rolldem
