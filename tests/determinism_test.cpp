// The threaded force pass gives the same bits whatever the number of threads: every per-grain
// sum and wall reaction is formed in the order of the contact store, the order of the plain
// serial scatter, and the energy terms per fixed run of contacts (checked against one written
// out here). And the step gives the same bits whatever the broad phase's skin (below).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "force_pass.h"
#include "hex_lattice.h"
#include "simulation.h"
#include "state_digest.h"

using namespace rolldem::testing_support;

using namespace rolldem;

namespace {

// The law's output of every pair, field by field (the struct has padding).
std::uint64_t record_digest(const std::vector<ContactLoads>& record) {
  Digest d;
  d.add(record.size());
  for (const ContactLoads& l : record) {
    for (double v : {l.f_n, l.f_s, l.f_r, l.f_t, l.m_r, l.k_n_tangent, l.dissipated}) d.add(v);
    d.add(l.sliding);
  }
  return d.value();
}

// `with`: what the run of `got` changed, for the message ("2 threads").
void expect_same(const Digests& reference, const Digests& got, const std::string& with) {
  ASSERT_EQ(reference.size(), got.size());
  for (std::size_t k = 0; k < reference.size(); ++k)
    EXPECT_EQ(reference[k].second, got[k].second) << reference[k].first << " differs with " << with;
}

// The compressed hex lattice of the simulation tests, larger (about 2700 contacts, so that
// every thread gets several chunks), perimeter held, shaken by random spins and velocities.
Simulation shaken_lattice(const ContactParams& p, int threads) {
  Simulation sim(5e-4);
  sim.grain_contact = sim.wall_contact = p;
  sim.threads = threads;
  HexLatticeDef def;
  def.columns = 40;
  def.rows = 24;
  def.compression = 1e-4;
  def.hold_perimeter = true;
  add_hex_lattice(sim, def);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (std::size_t i = 0; i < sim.grains.size(); ++i) {
    if (sim.grains.held[i]) continue;
    sim.grains.omega[i] = 300.0 * unit(rng);
    sim.grains.vx[i] = unit(rng);
    sim.grains.vy[i] = unit(rng);
  }
  sim.dt = 2e-7;
  return sim;
}

// Grains of mixed sizes on a jittered grid, none touching, thrown about in a box whose floor
// slides and whose right side turns, under gravity: contacts open, close and slide, grains
// reach the walls, and the skin (m) is small so that the pair list is rebuilt many times.
Simulation loose_box(int threads, double skin = 2e-4) {
  Simulation sim(skin);
  sim.threads = threads;
  const double side = 0.2022;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int row = 0; row < 20; ++row)
    for (int col = 0; col < 20; ++col) {
      const double r = 0.0049 + 0.0001 * unit(rng);
      const Vec2 centre{0.0051 + 0.0101 * col + 2e-5 * unit(rng),
                        0.0051 + 0.0101 * row + 2e-5 * unit(rng)};
      const std::size_t i =
          sim.grains.add(centre, r, mass_properties(MassModel::sphere, 2000.0, r, 1.0));
      sim.grains.vx[i] = 3.0 * unit(rng);
      sim.grains.vy[i] = 3.0 * unit(rng);
      sim.grains.omega[i] = 200.0 * unit(rng);
    }
  const auto wall = [&](Vec2 p0, Vec2 p1) {
    Wall w;
    w.p0 = p0;
    w.p1 = p1;
    w.pivot = p0;
    sim.walls.push_back(w);
    return sim.walls.size() - 1;
  };
  sim.walls[wall({0.0, 0.0}, {side, 0.0})].velocity = {0.1, 0.0};  // sliding floor
  sim.walls[wall({side, 0.0}, {side, side})].omega = 0.5;           // turning about its foot
  wall({side, side}, {0.0, side});
  wall({0.0, side}, {0.0, 0.0});
  sim.body_force.magnitude = 9.81;
  sim.dt = 1e-7;
  return sim;
}

