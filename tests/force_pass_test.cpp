// The force pass: frame -> law -> loads on both bodies, accumulated per grain and per wall.
// Order independence (HOOMD's swapped-order test), Newton's third law in the torque mode, the
// paper mode's momentum defect 2 F_r x, and the walls' reactions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "force_pass.h"
#include "simulation.h"

using namespace rolldem;

namespace {

struct GrainSpec {
  Vec2 c, v;
  double omega = 0.0, r = 0.0;
};

// A jittered hexagonal cluster of grains of radii 5 mm +- 0.1%, spaced 10 mm: about half the
// neighbour contacts are closed (overlaps up to ~1e-5 m), with random velocities and spins.
std::vector<GrainSpec> random_cluster(std::uint64_t seed, int columns, int rows, Vec2 origin) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<GrainSpec> out;
  const double spacing = 0.01;
  for (int i = 0; i < columns; ++i)
    for (int j = 0; j < rows; ++j) {
      GrainSpec s;
      s.r = 0.005 * (1.0 + 1e-3 * unit(rng));
      s.c = origin + Vec2{i * spacing * std::sqrt(3.0) / 2, (j + 0.5 * (i % 2)) * spacing} +
            Vec2{2e-6 * unit(rng), 2e-6 * unit(rng)};
      s.v = {0.02 * unit(rng), 0.02 * unit(rng)};
      s.omega = 5.0 * unit(rng);
      out.push_back(s);
    }
  return out;
}

ContactParams params(RollingForceMode mode) {
  ContactParams p;  // Table I: exponential law, all mechanisms
  p.rolling_force = mode;
  p.mu_r = 0.2;     // larger rolling forces make the defects easy to see
  return p;
}

// Fills `sim` (built in place: a Simulation holds a Box2D tree and must not be copied).
void build_sim(Simulation& sim, const std::vector<GrainSpec>& specs,
               const std::vector<std::size_t>& order, RollingForceMode mode, double dt) {
  sim.grain_contact = sim.wall_contact = params(mode);
  for (std::size_t k : order) {
    const GrainSpec& s = specs[k];
    const std::size_t i = sim.grains.add(s.c, s.r, mass_properties(MassModel::sphere, 2000.0, s.r, 1.0));
    sim.grains.vx[i] = s.v.x;
    sim.grains.vy[i] = s.v.y;
    sim.grains.omega[i] = s.omega;
  }
  sim.dt = dt;
}

double sum_abs_forces(const Grains& g) {
  double s = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i) s += std::abs(g.fx[i]) + std::abs(g.fy[i]);
  return s;
}

}  // namespace

TEST(ForcePass, SwappedOrderInMemoryGivesTheSameForces) {
  const std::vector<GrainSpec> specs = random_cluster(1, 6, 6, {0.0, 0.0});
  const std::size_t n = specs.size();
  std::vector<std::size_t> forward(n), backward(n);
  for (std::size_t k = 0; k < n; ++k) forward[k] = k, backward[k] = n - 1 - k;
  for (RollingForceMode mode : {RollingForceMode::paper, RollingForceMode::torque}) {
    // A stable step (Table I's moment dashpot needs ~1e-8 s here): beyond it the dashpot
    // chatters and amplifies round-off, which would hide a real asymmetry.
    Simulation probe(1e-4);
    build_sim(probe, specs, forward, mode, 1e-12);
    probe.step();
    const double dt = 0.5 * probe.stability().dt_critical;
    ASSERT_GT(dt, 0.0);
    Simulation a(1e-4), b(1e-4);
    build_sim(a, specs, forward, mode, dt);
    build_sim(b, specs, backward, mode, dt);
    for (Simulation* s : {&a, &b}) {  // low friction: caps bind within the run
      s->grain_contact.mu_s = s->wall_contact.mu_s = 0.01;
      s->grain_contact.mu_r = s->wall_contact.mu_r = 0.005;
    }
    // A floor both see: grain-wall pairs as well.
    Wall floor;
    floor.p0 = {-1.0, -0.0049};
    floor.p1 = {1.0, -0.0049};
    floor.velocity = {0.01, 0.0};
    a.walls.push_back(floor);
    b.walls.push_back(floor);
    std::size_t active = 0, sliding = 0;
    for (int step = 0; step < 100; ++step) {
      a.step();
      b.step();
      active += a.last_step().active_contacts;
      sliding += a.last_step().sliding_contacts;
      EXPECT_EQ(a.last_step().active_contacts, b.last_step().active_contacts);
      EXPECT_EQ(a.last_step().sliding_contacts, b.last_step().sliding_contacts);
      const double scale = 1e-12 * sum_abs_forces(a.grains) / n;
      for (std::size_t k = 0; k < n; ++k) {
        const std::size_t j = n - 1 - k;  // the same grain in b
        ASSERT_NEAR(a.grains.fx[k], b.grains.fx[j], scale) << "step " << step << " grain " << k;
        ASSERT_NEAR(a.grains.fy[k], b.grains.fy[j], scale) << "step " << step << " grain " << k;
        ASSERT_NEAR(a.grains.moment[k], b.grains.moment[j], scale * 0.01) << "step " << step << " grain " << k;
        ASSERT_NEAR(a.grains.x[k], b.grains.x[j], 1e-15);
        ASSERT_NEAR(a.grains.omega[k], b.grains.omega[j], 1e-9 * std::abs(a.grains.omega[k]) + 1e-12);
      }
      ASSERT_NEAR(a.walls[0].force.x, b.walls[0].force.x, scale * n);
      ASSERT_NEAR(a.walls[0].force.y, b.walls[0].force.y, scale * n);
    }
    EXPECT_GT(active, 100u * 30u) << "the cluster must have many closed contacts";
    EXPECT_GT(sliding, 0u);
  }
}

