#include "force_pass.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <limits>
#include <thread>
#include <utility>

#ifdef _OPENMP
#include <omp.h>
#endif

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
constexpr std::uint8_t kClosed = 1;  // ForcePassWorkspace::state: the contact is closed
// The work: one block of contacts per thread, cut at grain boundaries (block k holds the
// contacts whose A is one of grains [first_grain[k], first_grain[k + 1])), of about equal contact
// counts. A thread computes its own block from the front, in chunks, so that from step to step the
// same contacts and grains stay in its core's cache; when done it takes chunks from the back of
// the blocks still in progress (a core slowed by other work, or a block with more closed
// contacts, is helped). Who computes a contact changes nothing: every sum is formed per contact
// or per grain, in the order of the store.
constexpr int kMaxThreads = 64;
constexpr std::uint32_t kChunk = 64;  // contacts taken at a time

struct Blocks {
  int count = 1;
  std::ptrdiff_t first_contact[kMaxThreads + 1] = {};
  std::ptrdiff_t first_grain[kMaxThreads + 1] = {};
};

Blocks cut_blocks(int count, const PairKey* keys, std::ptrdiff_t n_contacts,
                  std::ptrdiff_t n_grains) {
  Blocks b;
  b.count = count;
  for (int k = 1; k < count; ++k) {
    const std::ptrdiff_t target = n_contacts * k / count;
    if (target >= n_contacts) {
      b.first_contact[k] = n_contacts;
      b.first_grain[k] = n_grains;
      continue;
    }
    const std::uint32_t grain = keys[target].a;
    b.first_contact[k] = std::lower_bound(keys, keys + n_contacts, PairKey{grain, 0}) - keys;
    b.first_grain[k] = grain;
  }
  b.first_contact[count] = n_contacts;
  b.first_grain[count] = n_grains;
  return b;
}

// The contacts of a block not yet taken, [front, back), in one word so that its owner (from the
// front) and helpers (from the back) never take the same chunk.
struct alignas(64) Cursor {
  std::atomic<std::uint64_t> range{0};

  static std::uint64_t pack(std::uint32_t front, std::uint32_t back) {
    return std::uint64_t{back} << 32 | front;
  }
  void reset(std::ptrdiff_t front, std::ptrdiff_t back) {
    range.store(pack(static_cast<std::uint32_t>(front), static_cast<std::uint32_t>(back)),
                std::memory_order_relaxed);
  }
  bool take(bool from_front, std::uint32_t& begin, std::uint32_t& end) {
    std::uint64_t r = range.load(std::memory_order_relaxed);
    for (;;) {
      const auto front = static_cast<std::uint32_t>(r), back = static_cast<std::uint32_t>(r >> 32);
      if (front >= back) return false;
      const std::uint32_t n = std::min(kChunk, back - front);
      begin = from_front ? front : back - n;
      end = begin + n;
      const std::uint64_t next = from_front ? pack(end, back) : pack(front, begin);
      if (range.compare_exchange_weak(r, next, std::memory_order_relaxed)) return true;
    }
  }
};

DiskMotion motion_of(const Grains& g, std::size_t i, double dt) {
  return {{g.x[i], g.y[i]}, {g.vx[i] * dt, g.vy[i] * dt}, g.omega[i] * dt, g.r[i]};
}

// Grain -> (contact, side) in CSR form, each grain's entries ascending in the contact index
// (a counting sort over the store, in its order). Allocates only when the store outgrows the
// buffers.
void build_adjacency(ForcePassWorkspace& ws, const ContactStore& store, std::size_t n_grains) {
  std::vector<std::uint32_t>& offsets = ws.offsets;
  offsets.assign(n_grains + 1, 0);
  ws.wall_contacts.clear();
  for (std::size_t c = 0; c < store.size(); ++c) {
    const PairKey key = store.keys[c];
    ++offsets[key.a + 1];
    if (key.is_wall())
      ws.wall_contacts.push_back(static_cast<std::uint32_t>(c));
    else
      ++offsets[key.b + 1];
  }
  for (std::size_t i = 0; i < n_grains; ++i) offsets[i + 1] += offsets[i];
  ws.entries.resize(offsets[n_grains]);
  // offsets[i] serves as grain i's cursor, ending at the start of grain i + 1; shifted back after.
  for (std::size_t c = 0; c < store.size(); ++c) {
    const PairKey key = store.keys[c];
    const auto entry = static_cast<std::uint32_t>(2 * c);
    ws.entries[offsets[key.a]++] = entry;
    if (!key.is_wall()) ws.entries[offsets[key.b]++] = entry + 1;
  }
  for (std::size_t i = n_grains; i > 0; --i) offsets[i] = offsets[i - 1];
  offsets[0] = 0;
  ws.adjacency_contacts = store.size();
  ws.adjacency_valid = true;
}

// Sums formed one contact after another in the order of the store: each block's leg continues
// them once the leg of the block before has handed them on (a relay), so the rounding is that of
// one serial loop whatever the number of blocks.
struct Relay {
  std::atomic<int> turn{0};  // the block whose leg is next
  double dissipated = 0.0;
  double rolling_force_work = 0.0;
  double wall_work = 0.0;

