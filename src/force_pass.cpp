#include "force_pass.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>
#include <type_traits>

#include "load_scatter.h"
#include "pair_scan.h"
#include "slot_groups.h"
#include "thread_team.h"

namespace rolldem {

ContactMechanisms mechanisms_used(const ContactParams& p) {
  ContactMechanisms m;
  m.rolling_force = p.mu_r > 0.0 && (p.k_r > 0.0 || p.c_r > 0.0);
  m.rolling_moment = p.rolling_eccentricity > 0.0 && (p.k_theta > 0.0 || p.c_theta > 0.0);
  return m;
}

double rolling_force_excess_work(const ContactFrame& f, const DiskMotion& a, const DiskMotion& b,
                                 bool wall, double f_r, RollingForceMode mode) {
  const double spring_share = f_r * f.inc.du_r;
  if (mode == RollingForceMode::torque) {
    const double r_b = wall ? a.r : b.r;
    const double r_eff = 2.0 * a.r * r_b / (a.r + r_b);
    return f_r * r_eff * f.inc.dtheta_r - spring_share;
  }
  if (wall) return f_r * f.inc.du_s - spring_share;
  return f_r * (dot(a.displacement + b.displacement, f.x) + a.r * a.dtheta - b.r * b.dtheta) -
         spring_share;
}

namespace {

constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();
constexpr std::size_t kRun = ForcePassWorkspace::kEnergyRun;
// ForcePassWorkspace::owner, beside block indices 0 .. ThreadBalance::kMaxThreads - 1.
constexpr std::uint8_t kNoBlock = 0xFF, kSharedGrain = 0xFE;
static_assert(ThreadBalance::kMaxThreads <= kSharedGrain);

// The balance that cuts the blocks: `balance` when it is for `blocks` threads, else none (even
// cuts, untimed).
ThreadBalance* balance_for(ThreadBalance* balance, int blocks) {
  return balance && balance->threads() == blocks ? balance : nullptr;
}

// First contact of block k of `blocks`: block k holds the runs from the cut of `balance` (or
// an even one, R k / blocks) to block k + 1's, of the R runs of kRun contacts (the last run may
// be short).
std::size_t block_begin(int k, int blocks, std::size_t n_contacts, const ThreadBalance* balance) {
  const std::size_t runs = (n_contacts + kRun - 1) / kRun;
  return std::min(n_contacts, cut_begin(balance, blocks, k, runs) * kRun);
}

// Contacts taken through each stage of phase 1 together (a divisor of kRun).
constexpr std::size_t kBatch = ContactBatch::kLanes;
static_assert(kRun % kBatch == 0 && kBatch == ForcePassWorkspace::kEnergyBatch);

// What the scalar path finds for one contact: its energy terms, counts and loads.
struct ScalarOutcome {
  double dissipated = 0.0, rolling_work = 0.0;  // J
  bool sliding = false;
  bool closed = false;                   // u_n > 0 after the law
  ForcePassWorkspace::Loads on_a, on_b;  // zero unless closed
};

DiskMotion motion_of(const Grains& g, std::size_t i, double dt) {
  return {{g.x[i], g.y[i]}, {g.vx[i] * dt, g.vy[i] * dt}, g.omega[i] * dt, g.r[i]};
}

// The wall contacts, the energy runs and, on several blocks, the shared grains with their
// contributions (ForcePassWorkspace). Allocates only when the store outgrows the buffers.
void build_layout(ForcePassWorkspace& ws, const ContactStore& store, std::size_t n_grains,
                  int blocks, const ThreadBalance* balance, SimdLevel level) {
  const std::size_t n = store.size();
  ws.block_first.resize(static_cast<std::size_t>(blocks) + 1);
  for (int k = 0; k <= blocks; ++k) ws.block_first[k] = block_begin(k, blocks, n, balance);
  ws.runs.resize((n + kRun - 1) / kRun);
  scan_pair_runs(level, store.keys, kRun, ws.run_reach, ws.wall_contacts);
  ws.wall_loads.resize(ws.wall_contacts.size());
  // On several blocks, each block's runs in block_runs from block_runs_first[k], a cache line
  // at least after the block before's end (so that no line holds two blocks' sums).
  constexpr std::size_t kLineGap = (64 + sizeof(ForcePassWorkspace::RunSums) - 1) /
                                   sizeof(ForcePassWorkspace::RunSums);
  ws.block_runs_first.assign(static_cast<std::size_t>(blocks), 0);
  std::size_t block_runs = 0;
  for (int k = 0; blocks > 1 && k < blocks; ++k) {
    ws.block_runs_first[k] = block_runs + kLineGap;
    const std::size_t contacts = ws.block_first[k + 1] - ws.block_first[k];
    block_runs = ws.block_runs_first[k] + (contacts + kRun - 1) / kRun;
  }
  ws.block_runs.resize(block_runs);
  ws.deferred.clear();
  ws.shared_grains.clear();
  ws.shared_offsets.assign(1, 0);
  ws.shared_slots.clear();
  if (blocks > 1) {
    // Which block writes each grain: the one all its contributions come from, else none alone.
    // Only grains near a cut can have two: the store is sorted by A and a pair's B > A, so
    // block k touches grains from its first A, lo(k), up to below reach(k), 1 + the highest any
    // block up to k touches. A grain in [lo(k), lo(k + 1)) is touched by no other block unless
    // it lies below reach(k - 1): the window [lo(k), reach(k - 1)). Outside the windows a grain
    // gets the block of its A range (whether or not a contact touches it); inside, the blocks
    // that touch it are marked, from the contacts of the runs that reach the window up to the
    // first A beyond it. (Marking every contact took 24-38 us of a 58-93 us layout of the main
    // job's 15200 pairs on 2 blocks; marking the windows, the layout takes 20 us.)
    // lo[k]: the first A of blocks k and on (n_grains: none).
    std::array<std::size_t, ThreadBalance::kMaxThreads + 1> lo;
    lo[blocks] = n_grains;
    for (int k = blocks - 1; k >= 0; --k)
      lo[k] = ws.block_first[k] < ws.block_first[k + 1] ? store.keys[ws.block_first[k]].a
                                                         : lo[k + 1];
    const auto reach_before = [&](int k) -> std::size_t {  // 1 + highest grain of blocks < k
      const std::size_t first = ws.block_first[k];
      return first == 0 ? 0 : ws.run_reach[(first - 1) / kRun];
    };
    ws.owner.resize(n_grains);
    for (int k = 0; k < blocks; ++k) {
      const std::size_t begin = k == 0 ? 0 : lo[k], end = lo[k + 1];
      if (begin < end)
        std::fill(ws.owner.begin() + begin, ws.owner.begin() + end, static_cast<std::uint8_t>(k));
    }
    const auto mark = [&](std::uint32_t grain, int block) {
      std::uint8_t& o = ws.owner[grain];
      if (o == kNoBlock)
        o = static_cast<std::uint8_t>(block);
      else if (o != block)
        o = kSharedGrain;
    };
    // The windows, merged where they meet, each with the contacts that may touch it.
    ws.windows.clear();
    for (int k = 1; k < blocks; ++k) {
      const std::size_t begin = lo[k], end = std::min(reach_before(k), n_grains);
      if (begin >= end) continue;
      const auto reaches = [begin](std::uint32_t reach) { return reach <= begin; };
      const std::size_t first_contact =
          static_cast<std::size_t>(
              std::partition_point(ws.run_reach.begin(), ws.run_reach.end(), reaches) -
              ws.run_reach.begin()) * kRun;
      const auto below_end = [end](PairKey key) { return key.a < end; };
      const std::size_t end_contact = static_cast<std::size_t>(
          std::partition_point(store.keys.begin(), store.keys.end(), below_end) -
          store.keys.begin());
      if (!ws.windows.empty() && ws.windows.back().grain_end >= begin) {
        ws.windows.back().grain_end = end;
        ws.windows.back().contact_end = end_contact;
      } else {
        ws.windows.push_back({begin, end, first_contact, end_contact});
      }
    }
    for (const ForcePassWorkspace::Window& w : ws.windows) {
      std::fill(ws.owner.begin() + w.grain_begin, ws.owner.begin() + w.grain_end, kNoBlock);
      const auto inside = [&w](std::uint32_t grain) {
        return grain >= w.grain_begin && grain < w.grain_end;
      };
      int k = 0;
      for (std::size_t c = w.contact_begin; c < w.contact_end; ++c) {
        while (c >= ws.block_first[k + 1]) ++k;
        const PairKey key = store.keys[c];
        if (inside(key.a)) mark(key.a, k);
        if (!key.is_wall() && inside(key.b)) mark(key.b, k);
      }
      for (std::size_t i = w.grain_begin; i < w.grain_end; ++i)
        if (ws.owner[i] == kSharedGrain) ws.shared_grains.push_back(static_cast<std::uint32_t>(i));
    }
    // Only the windows' contacts can touch a shared grain (each taken once: two windows'
    // contacts may overlap).
    std::size_t next_contact = 0;
    for (const ForcePassWorkspace::Window& w : ws.windows) {
      for (std::size_t c = std::max(w.contact_begin, next_contact); c < w.contact_end; ++c) {
        const PairKey key = store.keys[c];
        const auto entry = static_cast<std::uint32_t>(2 * c);
        if (ws.owner[key.a] == kSharedGrain) ws.deferred.push_back(entry);
        if (!key.is_wall() && ws.owner[key.b] == kSharedGrain) ws.deferred.push_back(entry + 1);
      }
      next_contact = std::max(next_contact, w.contact_end);
    }
    // The slots of each shared grain, ascending.
    const auto shared_index = [&](std::uint32_t entry) {
      const PairKey key = store.keys[entry / 2];
      const std::uint32_t grain = entry % 2 == 0 ? key.a : key.b;
      return std::lower_bound(ws.shared_grains.begin(), ws.shared_grains.end(), grain) -
             ws.shared_grains.begin();
    };
    group_slots(
        ws.shared_grains.size(), ws.deferred.size(),
        [&](std::size_t slot) { return static_cast<std::size_t>(shared_index(ws.deferred[slot])); },
        ws.shared_offsets, ws.shared_slots);
  }
  // The grains each block clears: runs in grain order, then ordered by block. On one block,
  // all of them; on several, a grain's owner, or for a grain that has none alone, a block by
  // its index. The owners lie in long runs (a block's range of A), skipped eight at a time.
  const auto clearer = [&](std::size_t i) {
    const std::uint8_t o = ws.owner[i];
    return o < blocks ? o : static_cast<std::uint32_t>(i * blocks / n_grains);
  };
  const auto same_owner_end = [&](std::size_t i) {  // the end of the run of ws.owner[i]
    const std::uint8_t o = ws.owner[i];
    const std::uint64_t all_o = 0x0101010101010101ull * o;
    std::size_t end = i + 1;
    for (std::uint64_t word; end + 8 <= n_grains; end += 8) {
      std::memcpy(&word, ws.owner.data() + end, sizeof word);
      if (word != all_o) break;
    }
    while (end < n_grains && ws.owner[end] == o) ++end;
    return end;
  };
  const auto next_unlike = [&](std::size_t i) {  // past grain i and those owned as it is
    return ws.owner[i] < blocks ? same_owner_end(i) : i + 1;
  };
  ws.clear_ranges.clear();
  if (blocks == 1 && n_grains > 0)
    ws.clear_ranges.push_back({0, 0, static_cast<std::uint32_t>(n_grains)});
  for (std::size_t i = 0; blocks > 1 && i < n_grains;) {
    const std::uint32_t k = clearer(i);
    std::size_t end = next_unlike(i);
    while (end < n_grains && clearer(end) == k) end = next_unlike(end);
    ws.clear_ranges.push_back(
        {k, static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(end)});
    i = end;
  }
  std::sort(ws.clear_ranges.begin(), ws.clear_ranges.end(),
            [](const auto& p, const auto& q) {
              return p.block != q.block ? p.block < q.block : p.begin < q.begin;
            });
  ws.clear_first.resize(static_cast<std::size_t>(blocks) + 1);
  for (int k = 0; k <= blocks; ++k) {
    const auto before_k = [k](const auto& r) { return r.block < static_cast<std::uint32_t>(k); };
    ws.clear_first[k] = static_cast<std::size_t>(
        std::partition_point(ws.clear_ranges.begin(), ws.clear_ranges.end(), before_k) -
        ws.clear_ranges.begin());
  }
  ws.deferred_loads.resize(ws.deferred.size());
  ws.layout_contacts = n;
  ws.layout_grains = n_grains;
  ws.layout_blocks = blocks;
  ws.layout_cuts = balance ? balance->version() : 0;
  ws.layout_valid = true;
}

template <ContactMechanisms M>
ForcePassStats force_pass_impl(Grains& g, Walls& walls, ContactStore& store,
                               const ForcePassInput& in, ForcePassWorkspace& ws, int threads,
                               int blocks, ThreadBalance* balance) {
  using Loads = ForcePassWorkspace::Loads;
  // The positions and radii read through a const view: a write access to them would mark the
  // grains' positions touched (grain_records.h), from every thread.
  const Grains& state = g;
  if (in.record) in.record->assign(store.size(), ContactLoads{});
  ThreadTeam& team = ThreadTeam::local();
  team.run(threads, [&](int k) {
    // Each thread its own copies of the pointers and constants, locals whose address no one
    // takes: reached through the closure, they would be reloaded after every store to a
    // grain's load (and the parameters copied, so that what the law derives from them alone,
    // 1/k and 1/dt, stays out of the loop).
    const double dt = in.dt;
    ContactLoads* const record = in.record ? in.record->data() : nullptr;
    const ContactParams pg = *in.grain_contact;
    const ContactParams pw = *in.wall_contact;
    const PairKey* const keys = store.keys.data();
    const std::size_t* const block_first = ws.block_first.data();
    ContactHistories& history = store.history;
    const std::uint32_t* const deferred = ws.deferred.data();
    const std::uint32_t* const deferred_end = deferred + ws.deferred.size();
    Loads* const deferred_loads = ws.deferred_loads.data();
    const std::uint32_t* const wall_contacts = ws.wall_contacts.data();
    const std::uint32_t* const wall_contacts_end = wall_contacts + ws.wall_contacts.size();
    ForcePassWorkspace::WallContactLoads* const wall_loads = ws.wall_loads.data();
    ForcePassWorkspace::RunSums* const runs = ws.runs.data();
    std::uint8_t* const sliding_guess = ws.sliding_guess.data();
    double* const load_records = g.load_records.data();  // grain_loads.h
    // The fast path gives what the pass needs, not the record's every field (the tangent
    // stiffness): a recorded pass takes the scalar path throughout.
    const SimdLevel level = resolve_simd_level(in.simd);
    const bool fast_path = level != SimdLevel::scalar && record == nullptr;
    // Phase 1, per contact, in store order: kinematics, law, history, and the loads onto the
    // grains (or, for a shared grain, into its slot).
    ContactBatch lanes;  // this thread's
    const ContactKernel kernel(pg, M, dt, level);  // called only on the fast path
    // The plain scatter's builds: with apart lanes, and without (all fast: no select, the dense
    // panel's).
    const PlainScatter scatter_fast = plain_scatter(level, false);
    const PlainScatter scatter_with_apart = plain_scatter(level, true);
    // Block k on thread k: its grains are, roughly, the ones the same thread integrates and
    // boxes (the same cuts, contacts sorted by A), so they stay in its core's cache. Handing
    // blocks to whichever thread is free, 4 a thread, was 12% slower on 2 threads (the grains'
    // loads and positions changing core every step). Who computes a block changes no bit.
    {
      const auto block_start =  // timed only for a balance
          balance ? std::chrono::steady_clock::now() : std::chrono::steady_clock::time_point{};
      // The block's grains zeroed as its contacts reach them, a run ahead, not all before the
      // first contact: on a large problem a grain zeroed a block ahead has left the caches by
      // the time its loads land (the 1e6 panel's 24 MB of loads went to memory and back once
      // more a step).
      // Without clear_loads, no range to zero.
      using GrainRange = ForcePassWorkspace::GrainRange;
      const GrainRange* const clear_end = ws.clear_ranges.data() + ws.clear_first[k + 1];
      const GrainRange* next_clear =
          in.clear_loads ? ws.clear_ranges.data() + ws.clear_first[k] : clear_end;
      std::uint32_t cleared_to = 0;  // the block's grains below it in *next_clear are zero
      // Zeroes those of the block's grains below `grain_end` not zeroed yet.
      const auto clear_below = [&](std::uint32_t grain_end) {
        for (; next_clear != clear_end; ++next_clear) {
          const std::uint32_t begin = std::max(cleared_to, next_clear->begin);
          const std::uint32_t end = std::min(grain_end, next_clear->end);
          if (begin < end) {
            std::fill(load_records + kLoadRecordDoubles * begin,
                      load_records + kLoadRecordDoubles * end, 0.0);
            cleared_to = end;
          }
          if (next_clear->end > grain_end) return;
        }
      };
      const std::uint32_t* const run_reach = ws.run_reach.data();
      const std::size_t c0 = block_first[k];
      const std::size_t c1 = block_first[k + 1];
      const std::uint32_t* next_deferred =
          std::lower_bound(deferred, deferred_end, static_cast<std::uint32_t>(2 * c0));
      const std::uint32_t* next_wall =
          std::lower_bound(wall_contacts, wall_contacts_end, static_cast<std::uint32_t>(c0));
      // The block's runs' sums, which the caller reads from its core after the pass. Stored
      // into `runs` run by run, each line a worker stored to came back from the caller's core
      // (which read it last step), each holding up the worker's later stores (~0.4 us while
      // this VM's cores talk slowly). On several blocks they go to the block's own lines
      // (ForcePassWorkspace::block_runs) and into `runs` at its end, in one burst whose fetches
      // overlap: with the leapfrog's chunk sums likewise (integrator.cpp), 1.1% of the dense
      // panel's 2-thread step (docs/benchmarks.md, session 17). The wall contacts' loads, read
      // so too, measured no faster so (the main job's force pass 88.2-89.1 us against 87.1-87.7).
      const std::size_t first_run = c0 / kRun;
      ForcePassWorkspace::RunSums* const block_runs =
          blocks > 1 ? ws.block_runs.data() + ws.block_runs_first[k] : runs + first_run;
      // A grain's A-side loads from consecutive contacts (the store is sorted by A; a pair is
      // never (a, a)) are summed in registers and stored when A changes: the additions of one
      // += per contact, in the same order, without each waiting on the store before it. (The
      // plain batches' scatter, load_scatter.h, takes them over and hands them back.)
      std::size_t held = HeldLoads::kNone;
      double held_fx = 0.0, held_fy = 0.0, held_moment = 0.0;
      const auto store_held = [&] {
        if (held == HeldLoads::kNone) return;
        double* const record = load_records + kLoadRecordDoubles * held;
        record[load_fx] = held_fx;
        record[load_fy] = held_fy;
        record[load_moment] = held_moment;
        held = HeldLoads::kNone;
      };
      // Contact loads onto A (held while A stays the same) and onto B, in store order.
      const auto onto_a = [&](std::uint32_t a, const Loads& l) {
        if (a != held) {
          store_held();
          held = a;
          const double* const record = load_records + kLoadRecordDoubles * a;
          held_fx = record[load_fx];
          held_fy = record[load_fy];
          held_moment = record[load_moment];
        }
        held_fx += l.fx;
        held_fy += l.fy;
        held_moment += l.moment;
      };
      const auto onto_b = [&](std::uint32_t b, const Loads& l) {
        double* const record = load_records + kLoadRecordDoubles * b;
        record[load_fx] += l.fx;
        record[load_fy] += l.fy;
        record[load_moment] += l.moment;
      };
      // The scalar path of one contact (the reference the fast path reproduces bit for bit):
      // kinematics, law and history; returns the energy terms, counts and loads.
      const auto scalar_contact = [&](std::size_t c, bool wall) {
        ScalarOutcome out;
        const PairKey key = keys[c];
        ContactHistory h = history.get(c);
        const DiskMotion a = motion_of(g, key.a, dt);
        DiskMotion b;
        ContactFrame frame;
        Vec2 relative_displacement;
        bool apart;
        if (!wall) {
          const std::size_t j = key.b;
          const Vec2 branch = a.centre - Vec2{state.x[j], state.y[j]};
          const double reach = a.r + state.r[j];
          apart = dot(branch, branch) >= reach * reach && !(h.u_n_prev > 0.0);
          if (!apart) {
            b = motion_of(g, j, dt);
            frame = disk_disk_frame(a, b);
            relative_displacement = a.displacement - b.displacement;
          }
        } else {
          const Wall& w = walls[key.wall_index()];
          const WallPoint wp = closest_point(w, a.centre);
          apart = wp.distance >= a.r && !(h.u_n_prev > 0.0);
          if (!apart) {
            const WallMotion wm{wp.normal, wp.point, wall_point_displacement(w, a.centre, dt),
                                w.omega * dt};
            frame = disk_wall_frame(a, wm);
            relative_displacement = a.displacement - wm.point_displacement;
            b.r = a.r;  // the wall's image grain
          }
        }
        if (apart) {
          history.set(c, {0.0, 0.0, 0.0, kUnknown});  // apart, and already apart last step
          return out;
        }
        // A pair met for the first time already overlapping: its previous overlap from the
        // motion.
        if (std::isnan(h.u_n_prev)) h.u_n_prev = frame.inc.u_n + dot(relative_displacement, frame.n);
        const ContactParams& params = wall ? pw : pg;
        const ContactResult result = contact_law<M>(params, frame.inc, h, dt);
        // Field by field: a struct copy here goes through the stack in 16-byte pieces whose
        // loads wait on 8-byte stores (store forwarding fails).
        history.f_s[c] = result.history.f_s;
        history.f_r[c] = result.history.f_r;
        history.m_s[c] = result.history.m_s;
        history.u_n_prev[c] = frame.inc.u_n <= 0.0 ? kUnknown : result.history.u_n_prev;
        if (record) record[c] = result.loads;
        out.dissipated = result.loads.dissipated;
        if (frame.inc.u_n <= 0.0) return out;
        out.closed = true;
        out.sliding = result.loads.sliding;
        if constexpr (M.rolling_force)
          out.rolling_work = rolling_force_excess_work(frame, a, b, wall, result.loads.f_r,
                                                       params.rolling_force);
        const PairLoads loads = distribute_loads(frame, a.r, b.r, result.loads, params.rolling_force);
        out.on_a = {loads.force_a.x, loads.force_a.y, loads.moment_a};
        out.on_b = {loads.force_b.x, loads.force_b.y, loads.moment_b};
        return out;
      };
      for (std::size_t run_begin = c0; run_begin < c1; run_begin += kRun) {
        const std::size_t run_end = std::min(run_begin + kRun, c1);
        clear_below(run_reach[run_begin / kRun]);
        double run_dissipated = 0.0, run_rolling_work = 0.0;
        std::size_t run_active = 0, run_sliding = 0;
        for (std::size_t batch = run_begin; batch < run_end; batch += kBatch) {
          const std::size_t n_batch = std::min(kBatch, run_end - batch);
          // Stage 1, the fast path over the batch.
          std::uint8_t& expect_sliding = sliding_guess[batch / kBatch];
          if (fast_path) {
            kernel(batch_input(store, batch, g), n_batch, lanes, expect_sliding > 0);
          }
          std::size_t batch_active = 0, batch_sliding = 0;
          // Each slot's energy terms, for energy_batch_sum: the fast lanes' where the kernel left
          // them (added as the vectors it stored), the others' written below, zero where open
          // or past the batch.
          double(&dissipated)[kBatch] = lanes.dissipated;
          double(&rolling_work)[kBatch] = lanes.rolling_work;
          for (std::size_t s = fast_path ? n_batch : 0; s < kBatch; ++s)
            dissipated[s] = rolling_work[s] = 0.0;
          // Stage 2: each contact's results, from the lanes or the scalar path, onto the grains
          // (or slots, or the wall's list) in store order. A closed contact's loads go onto each
          // grain; a shared grain's slot takes them, zero when open. A batch whose lanes are all
          // fast or apart (so no wall) and touch no shared grain takes a loop without those
          // tests: the same additions in the same order, an apart lane's loads as zeros, which
          // change no sum (a sum of loads started from +0 is never -0). Where pairs come apart
          // (22% of the main job's lanes over its run, most after its lattice fails), 79% of
          // the batches held an apart lane.
          bool plain = fast_path &&
                       (next_deferred == deferred_end || *next_deferred >= 2 * (batch + n_batch));
          std::int64_t statuses = 0;  // ContactBatch::fast is 0, apart 1, scalar 2
          if (plain) {
            for (std::size_t s = 0; s < n_batch; ++s) statuses |= lanes.status[s];
            plain = statuses <= ContactBatch::apart;
          }
          if (plain) {
            HeldLoads handed{held, {held_fx, held_fy, held_moment, 0.0}};
            const ScatterCounts counts =
                (statuses == ContactBatch::fast ? scatter_fast : scatter_with_apart)(
                    keys + batch, n_batch, lanes, load_records, handed);
            held = handed.grain;
            held_fx = handed.sums[load_fx];
            held_fy = handed.sums[load_fy];
            held_moment = handed.sums[load_moment];
            batch_active += counts.active;
            batch_sliding += counts.sliding;
          }
          for (std::size_t s = 0; s < n_batch && !plain; ++s) {
            const std::size_t c = batch + s;
            const PairKey key = keys[c];
            const bool wall = key.is_wall();
            bool closed = false;
            Loads on_a{}, on_b{};
            const std::int64_t status = fast_path ? lanes.status[s] : ContactBatch::scalar;
            if (status == ContactBatch::fast) {
              ++batch_active;
              batch_sliding += lanes.sliding[s];
              closed = true;
              on_a = {lanes.fa_x[s], lanes.fa_y[s], lanes.moment_a[s]};
              on_b = {lanes.fb_x[s], lanes.fb_y[s], lanes.moment_b[s]};
            } else if (status == ContactBatch::scalar) {
              const ScalarOutcome o = scalar_contact(c, wall);
              dissipated[s] = o.dissipated;
              rolling_work[s] = o.rolling_work;
              batch_active += o.closed;
              batch_sliding += o.sliding;
              closed = o.closed;
              on_a = o.on_a;
              on_b = o.on_b;
            }
            const auto entry = static_cast<std::uint32_t>(2 * c);
            if (key.a != held) store_held();
            if (next_deferred != deferred_end && *next_deferred == entry) {
              deferred_loads[next_deferred++ - deferred] = on_a;
            } else if (closed) {
              onto_a(key.a, on_a);
            }
            if (wall) {
              wall_loads[next_wall++ - wall_contacts] = {on_a, closed};
            } else if (next_deferred != deferred_end && *next_deferred == entry + 1) {
              deferred_loads[next_deferred++ - deferred] = on_b;
            } else if (closed) {
              onto_b(key.b, on_b);
            }
          }
          run_dissipated += energy_batch_sum(dissipated);
          if constexpr (M.rolling_force) run_rolling_work += energy_batch_sum(rolling_work);
          run_active += batch_active;
          run_sliding += batch_sliding;
          expect_sliding = batch_sliding > 0 ? ForcePassWorkspace::kSlidingMemory
                           : expect_sliding > 0 ? expect_sliding - 1
                                                : 0;
        }
        block_runs[run_begin / kRun - first_run] = {run_dissipated, run_rolling_work, run_active,
                                                    run_sliding};
      }
      if (blocks > 1)
        std::copy(block_runs, block_runs + (c1 - c0 + kRun - 1) / kRun, runs + first_run);
      clear_below(std::numeric_limits<std::uint32_t>::max());  // those no contact of it reached
      store_held();
      if (balance)
        balance->record(k,
                        std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                                      block_start).count(),
                        c1 - c0);
    }
    team.barrier();

    // Phase 2, the shared grains (an even share a thread): their slots added in the order of
    // the store.
    const std::size_t n_shared = ws.shared_grains.size();
    const std::size_t s_end = cut_begin(nullptr, blocks, k + 1, n_shared);
    for (std::size_t s = cut_begin(nullptr, blocks, k, n_shared); s < s_end; ++s) {
      const std::uint32_t grain = ws.shared_grains[s];
      double* const record = load_records + kLoadRecordDoubles * grain;
      double sum_fx = record[load_fx], sum_fy = record[load_fy], sum_moment = record[load_moment];
      for (std::uint32_t e = ws.shared_offsets[s]; e < ws.shared_offsets[s + 1]; ++e) {
        const Loads& l = deferred_loads[ws.shared_slots[e]];
        sum_fx += l.fx;
        sum_fy += l.fy;
        sum_moment += l.moment;
      }
      record[load_fx] = sum_fx;
      record[load_fy] = sum_fy;
      record[load_moment] = sum_moment;
    }
  });