// The serial force pass: one loop over the store, each contact's loads scattered onto its grains
// and wall at once (the law with mechanisms M). The energy terms of each batch of
// ForcePassWorkspace::kEnergyBatch contacts are added by energy_batch_sum, the batch sums over
// each run of ForcePassWorkspace::kEnergyRun contacts from zero, and the runs' sums in order.
template <ContactMechanisms M>
ForcePassStats serial_scatter(Grains& g, Walls& walls, ContactStore& store, const ContactParams& p,
                              double dt) {
  const double unknown = std::numeric_limits<double>::quiet_NaN();
  ForcePassStats stats;
  ForcePassStats run;  // the energy terms of the present run
  constexpr std::size_t kEnergyBatch = ForcePassWorkspace::kEnergyBatch;
  double batch_dissipated[kEnergyBatch] = {}, batch_rolling_work[kEnergyBatch] = {};
  std::vector<ContactHistory> history = store.history.records();  // written back at the end
  const auto end_batch = [&] {
    run.dissipated += energy_batch_sum(batch_dissipated);
    run.rolling_force_work += energy_batch_sum(batch_rolling_work);
    std::fill(std::begin(batch_dissipated), std::end(batch_dissipated), 0.0);
    std::fill(std::begin(batch_rolling_work), std::end(batch_rolling_work), 0.0);
  };
  const auto end_run = [&] {
    end_batch();
    stats.dissipated += run.dissipated;
    stats.rolling_force_work += run.rolling_force_work;
    run = {};
  };
  const auto motion = [&](std::size_t i) {
    return DiskMotion{{g.x[i], g.y[i]}, {g.vx[i] * dt, g.vy[i] * dt}, g.omega[i] * dt, g.r[i]};
  };
  for (std::size_t c = 0; c < store.size(); ++c) {
    if (c > 0 && c % ForcePassWorkspace::kEnergyRun == 0)
      end_run();
    else if (c > 0 && c % kEnergyBatch == 0)
      end_batch();
    const PairKey key = store.keys[c];
    ContactHistory& h = history[c];
    const DiskMotion a = motion(key.a);
    ContactFrame frame;
    Vec2 relative;
    DiskMotion b;
    Wall* wall = nullptr;
    if (!key.is_wall()) {
      const Vec2 branch = a.centre - Vec2{g.x[key.b], g.y[key.b]};
      const double reach = a.r + g.r[key.b];
      if (dot(branch, branch) >= reach * reach && !(h.u_n_prev > 0.0)) {
        h = {0.0, 0.0, 0.0, unknown};
        continue;
      }
      b = motion(key.b);
      frame = disk_disk_frame(a, b);
      relative = a.displacement - b.displacement;
    } else {
      wall = &walls[key.wall_index()];
      const WallPoint wp = closest_point(*wall, a.centre);
      if (wp.distance >= a.r && !(h.u_n_prev > 0.0)) {
        h = {0.0, 0.0, 0.0, unknown};
        continue;
      }
      const WallMotion wm{wp.normal, wp.point, wall_point_displacement(*wall, a.centre, dt),
                          wall->omega * dt};
      frame = disk_wall_frame(a, wm);
      relative = a.displacement - wm.point_displacement;
      b.r = a.r;
    }
    if (std::isnan(h.u_n_prev)) h.u_n_prev = frame.inc.u_n + dot(relative, frame.n);
    const ContactResult result = contact_law<M>(p, frame.inc, h, dt);
    h = result.history;
    batch_dissipated[c % kEnergyBatch] = result.loads.dissipated;
    if (frame.inc.u_n <= 0.0) {
      h.u_n_prev = unknown;
      continue;
    }
    ++stats.active;
    stats.sliding += result.loads.sliding;
    if constexpr (M.rolling_force)
      batch_rolling_work[c % kEnergyBatch] = rolling_force_excess_work(
          frame, a, b, wall != nullptr, result.loads.f_r, p.rolling_force);
    const PairLoads loads = distribute_loads(frame, a.r, b.r, result.loads, p.rolling_force);
    g.fx[key.a] += loads.force_a.x;
    g.fy[key.a] += loads.force_a.y;
    g.moment[key.a] += loads.moment_a;
    if (!wall) {
      g.fx[key.b] += loads.force_b.x;
      g.fy[key.b] += loads.force_b.y;
      g.moment[key.b] += loads.moment_b;
    } else {
      const double about_pivot = cross(a.centre - wall->pivot, loads.force_a) + loads.moment_a;
      wall->force = wall->force - loads.force_a;
      wall->moment -= about_pivot;
      stats.wall_work += (dot(loads.force_a, wall->velocity) + about_pivot * wall->omega) * dt;
    }
  }
  end_run();
  store.history.assign(history);
  return stats;
}