  void wait_for(int block) const {
    for (int spins = 0; turn.load(std::memory_order_acquire) != block; ++spins)
      if (spins >= 64) std::this_thread::yield();  // the thread before may not be running
  }
  void hand_on(int block) { turn.store(block + 1, std::memory_order_release); }
};

template <ContactMechanisms M>
ForcePassStats force_pass_impl(Grains& g, Walls& walls, ContactStore& store,
                               const ForcePassInput& in, ForcePassWorkspace& ws) {
  using SideLoads = ForcePassWorkspace::SideLoads;
  using Tally = ForcePassWorkspace::Tally;
  const double dt = in.dt;
  const std::ptrdiff_t n_contacts = static_cast<std::ptrdiff_t>(store.size());
  const std::ptrdiff_t n_grains = static_cast<std::ptrdiff_t>(g.size());
  if (in.record) in.record->assign(store.size(), ContactLoads{});
  ContactLoads* const record = in.record ? in.record->data() : nullptr;
  // Local copies: the stores into the buffers cannot alias them, so what the law derives from
  // the parameters alone (1/k, 1/dt) stays out of the loop.
  const ContactParams pg = *in.grain_contact;
  const ContactParams pw = *in.wall_contact;
  const PairKey* const keys = store.keys.data();
  ContactHistory* const history = store.history.data();
  SideLoads* const side = ws.side.data();
  Tally* const tally = ws.tally.data();
  std::uint8_t* const state = ws.state.data();
  const std::uint32_t* const offsets = ws.offsets.data();
  const std::uint32_t* const entries = ws.entries.data();
  const std::uint32_t* const wall_contacts = ws.wall_contacts.data();
  const std::uint32_t* const wall_contacts_end = wall_contacts + ws.wall_contacts.size();
  const int threads = std::clamp(in.threads, 1, kMaxThreads);
  const Blocks blocks = cut_blocks(threads, keys, n_contacts, n_grains);
  Cursor cursors[kMaxThreads];
  for (int k = 0; k < blocks.count; ++k)
    cursors[k].reset(blocks.first_contact[k], blocks.first_contact[k + 1]);
  Relay relay;
  std::size_t active = 0, sliding = 0;

#pragma omp parallel num_threads(threads) if (threads > 1)
  {
#ifdef _OPENMP
    const int thread = omp_get_thread_num(), team = omp_get_num_threads();
#else
    const int thread = 0, team = 1;
#endif
    // Phase 1, per contact: kinematics, law, history; the loads on each side into the buffer.
    std::size_t my_active = 0, my_sliding = 0;
    const auto phase_1 = [&](std::ptrdiff_t begin, std::ptrdiff_t end) {
      for (std::ptrdiff_t c = begin; c < end; ++c) {
        const PairKey key = keys[c];
        ContactHistory& h = history[c];
        SideLoads& on_a = side[2 * c];
        SideLoads& on_b = side[2 * c + 1];
        const std::size_t i = key.a;
        const DiskMotion a = motion_of(g, i, dt);
        ContactFrame frame;
        Vec2 relative_displacement;
        const ContactParams* params = &pg;
        bool wall = false;
        DiskMotion b;
        bool apart;
        if (!key.is_wall()) {
          const std::size_t j = key.b;
          const Vec2 branch = a.centre - Vec2{g.x[j], g.y[j]};
          const double reach = a.r + g.r[j];
          apart = dot(branch, branch) >= reach * reach && !(h.u_n_prev > 0.0);
          if (!apart) {
            b = motion_of(g, j, dt);
            frame = disk_disk_frame(a, b);
            relative_displacement = a.displacement - b.displacement;
          }
        } else {
          const Wall& w = walls[key.wall_index()];
          wall = true;
          params = &pw;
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
          h = {0.0, 0.0, 0.0, kUnknown};  // apart, and already apart last step
          on_a = on_b = SideLoads{};
          tally[c] = Tally{};
          state[c] = 0;
          continue;
        }
        // A pair met for the first time already overlapping: its previous overlap from the motion.
        if (std::isnan(h.u_n_prev))
          h.u_n_prev = frame.inc.u_n + dot(relative_displacement, frame.n);

        const ContactResult result = contact_law<M>(*params, frame.inc, h, dt);
        h = result.history;
        if (record) record[c] = result.loads;
        if (frame.inc.u_n <= 0.0) {
          h.u_n_prev = kUnknown;
          on_a = on_b = SideLoads{};
          tally[c] = {result.loads.dissipated, 0.0};
          state[c] = 0;
          continue;
        }
        ++my_active;
        my_sliding += result.loads.sliding;
        double rolling_work = 0.0;
        if constexpr (M.rolling_force)
          rolling_work = rolling_force_excess_work(frame, a, b, wall, result.loads.f_r,
                                                   params->rolling_force);
        tally[c] = {result.loads.dissipated, rolling_work};
        state[c] = kClosed;
        const PairLoads loads =
            distribute_loads(frame, a.r, b.r, result.loads, params->rolling_force);
        on_a = {loads.force_a.x, loads.force_a.y, loads.moment_a};
        on_b = wall ? SideLoads{} : SideLoads{loads.force_b.x, loads.force_b.y, loads.moment_b};
      }
    };
    std::uint32_t begin, end;
    // Its own block first (a team smaller than asked leaves some blocks to the helpers)...
    if (thread < blocks.count)
      while (cursors[thread].take(true, begin, end)) phase_1(begin, end);
    // ...then the others', from their back ends.
    for (int d = 1; d < blocks.count; ++d) {
      Cursor& other = cursors[(thread + d) % blocks.count];
      while (other.take(false, begin, end)) phase_1(begin, end);
    }
#pragma omp atomic
    active += my_active;
#pragma omp atomic
    sliding += my_sliding;
#pragma omp barrier

    // Phase 2, per grain: the loads of its contacts, added in the order of the store.
    const auto gather = [&](int k) {
      for (std::ptrdiff_t i = blocks.first_grain[k]; i < blocks.first_grain[k + 1]; ++i) {
        double fx = g.fx[i], fy = g.fy[i], moment = g.moment[i];
        for (std::uint32_t e = offsets[i]; e < offsets[i + 1]; ++e) {
          const SideLoads& s = side[entries[e]];
          fx += s.fx;
          fy += s.fy;
          moment += s.moment;
        }
        g.fx[i] = fx;
        g.fy[i] = fy;
        g.moment[i] = moment;
      }
    };
    // Phase 3, the relay over the blocks in order: the energy terms and the walls' reactions
    // (nothing phase 2 touches).
    const auto relay_leg = [&](int k) {
      const std::ptrdiff_t c0 = blocks.first_contact[k], c1 = blocks.first_contact[k + 1];
      relay.wait_for(k);
      double dissipated = relay.dissipated, rolling_force_work = relay.rolling_force_work;
      for (std::ptrdiff_t c = c0; c < c1; ++c) {
        dissipated += tally[c].dissipated;
        if constexpr (M.rolling_force) rolling_force_work += tally[c].rolling_work;
      }
      double wall_work = relay.wall_work;
      for (const std::uint32_t* it = std::lower_bound(wall_contacts, wall_contacts_end,
                                                      static_cast<std::uint32_t>(c0));
           it != wall_contacts_end && *it < c1; ++it) {
        const std::uint32_t c = *it;
        if (!(state[c] & kClosed)) continue;
        const PairKey key = keys[c];
        Wall& w = walls[key.wall_index()];
        const Vec2 centre{g.x[key.a], g.y[key.a]};
        const Vec2 force_a{side[2 * c].fx, side[2 * c].fy};
        // The wall takes the opposite of what A gets, moments taken about its pivot.
        const double moment_about_pivot = cross(centre - w.pivot, force_a) + side[2 * c].moment;
        w.force = w.force - force_a;
        w.moment -= moment_about_pivot;
        // Power of the wall's prescribed motion on A, over the coming step.
        wall_work += (dot(force_a, w.velocity) + moment_about_pivot * w.omega) * dt;
      }
      relay.dissipated = dissipated;
      relay.rolling_force_work = rolling_force_work;
      relay.wall_work = wall_work;
      relay.hand_on(k);
    };
    // Block k's grains and relay leg go to thread k % team. The first block's leg runs before
    // the gathers, the others' after, so that each leg usually finds its turn come.
    if (thread == 0) relay_leg(0);
    for (int k = thread; k < blocks.count; k += team) gather(k);
    for (int k = thread; k < blocks.count; k += team)
      if (k != 0) relay_leg(k);
  }
  ForcePassStats stats;
  stats.dissipated = relay.dissipated;
  stats.rolling_force_work = relay.rolling_force_work;
  stats.wall_work = relay.wall_work;
  stats.active = active;
  stats.sliding = sliding;
  return stats;
}

}  // namespace