  ForcePassStats stats;
  for (const ForcePassWorkspace::RunSums& run : ws.runs) {
    stats.dissipated += run.dissipated;
    if constexpr (M.rolling_force) stats.rolling_force_work += run.rolling_work;
    stats.active += run.active;
    stats.sliding += run.sliding;
  }
  // The walls' reactions, in store order: each wall takes the opposite of what A gets, moments
  // taken about its pivot.
  for (std::size_t w_c = 0; w_c < ws.wall_contacts.size(); ++w_c) {
    if (!ws.wall_loads[w_c].closed) continue;
    const PairKey key = store.keys[ws.wall_contacts[w_c]];
    Wall& w = walls[key.wall_index()];
    const Loads& on_a = ws.wall_loads[w_c].on_a;
    const Vec2 centre{state.x[key.a], state.y[key.a]};
    const Vec2 force_a{on_a.fx, on_a.fy};
    const double moment_about_pivot = cross(centre - w.pivot, force_a) + on_a.moment;
    w.force = w.force - force_a;
    w.moment -= moment_about_pivot;
    // Power of the wall's prescribed motion on A, over the coming step.
    stats.wall_work += (dot(force_a, w.velocity) + moment_about_pivot * w.omega) * in.dt;
  }
  return stats;
}

}  // namespace