// The layout's shared grains (touched by contacts of two blocks or more) and the contributions
// deferred to them, against every contact marked: the layout marks only those near the cuts.
void expect_shared_grains_as_marked_by_every_contact(const ForcePassWorkspace& ws,
                                                     const ContactStore& store,
                                                     std::size_t n_grains) {
  const int blocks = static_cast<int>(ws.block_first.size()) - 1;
  std::vector<std::set<int>> touched_by(n_grains);
  int k = 0;
  for (std::size_t c = 0; c < store.size(); ++c) {
    while (c >= ws.block_first[k + 1]) ++k;
    touched_by[store.keys[c].a].insert(k);
    if (!store.keys[c].is_wall()) touched_by[store.keys[c].b].insert(k);
  }
  std::vector<std::uint32_t> shared, deferred;
  for (std::size_t i = 0; i < n_grains; ++i)
    if (touched_by[i].size() > 1) shared.push_back(static_cast<std::uint32_t>(i));
  for (std::size_t c = 0; c < store.size(); ++c) {
    const PairKey key = store.keys[c];
    if (touched_by[key.a].size() > 1) deferred.push_back(static_cast<std::uint32_t>(2 * c));
    if (!key.is_wall() && touched_by[key.b].size() > 1)
      deferred.push_back(static_cast<std::uint32_t>(2 * c + 1));
  }
  EXPECT_EQ(ws.shared_grains, shared) << blocks << " blocks";
  EXPECT_EQ(ws.deferred, deferred) << blocks << " blocks";
}