ForcePassStats force_pass(Grains& grains, Walls& walls, ContactStore& store,
                          const ForcePassInput& input) {
  ForcePassWorkspace local;
  ForcePassWorkspace& ws = input.workspace ? *input.workspace : local;
  if (!ws.adjacency_valid || ws.adjacency_contacts != store.size() ||
      ws.offsets.size() != grains.size() + 1)
    build_adjacency(ws, store, grains.size());
  ws.side.resize(2 * store.size());
  ws.tally.resize(store.size());
  ws.state.resize(store.size());

  const ContactMechanisms a = mechanisms_used(*input.grain_contact);
  const ContactMechanisms b = mechanisms_used(*input.wall_contact);
  const bool rolling_force = a.rolling_force || b.rolling_force;
  const bool rolling_moment = a.rolling_moment || b.rolling_moment;
  if (rolling_force && rolling_moment)
    return force_pass_impl<ContactMechanisms{true, true}>(grains, walls, store, input, ws);
  if (rolling_force)
    return force_pass_impl<ContactMechanisms{true, false}>(grains, walls, store, input, ws);
  if (rolling_moment)
    return force_pass_impl<ContactMechanisms{false, true}>(grains, walls, store, input, ws);
  return force_pass_impl<ContactMechanisms{false, false}>(grains, walls, store, input, ws);
}

}  // namespace rolldem