namespace {

struct PassSnapshot {
  Grains before;                     // positions and velocities the force pass saw
  std::vector<ContactLoads> record;  // per candidate pair, in the store's order
  PairList keys;
};

// Runs `warmup` steps (to build histories), then one more step recording its loads.
PassSnapshot run_and_record(Simulation& sim, int warmup) {
  sim.run(warmup);
  PassSnapshot s;
  s.before = sim.grains;
  sim.step(&s.record);
  s.keys = sim.contacts().keys;
  return s;
}

// A random cluster in natural memory order, run 20 steps, then one recorded step.
PassSnapshot cluster_in_mode(Simulation& sim, int seed, Vec2 drift, RollingForceMode mode) {
  const std::vector<GrainSpec> specs = random_cluster(seed, 5, 5, drift);
  std::vector<std::size_t> order(specs.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  build_sim(sim, specs, order, mode, 1e-7);
  return run_and_record(sim, 20);
}

}  // namespace

TEST(ForcePass, TorqueModeMomentumBalance) {
  // Linear momentum exactly. Angular momentum: eq. 36 puts F_T at lever r_A on A and r_B on B
  // (MODEL.md), which sum to d + u_N, so each contact's torques exceed the couple of its sliding
  // force by u_N F_s; nothing else may break the balance.
  Simulation sim(1e-4);
  const PassSnapshot s = cluster_in_mode(sim, 2, {0.3, -0.2}, RollingForceMode::torque);
  const Grains& g = sim.grains;
  double fx = 0, fy = 0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    fx += g.fx[i];
    fy += g.fy[i];
  }
  const double scale = sum_abs_forces(g);
  ASSERT_GT(scale, 0.0);
  EXPECT_NEAR(fx, 0.0, 1e-13 * scale) << "net force";
  EXPECT_NEAR(fy, 0.0, 1e-13 * scale) << "net force";
  double torque = 0, torque_scale = 0, expected = 0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const Vec2 c{s.before.x[i], s.before.y[i]};
    torque += cross(c, {g.fx[i], g.fy[i]}) + g.moment[i];
    torque_scale += norm(c) * (std::abs(g.fx[i]) + std::abs(g.fy[i])) + std::abs(g.moment[i]);
  }
  for (std::size_t c = 0; c < s.keys.size(); ++c) {
    const PairKey k = s.keys[c];
    const double d = std::hypot(s.before.x[k.a] - s.before.x[k.b], s.before.y[k.a] - s.before.y[k.b]);
    const double u_n = s.before.r[k.a] + s.before.r[k.b] - d;
    if (u_n > 0.0) expected += u_n * s.record[c].f_s;
  }
  EXPECT_NE(expected, 0.0);
  EXPECT_NEAR(torque, expected, 1e-12 * torque_scale);
}