ForcePassStats force_pass(Grains& grains, Walls& walls, ContactStore& store,
                          const ForcePassInput& input) {
  ForcePassWorkspace local;
  ForcePassWorkspace& ws = input.workspace ? *input.workspace : local;
  const int threads = std::clamp(input.threads, 1, ThreadBalance::kMaxThreads);
  const int blocks = threads;
  ThreadBalance* const balance = balance_for(input.balance, blocks);
  if (!ws.layout_valid || ws.layout_contacts != store.size() ||
      ws.layout_grains != grains.size() || ws.layout_blocks != blocks ||
      ws.layout_cuts != (balance ? balance->version() : 0))
    build_layout(ws, store, grains.size(), blocks, balance, input.simd);
  // New batches start with the sliding branches; kept ones keep their guess.
  ws.sliding_guess.resize((store.size() + kBatch - 1) / kBatch,
                          ForcePassWorkspace::kSlidingMemory);

  const ContactMechanisms a = mechanisms_used(*input.grain_contact);
  const ContactMechanisms b = mechanisms_used(*input.wall_contact);
  const bool rolling_force = a.rolling_force || b.rolling_force;
  const bool rolling_moment = a.rolling_moment || b.rolling_moment;
  if (rolling_force && rolling_moment)
    return force_pass_impl<ContactMechanisms{true, true}>(grains, walls, store, input, ws, threads,
                                                          blocks, balance);
  if (rolling_force)
    return force_pass_impl<ContactMechanisms{true, false}>(grains, walls, store, input, ws, threads,
                                                          blocks, balance);
  if (rolling_moment)
    return force_pass_impl<ContactMechanisms{false, true}>(grains, walls, store, input, ws, threads,
                                                          blocks, balance);
  return force_pass_impl<ContactMechanisms{false, false}>(grains, walls, store, input, ws, threads,
                                                          blocks, balance);
}

}  // namespace rolldem