// The force pass on every build of its SIMD fast path this CPU runs and none (scalar), on 1 to
// 64 threads (0 counts as 1; 64 leaves each block one run of contacts or none), each run against
// the serial scatter bit for bit: the grains' loads, the histories, the walls' reactions, the
// energy terms and the counts; with the workspace's first guess that a batch may slide, and with
// the guess that none does (the kernel without its sliding branches), with the grains' records
// and without. Returns the serial scatter's stats.
ForcePassStats expect_pass_equals_serial_scatter(const Grains& grains, const Walls& walls,
                                                 const ContactStore& initial,
                                                 const ContactParams& p) {
  const double dt = 2e-7;
  Grains g_ref = grains;
  Walls w_ref = walls;
  ContactStore s_ref = initial;
  g_ref.clear_loads();
  const ForcePassStats want =
      p.rolling_eccentricity == 0.0
          ? serial_scatter<ContactMechanisms{false, false}>(g_ref, w_ref, s_ref, p, dt)
          : serial_scatter<ContactMechanisms{true, true}>(g_ref, w_ref, s_ref, p, dt);
  EXPECT_GT(s_ref.size(), 4 * ForcePassWorkspace::kEnergyRun) << "several energy runs";
  for (SimdLevel level :
       {SimdLevel::scalar, SimdLevel::baseline, SimdLevel::avx2, SimdLevel::avx512}) {
    if (!simd_level_supported(level)) continue;
    SCOPED_TRACE(simd_level_name(level));
    // Each thread count cut evenly, and (uneven) by a ThreadBalance's shares of 1, 2, 3, ...
    for (auto [threads, uneven] : {std::pair{0, false}, {1, false}, {2, false}, {2, true},
                                   {3, false}, {3, true}, {4, false}, {64, false}, {64, true}}) {
      for (const bool guess_sliding : {true, false}) {
        SCOPED_TRACE(uneven ? "uneven cuts" : "even cuts");
        SCOPED_TRACE(guess_sliding ? "batches may slide" : "guessed not to slide");
        Grains g = grains;
        Walls w = walls;
        ContactStore s = initial;
        // The pass clears the loads itself on odd thread counts and uneven cuts: from NaN, so
        // that a grain it misses shows.
        const bool pass_clears = threads % 2 == 1 || uneven;
        g.clear_loads();
        if (pass_clears) {
          std::fill(g.fx.begin(), g.fx.end(), std::numeric_limits<double>::quiet_NaN());
          std::fill(g.fy.begin(), g.fy.end(), std::numeric_limits<double>::quiet_NaN());
          std::fill(g.moment.begin(), g.moment.end(), std::numeric_limits<double>::quiet_NaN());
        }
        ForcePassWorkspace workspace;
        if (!guess_sliding)
          workspace.sliding_guess.assign(
              (s.size() + ForcePassWorkspace::kEnergyBatch - 1) / ForcePassWorkspace::kEnergyBatch,
              0);
        ThreadBalance balance(threads);
        std::vector<double> shares;
        for (int k = 0; k < balance.threads(); ++k) shares.push_back(k + 1.0);
        if (uneven) balance.set_shares(shares);
        ForcePassInput in{&p, &p, dt};
        in.threads = threads;
        in.workspace = &workspace;
        in.simd = level;
        in.balance = &balance;
        in.clear_loads = pass_clears;
        const ForcePassStats got = force_pass(g, w, s, in);
        if (uneven && threads < 64) {  // 64 blocks: most of them empty, either way
          EXPECT_LT(workspace.block_first[1] - workspace.block_first[0],
                    workspace.block_first[threads] - workspace.block_first[threads - 1])
              << "the first block smaller than the last";
        }
        if (threads > 1) {
          EXPECT_GT(workspace.shared_grains.size(), 0u) << "grains on both sides of a block cut";
          expect_shared_grains_as_marked_by_every_contact(workspace, s, g.size());
        }
        int mismatches = 0;
        for (std::size_t i = 0; i < g.size(); ++i)
          mismatches += bits(g.fx[i]) != bits(g_ref.fx[i]) || bits(g.fy[i]) != bits(g_ref.fy[i]) ||
                        bits(g.moment[i]) != bits(g_ref.moment[i]);
        for (std::size_t c = 0; c < s.size(); ++c) {
          const ContactHistory h = s.history.get(c), r = s_ref.history.get(c);
          mismatches += bits(h.f_s) != bits(r.f_s) || bits(h.f_r) != bits(r.f_r) ||
                        bits(h.m_s) != bits(r.m_s) || bits(h.u_n_prev) != bits(r.u_n_prev);
        }
        for (std::size_t k = 0; k < w.size(); ++k)
          mismatches += bits(w[k].force.x) != bits(w_ref[k].force.x) ||
                        bits(w[k].force.y) != bits(w_ref[k].force.y) ||
                        bits(w[k].moment) != bits(w_ref[k].moment);
        EXPECT_EQ(mismatches, 0)
            << "grains, histories or walls differ on " << threads << " threads";
        EXPECT_EQ(bits(got.dissipated), bits(want.dissipated)) << threads << " threads";
        EXPECT_EQ(bits(got.rolling_force_work), bits(want.rolling_force_work))
            << threads << " threads";
        EXPECT_EQ(bits(got.wall_work), bits(want.wall_work)) << threads << " threads";
        EXPECT_EQ(got.active, want.active);
        EXPECT_EQ(got.sliding, want.sliding);
      }
    }
  }
  return want;
}

}  // namespace