TEST(ForcePass, PaperModeMomentumDefectIsTwiceTheRollingForce) {
  Simulation sim(1e-4);
  const PassSnapshot s = cluster_in_mode(sim, 3, {0.0, 0.0}, RollingForceMode::paper);
  const Grains& g = sim.grains;
  Vec2 net, defect;
  int rolling = 0;
  for (std::size_t i = 0; i < g.size(); ++i) net = net + Vec2{g.fx[i], g.fy[i]};
  for (std::size_t c = 0; c < s.keys.size(); ++c) {
    const PairKey k = s.keys[c];
    const Vec2 branch{s.before.x[k.a] - s.before.x[k.b], s.before.y[k.a] - s.before.y[k.b]};
    const Vec2 x = contact_tangent((1.0 / norm(branch)) * branch);  // A = k.a's frame
    defect = defect + (2.0 * s.record[c].f_r) * x;
    rolling += s.record[c].f_r != 0.0;
  }
  ASSERT_GT(rolling, 10);
  const double scale = 1e-13 * sum_abs_forces(g);
  EXPECT_GT(norm(defect), 1e3 * scale) << "the defect must be measurable here";
  EXPECT_NEAR(net.x, defect.x, scale);
  EXPECT_NEAR(net.y, defect.y, scale);
}

TEST(ForcePass, WallsReceiveTheReaction) {
  for (RollingForceMode mode : {RollingForceMode::paper, RollingForceMode::torque}) {
    Simulation sim(1e-4);
    sim.grain_contact = sim.wall_contact = params(mode);
    // A tilted floor turning slowly about a pivot and sliding, grains spread along it (apart
    // from each other), each rolling, sliding and pressed in.
    Wall w;
    const Vec2 along{std::cos(0.3), std::sin(0.3)}, normal = perp(along);
    w.p0 = Vec2{0.1, 0.2} - 0.2 * along;
    w.p1 = Vec2{0.1, 0.2} + 0.2 * along;
    w.pivot = {0.05, 0.15};
    w.velocity = {0.003, -0.001};
    w.omega = 0.2;
    sim.walls.push_back(w);
    std::mt19937_64 rng(4);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (int k = 0; k < 8; ++k) {
      const double r = 0.005 * (1.0 + 0.2 * unit(rng));
      const Vec2 c = w.p0 + (0.04 + 0.04 * k) * along + (r - 3e-6 * (1.5 + unit(rng))) * normal;
      const std::size_t i = sim.grains.add(c, r, mass_properties(MassModel::sphere, 2000.0, r, 1.0));
      sim.grains.vx[i] = 0.01 * unit(rng);
      sim.grains.vy[i] = 0.01 * unit(rng);
      sim.grains.omega[i] = 3.0 * unit(rng);
      sim.grains.held[i] = hold_all;  // keep them pressed in
    }
    sim.dt = 1e-7;
    for (int step = 0; step < 30; ++step) {
      // The state the force pass sees (the wall is advanced after the pass).
      const Grains before = sim.grains;
      const Vec2 pivot = sim.walls[0].pivot;
      sim.step();
      const Grains& g = sim.grains;
      Vec2 on_grains;
      double moment_on_grains = 0.0, scale = 0.0;
      for (std::size_t i = 0; i < g.size(); ++i) {
        const Vec2 f{g.fx[i], g.fy[i]};
        on_grains = on_grains + f;
        moment_on_grains += cross(Vec2{before.x[i], before.y[i]} - pivot, f) + g.moment[i];
        scale += norm(f);
      }
      ASSERT_EQ(sim.last_step().active_contacts, 8u) << "step " << step;
      EXPECT_NEAR(sim.walls[0].force.x, -on_grains.x, 1e-13 * scale);
      EXPECT_NEAR(sim.walls[0].force.y, -on_grains.y, 1e-13 * scale);
      EXPECT_NEAR(sim.walls[0].moment, -moment_on_grains, 1e-13 * scale * 0.3);
    }
  }
}