TEST(Determinism, ThreadedPassEqualsTheSerialScatterBitForBit) {
  // A jittered packing of unequal grains on a floor that slides, every pair within reach a
  // candidate (some new, some closed, some open), one pass on 1 to 64 threads.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Grains grains;
  for (int col = 0; col < 30; ++col)
    for (int row = 0; row < 30; ++row) {
      const double r = 0.005 * (1.0 + 2e-3 * unit(rng));
      const std::size_t i = grains.add(
          {0.005 + 0.00999 * col + 3e-6 * unit(rng), 0.005 + 0.00999 * row + 3e-6 * unit(rng)},
          r, mass_properties(MassModel::sphere, 2000.0, r, 1.0));
      grains.vx[i] = 0.05 * unit(rng);
      grains.vy[i] = 0.05 * unit(rng);
      grains.omega[i] = 20.0 * unit(rng);
    }
  Walls walls(1);
  walls[0].p0 = {-0.01, 0.0};
  walls[0].p1 = {0.31, 0.0};
  walls[0].velocity = {0.02, 0.0};
  PairList keys;
  for (std::uint32_t i = 0; i < grains.size(); ++i) {
    for (std::uint32_t j = i + 1; j < grains.size(); ++j) {
      const double dx = grains.x[i] - grains.x[j], dy = grains.y[i] - grains.y[j];
      const double reach = grains.r[i] + grains.r[j] + 1e-4;
      if (dx * dx + dy * dy < reach * reach) keys.push_back({i, j});
    }
    if (grains.y[i] < grains.r[i] + 1e-4) keys.push_back({i, PairKey::wall_bit});
  }
  ContactStore initial;
  initial.adopt(keys);
  // Half the pairs with a history (springs up to beyond their caps), as after some steps; the
  // others new (previous overlap unknown).
  for (std::size_t c = 0; c < initial.size(); c += 2)
    initial.history.set(
        c, {2000.0 * unit(rng), 50.0 * unit(rng), 0.2 * unit(rng), 1e-5 * unit(rng)});
  // Table I (paper mode); the torque mode with the linear law; and without the rolling
  // mechanisms, compiled out (in the pass as in the serial scatter).
  ContactParams torque_linear;
  torque_linear.rolling_force = RollingForceMode::torque;
  torque_linear.normal_law = NormalLaw::linear;
  ContactParams no_rolling;
  no_rolling.mu_r = 0.0;
  no_rolling.rolling_eccentricity = 0.0;
  for (const ContactParams& p : {ContactParams{}, torque_linear, no_rolling}) {
    SCOPED_TRACE(p.rolling_eccentricity == 0.0                   ? "no rolling"
                 : p.rolling_force == RollingForceMode::torque ? "torque, linear"
                                                               : "Table I");
    const ForcePassStats want = expect_pass_equals_serial_scatter(grains, walls, initial, p);
    EXPECT_GT(want.active, 1000u);
    EXPECT_LT(want.active, initial.size()) << "some candidate pairs should be open";
    EXPECT_GT(want.sliding, 0u);
    EXPECT_NE(want.wall_work, 0.0) << "the sliding floor carries grains";
  }
}

TEST(Determinism, DenseLatticePassEqualsTheSerialScatterBitForBit) {
  // The dense panel's case: a compressed hexagonal lattice, every candidate pair closed and met
  // before, so that whole batches take the fast lanes and the scatter's loop without tests.
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double r = 0.005, spacing = 2.0 * r * (1.0 - 1e-4);
  Grains grains;
  for (int row = 0; row < 40; ++row)
    for (int col = 0; col < 40; ++col) {
      const std::size_t i =
          grains.add({spacing * (col + 0.5 * (row % 2)), spacing * 0.5 * std::sqrt(3.0) * row}, r,
                     mass_properties(MassModel::sphere, 2000.0, r, 1.0));
      grains.vx[i] = 0.01 * unit(rng);
      grains.vy[i] = 0.01 * unit(rng);
      grains.omega[i] = 5.0 * unit(rng);
    }
  PairList keys;
  for (std::uint32_t i = 0; i < grains.size(); ++i)
    for (std::uint32_t j = i + 1; j < grains.size(); ++j) {
      const double dx = grains.x[i] - grains.x[j], dy = grains.y[i] - grains.y[j];
      if (dx * dx + dy * dy < 4.0 * r * r) keys.push_back({i, j});
    }
  ContactStore initial;
  initial.adopt(keys);
  for (std::size_t c = 0; c < initial.size(); ++c)
    initial.history.set(c, {20.0 * unit(rng), 2.0 * unit(rng), 1e-3 * unit(rng), 2.0 * r * 1e-4});
  // Every lane fast, checked batch by batch through the kernel itself.
  ContactParams p;
  const double dt = 2e-7;
  if (simd_level_supported(SimdLevel::avx2)) {
    ContactStore probe = initial;
    ContactBatch lanes;
    const ContactKernel kernel(p, mechanisms_used(p), dt, SimdLevel::avx2);
    for (std::size_t c = 0; c < probe.size(); c += ContactBatch::kLanes) {
      const std::size_t n = std::min(ContactBatch::kLanes, probe.size() - c);
      kernel(batch_input(probe, c, grains), n, lanes);
      for (std::size_t l = 0; l < n; ++l)
        ASSERT_EQ(lanes.status[l], ContactBatch::fast) << "contact " << c + l;
    }
  }
  ContactParams no_rolling;
  no_rolling.mu_r = 0.0;
  no_rolling.rolling_eccentricity = 0.0;
  for (const ContactParams& params : {p, no_rolling}) {
    SCOPED_TRACE(params.rolling_eccentricity == 0.0 ? "no rolling" : "Table I");
    const ForcePassStats want = expect_pass_equals_serial_scatter(grains, {}, initial, params);
    EXPECT_EQ(want.active, initial.size()) << "every pair closed";
  }
}