TEST(ForcePass, AgainstAWallTheModesGiveTheSameMomentAndDifferByFrX) {
  // MODEL.md section 4 says the modes coincide for A against a wall. docs/design.md decides
  // otherwise: in `torque` mode F_r is a pure rolling-resistance torque, so A's force lacks the
  // F_r x that `paper` mode applies. This pins the documented reading.
  auto one_step = [](Simulation& sim, RollingForceMode mode, std::vector<ContactLoads>& record) {
    sim.grain_contact = sim.wall_contact = params(mode);
    Wall w;
    w.p0 = {-1.0, 0.0};
    w.p1 = {1.0, 0.0};
    sim.walls.push_back(w);
    sim.grains.add({0.0, 0.005 - 2e-6}, 0.005, mass_properties(MassModel::sphere, 2000.0, 0.005, 1.0));
    sim.grains.vx[0] = 0.01;
    sim.grains.omega[0] = -1.0;  // rolling backwards relative to its slide
    sim.dt = 1e-7;
    sim.step(&record);
  };
  std::vector<ContactLoads> rp, rt;
  Simulation paper(1e-4), torque(1e-4);
  one_step(paper, RollingForceMode::paper, rp);
  one_step(torque, RollingForceMode::torque, rt);
  ASSERT_EQ(rp.size(), 1u);
  ASSERT_NE(rp[0].f_r, 0.0);
  EXPECT_DOUBLE_EQ(rp[0].f_r, rt[0].f_r);
  EXPECT_DOUBLE_EQ(paper.grains.moment[0], torque.grains.moment[0]);
  // n = +y, x = (1, 0).
  EXPECT_NEAR(paper.grains.fx[0] - torque.grains.fx[0], rp[0].f_r, 1e-12 * std::abs(rp[0].f_r));
  EXPECT_DOUBLE_EQ(paper.grains.fy[0], torque.grains.fy[0]);
}

TEST(ForcePass, OnePairIsFrameThenLawThenLoads) {
  // Assembly on a single pair, by hand: the pass must equal disk_disk_frame -> contact_law ->
  // distribute_loads, with the unknown previous overlap of a new pair taken from the motion.
  for (RollingForceMode mode : {RollingForceMode::paper, RollingForceMode::torque}) {
    const ContactParams p = params(mode);
    Grains g;
    g.add({0.01, 0.02}, 0.005, mass_properties(MassModel::sphere, 2000.0, 0.005, 1.0));
    g.add({0.01 + 0.00894, 0.021}, 0.004, mass_properties(MassModel::sphere, 2000.0, 0.004, 1.0));
    g.vx = {0.1, -0.05};
    g.vy = {0.02, 0.03};
    g.omega = {4.0, -7.0};
    Walls walls;
    ContactStore store;
    store.adopt({{0, 1}});
    const double dt = 1e-6;
    std::vector<ContactLoads> record;
    g.clear_loads();
    force_pass(g, walls, store, {&p, &p, dt, &record});

    const DiskMotion a{{g.x[0], g.y[0]}, {g.vx[0] * dt, g.vy[0] * dt}, g.omega[0] * dt, g.r[0]};
    const DiskMotion b{{g.x[1], g.y[1]}, {g.vx[1] * dt, g.vy[1] * dt}, g.omega[1] * dt, g.r[1]};
    const ContactFrame f = disk_disk_frame(a, b);
    ContactHistory h;
    h.u_n_prev = f.inc.u_n + dot(a.displacement - b.displacement, f.n);
    const ContactResult law = contact_law(p, f.inc, h, dt);
    const PairLoads loads = distribute_loads(f, a.r, b.r, law.loads, mode);
    ASSERT_GT(law.loads.f_n, 0.0);
    EXPECT_DOUBLE_EQ(record[0].f_n, law.loads.f_n);
    EXPECT_DOUBLE_EQ(record[0].f_s, law.loads.f_s);
    EXPECT_DOUBLE_EQ(record[0].f_r, law.loads.f_r);
    EXPECT_DOUBLE_EQ(record[0].m_r, law.loads.m_r);
    EXPECT_DOUBLE_EQ(g.fx[0], loads.force_a.x);
    EXPECT_DOUBLE_EQ(g.fy[0], loads.force_a.y);
    EXPECT_DOUBLE_EQ(g.moment[0], loads.moment_a);
    EXPECT_DOUBLE_EQ(g.fx[1], loads.force_b.x);
    EXPECT_DOUBLE_EQ(g.fy[1], loads.force_b.y);
    EXPECT_DOUBLE_EQ(g.moment[1], loads.moment_b);
    EXPECT_DOUBLE_EQ(store.history.get(0).f_s, law.history.f_s);
    EXPECT_DOUBLE_EQ(store.history.get(0).f_r, law.history.f_r);
    EXPECT_DOUBLE_EQ(store.history.get(0).m_s, law.history.m_s);
    EXPECT_DOUBLE_EQ(store.history.get(0).u_n_prev, f.inc.u_n);
  }
}