TEST(Determinism, ShakenLatticeSameBitsOnOneTwoAndThreeThreads) {
  ContactParams all;  // Table I: sliding, rolling force and rolling moment
  ContactParams plain = all;
  plain.mu_r = 0.0;
  plain.rolling_eccentricity = 0.0;  // compiled without the rolling mechanisms
  for (const ContactParams& p : {all, plain}) {
    Digests reference;
    for (int threads : {1, 2, 3}) {
      Simulation sim = shaken_lattice(p, threads);
      std::size_t sliding = 0, most_active = 0, least_active = ~std::size_t{0};
      for (int s = 0; s < 250; ++s) {
        sim.step();
        sliding += sim.last_step().sliding_contacts;
        most_active = std::max(most_active, sim.last_step().active_contacts);
        least_active = std::min(least_active, sim.last_step().active_contacts);
      }
      ASSERT_GT(most_active, 2000u);
      ASSERT_GT(sliding, 0u) << "the shaking should make some contacts slide";
      ASSERT_LT(least_active, most_active) << "the shaking should open some contacts";
      const Digests got = digests(sim);
      if (threads == 1)
        reference = got;
      else
        expect_same(reference, got, std::to_string(threads) + " threads");
    }
  }
}

TEST(Determinism, LooseBoxWithWallsSameBitsOnOneTwoAndThreeThreads) {
  Digests reference;
  std::vector<ContactLoads> reference_record;
  for (int threads : {1, 2, 3}) {
    Simulation sim = loose_box(threads);
    int rebuilds = 0, wall_loaded = 0;
    std::size_t most_active = 0;
    for (int s = 0; s < 1500; ++s) {
      sim.step();
      rebuilds += sim.last_step().pairs_rebuilt;
      most_active = std::max(most_active, sim.last_step().active_contacts);
      for (const Wall& w : sim.walls) wall_loaded += w.force.x != 0.0 || w.force.y != 0.0;
    }
    std::vector<ContactLoads> record;
    sim.step(&record);
    ASSERT_GT(rebuilds, 10) << "the pair list should be rebuilt as the grains move";
    ASSERT_GT(most_active, 10u);
    ASSERT_GT(wall_loaded, 100) << "grains should press on the walls";
    const Digests got = digests(sim);
    if (threads == 1) {
      reference = got;
      reference_record = record;
      continue;
    }
    expect_same(reference, got, std::to_string(threads) + " threads");
    ASSERT_EQ(record.size(), reference_record.size());
    EXPECT_EQ(record_digest(record), record_digest(reference_record))
        << "recorded loads differ with " << threads << " threads";
  }
}