TEST(ForcePass, GrainCarriedRigidlyByATurningWallFeelsNoTangentialForce) {
  // A grain resting on a wall that turns about its pivot, the grain turning with it (velocity
  // omega e_z x (c - pivot), spin omega): nothing slips, so a fresh contact gets no sliding
  // force beyond the lever-arm effect of the overlap (|du_s| <= |omega dt| u_N).
  const double omega = 2.0, dt = 1e-6, r = 0.005, overlap = 2e-6;
  ContactParams p = params(RollingForceMode::paper);
  Walls walls(1);
  walls[0].p0 = {-0.1, 0.0};
  walls[0].p1 = {0.1, 0.0};
  walls[0].pivot = {-0.05, 0.0};
  walls[0].omega = omega;
  Grains g;
  g.add({0.02, r - overlap}, r, mass_properties(MassModel::sphere, 2000.0, r, 1.0));
  const Vec2 v = omega * perp(Vec2{g.x[0], g.y[0]} - walls[0].pivot);
  g.vx[0] = v.x;
  g.vy[0] = v.y;
  g.omega[0] = omega;
  ContactStore store;
  store.adopt({{0, PairKey::wall_bit}});
  std::vector<ContactLoads> record;
  g.clear_loads();
  force_pass(g, walls, store, {&p, &p, dt, &record});
  ASSERT_GT(record[0].f_n, 0.0);
  const double allowed = (p.k_s + p.c_s / dt) * omega * dt * overlap * 1.01;
  EXPECT_LE(std::abs(record[0].f_s), allowed)
      << "F_s = " << record[0].f_s << " N; k_s r omega dt = " << p.k_s * r * omega * dt << " N";
  EXPECT_EQ(record[0].m_r, 0.0);
}

TEST(ForcePass, SlidingGuessFollowsTheContactAndChangesNoBit) {
  // One closed pair whose tangential spring loads up pass after pass (the grains do not move
  // between passes) until it slides: the pass runs the kernel with its sliding branches for
  // kSlidingMemory passes, then without, and again with once the contact slides. Every pass
  // equals the scalar path's bit for bit.
  const ContactParams p;  // Table I: mu_s F_N is reached after about 30 passes
  const auto make_grains = [] {
    Grains g;
    g.add({0.0, 0.0}, 0.005, mass_properties(MassModel::sphere, 2000.0, 0.005, 1.0));
    g.add({0.01 - 1e-6, 0.0}, 0.005, mass_properties(MassModel::sphere, 2000.0, 0.005, 1.0));
    g.vy = {0.0, 0.04};
    return g;
  };
  Grains g = make_grains(), g_scalar = make_grains();
  Walls walls;
  ContactStore store, store_scalar;
  store.adopt({{0, 1}});
  store_scalar.adopt({{0, 1}});
  ForcePassWorkspace workspace;
  const double dt = 1e-6;
  ForcePassInput in{&p, &p, dt};
  in.workspace = &workspace;
  ForcePassInput in_scalar{&p, &p, dt};
  in_scalar.simd = SimdLevel::scalar;
  int passes_without_branches = 0, passes_sliding = 0;
  int guess = ForcePassWorkspace::kSlidingMemory;  // a new batch's
  for (int pass = 0; pass < 60; ++pass) {
    SCOPED_TRACE("pass " + std::to_string(pass));
    passes_without_branches += guess == 0;
    g.clear_loads();
    g_scalar.clear_loads();
    const ForcePassStats got = force_pass(g, walls, store, in);
    const ForcePassStats want = force_pass(g_scalar, walls, store_scalar, in_scalar);
    ASSERT_EQ(workspace.sliding_guess.size(), 1u);
    EXPECT_EQ(got.sliding, want.sliding);
    passes_sliding += want.sliding > 0;
    guess = want.sliding > 0 ? ForcePassWorkspace::kSlidingMemory : std::max(guess - 1, 0);
    EXPECT_EQ(workspace.sliding_guess[0], guess);
    for (std::size_t i = 0; i < 2; ++i) {
      EXPECT_EQ(g.fx[i], g_scalar.fx[i]);
      EXPECT_EQ(g.fy[i], g_scalar.fy[i]);
      EXPECT_EQ(g.moment[i], g_scalar.moment[i]);
    }
    const ContactHistory h = store.history.get(0), h_scalar = store_scalar.history.get(0);
    EXPECT_EQ(h.f_s, h_scalar.f_s);
    EXPECT_EQ(h.f_r, h_scalar.f_r);
    EXPECT_EQ(h.m_s, h_scalar.m_s);
    EXPECT_EQ(h.u_n_prev, h_scalar.u_n_prev);
  }
  EXPECT_GT(passes_without_branches, 5) << "the guess reached no sliding before it slid";
  EXPECT_GT(passes_sliding, 10);
}