// The broad phase's skin sets only which apart pairs are candidates, and when boxes are
// re-inserted: every touching pair is a candidate at any skin, an apart pair's history is reset
// and its loads are zeros that change no sum. So the grains, walls and touching contacts keep
// their bits from a skin of 1% of a radius (a rebuild every ~20 steps) to 40% (one a run). The
// energy sums are not compared: each run of contacts is summed from zero, and the apart pairs
// shift which contacts share a run, which may change their last bits. (The scenes' --skin says
// "results are identical for any skin"; a future sweep of several steps over the grains would
// rest on it: it could defer re-insertions as long as every touching pair stays a candidate.)
TEST(Determinism, EverySkinGivesTheSameBits) {
  const auto physical = [](const Simulation& sim) {
    Digests kept;
    for (const auto& part : digests(sim))
      if (part.first != "pair keys" && part.first != "contact histories" &&
          part.first != "clock and broad-phase count" && part.first != "energy ledger and counts")
        kept.push_back(part);
    // The touching contacts' histories, by pair: a pair apart holds {0, 0, 0, unknown}.
    Digest touching;
    std::size_t closed = 0;
    const ContactStore& store = sim.contacts();
    for (std::size_t c = 0; c < store.size(); ++c) {
      const ContactHistory h = store.history.get(c);
      if (std::isnan(h.u_n_prev)) continue;
      ++closed;
      touching.add(store.keys[c].packed());
      for (double v : {h.f_s, h.f_r, h.m_s, h.u_n_prev}) touching.add(v);
    }
    kept.emplace_back("touching contacts", touching.value());
    return std::make_pair(kept, closed);
  };
  Digests reference;
  std::vector<int> rebuilds;
  std::vector<std::size_t> candidates;
  for (double skin : {2e-4, 5e-5, 2e-3}) {  // m; the grains' radius is 4.8-5.0 mm
    SCOPED_TRACE(skin);
    Simulation sim = loose_box(1, skin);
    int rebuilt = 0;
    std::size_t most_active = 0;
    for (int s = 0; s < 1500; ++s) {
      sim.step();
      rebuilt += sim.last_step().pairs_rebuilt;
      most_active = std::max(most_active, sim.last_step().active_contacts);
    }
    rebuilds.push_back(rebuilt);
    candidates.push_back(sim.contacts().size());
    const auto [got, closed] = physical(sim);
    ASSERT_GT(most_active, 10u);
    ASSERT_GT(closed, 0u);
    if (reference.empty())
      reference = got;
    else
      expect_same(reference, got, "a skin of " + std::to_string(skin) + " m");
  }
  // The skins must make the broad phase differ: more rebuilds with the small skin, more
  // candidates with the large one.
  EXPECT_GT(rebuilds[1], rebuilds[0]);
  EXPECT_GT(rebuilds[0], rebuilds[2]);
  EXPECT_GT(candidates[2], candidates[0]);
}

// The whole step on each build this CPU runs against the scalar path, on 1 and 2 threads: the
// leapfrog, the box test and the kernel read and write the grains' records (grain_records.h)
// each in its own way (eight transposed at a time, one by one, by index). The loose box rebuilds
// its pairs many times; halfway, every grain is moved by hand between two steps, through the
// record fields, as a scene's setup does.
TEST(Determinism, EveryBuildGivesTheScalarPathsBits) {
  Digests reference;
  for (SimdLevel level :
       {SimdLevel::scalar, SimdLevel::baseline, SimdLevel::avx2, SimdLevel::avx512}) {
    if (!simd_level_supported(level)) continue;
    SCOPED_TRACE(simd_level_name(level));
    for (int threads : {1, 2}) {
      Simulation sim = loose_box(threads);
      sim.simd = level;
      int rebuilds = 0;
      for (int s = 0; s < 1000; ++s) {
        if (s == 500)
          for (std::size_t i = 0; i < sim.grains.size(); ++i) sim.grains.x[i] += 1e-5;
        sim.step();
        rebuilds += sim.last_step().pairs_rebuilt;
      }
      ASSERT_GT(rebuilds, 10);
      const Digests got = digests(sim);
      if (reference.empty())
        reference = got;
      else
        expect_same(reference, got, std::to_string(threads) + " threads");
    }
  }
}
