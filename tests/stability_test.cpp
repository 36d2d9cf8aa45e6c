// The stability estimate: analytic two-body frequencies, the Gershgorin bound, the same bits on
// any thread count, and empirical tightness on a sticking hexagonal lattice
// (scenes/hex_lattice.h), where eq. 38 fails.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "hex_lattice.h"
#include "stability.h"

using namespace rolldem;

namespace {

ContactParams springs_only(NormalLaw law, double k_s_over_k_n) {
  ContactParams p;
  p.normal_law = law;
  p.k_s = k_s_over_k_n * p.k_n;
  p.k_r = p.k_theta = 0.0;
  p.c_n = p.c_s = p.c_r = p.c_theta = 0.0;
  return p;
}

struct Pair {
  Grains g;
  Walls walls;
  PairList pairs;
};

// A (r 5 mm) on B (r 3 mm) along a tilted normal, overlapping by `overlap`; spheres, rho 2000.
Pair two_grains(double overlap) {
  Pair p;
  const double r_a = 0.005, r_b = 0.003, d = r_a + r_b - overlap;
  p.g.add({0.01, 0.02}, r_b, mass_properties(MassModel::sphere, 2000.0, r_b, 1.0));
  p.g.add(Vec2{0.01, 0.02} + d * Vec2{std::cos(0.4), std::sin(0.4)}, r_a,
          mass_properties(MassModel::sphere, 2000.0, r_a, 1.0));
  p.pairs = {{0, 1}};
  return p;
}

// The limits use the eigenvalues raised by this margin (src/stability.h).
constexpr double kMargin = 1.01;

StabilityEstimate estimate(const Pair& p, const ContactParams& c) {
  return estimate_stability(p.g, p.walls, p.pairs, {&c, &c});
}

}  // namespace

TEST(Stability, PairNormalModeIsKnTimesReducedInverseMass) {
  const Pair p = two_grains(1e-6);
  const double inv_m = 1.0 / p.g.m[0] + 1.0 / p.g.m[1];
  // Linear law, sliding spring soft enough that the normal mode is the stiffest.
  const ContactParams lin = springs_only(NormalLaw::linear, 0.05);
  const StabilityEstimate e = estimate(p, lin);
  EXPECT_NEAR(e.lambda_stiffness, lin.k_n * inv_m, 1e-6 * lin.k_n * inv_m);
  EXPECT_NEAR(e.dt_critical, 2.0 / std::sqrt(kMargin * lin.k_n * inv_m), 1e-6 * e.dt_critical);
  EXPECT_DOUBLE_EQ(e.dt_springs_only, e.dt_critical);
  EXPECT_EQ(e.lambda_damping, 0.0);
  EXPECT_EQ(e.limited_by, "springs");
  EXPECT_LE(e.lambda_stiffness, e.gershgorin_stiffness * (1 + 1e-12));
  // The exponential law: its tangent k_n exp(x)(1 + x), x = u/(r_A + r_B).
  const double u = 2e-4, x = u / 0.008;
  const Pair deep = two_grains(u);
  const ContactParams ex = springs_only(NormalLaw::exponential, 0.05);
  const double tangent = ex.k_n * std::exp(x) * (1 + x);
  EXPECT_NEAR(estimate(deep, ex).lambda_stiffness, tangent * inv_m, 1e-6 * tangent * inv_m);
}

TEST(Stability, PairSlidingModeWhenItIsTheStiffest) {
  // Rank one: du_s = g.q with g = (L x, r_A, -L x, r_B) on (c_A, theta_A, c_B, theta_B),
  // L = (r_A + r_B)/d (the normal's turn), while the loads are F_s h with h = (x, r_A, -x, r_B)
  // (eq. 36: F_s at the centres, moments r F_s). So M^-1 K = -k_s M^-1 h g^T and
  // lambda = k_s g.M^-1 h = k_s [L (1/m_A + 1/m_B) + r_A^2/I_A + r_B^2/I_B].
  const double overlap = 1e-6;
  const Pair p = two_grains(overlap);
  const ContactParams c = springs_only(NormalLaw::linear, 0.4);
  const double lever = 0.008 / (0.008 - overlap);
  const double expected =
      c.k_s * (lever * (1 / p.g.m[0] + 1 / p.g.m[1]) + 0.003 * 0.003 / p.g.I[0] +
               0.005 * 0.005 / p.g.I[1]);
  ASSERT_GT(expected, c.k_n * (1 / p.g.m[0] + 1 / p.g.m[1]));
  EXPECT_NEAR(estimate(p, c).lambda_stiffness, expected, 1e-6 * expected);
}

TEST(Stability, GrainOnAWall) {
  Pair p;
  const double r = 0.005;
  p.g.add({0.0, r - 1e-6}, r, mass_properties(MassModel::disk, 2000.0, r, 0.01));
  p.walls.resize(1);
  p.walls[0].p0 = {-1, 0};
  p.walls[0].p1 = {1, 0};
  p.pairs = {{0, PairKey::wall_bit}};
  const ContactParams soft = springs_only(NormalLaw::linear, 0.05);
  EXPECT_NEAR(estimate(p, soft).lambda_stiffness, soft.k_n / p.g.m[0], 1e-6 * soft.k_n / p.g.m[0]);
  // Sliding on the wall: du_s = r theta + t, lambda = k_s (1/m + r^2/I) = 3 k_s / m (disk).
  const ContactParams stiff = springs_only(NormalLaw::linear, 0.5);
  EXPECT_NEAR(estimate(p, stiff).lambda_stiffness, 3.0 * stiff.k_s / p.g.m[0], 1e-6 * 3.0 * stiff.k_s / p.g.m[0]);
  // A held grain has nothing left to vibrate.
  p.g.held[0] = hold_all;
  const StabilityEstimate held = estimate(p, stiff);
  EXPECT_EQ(held.lambda_stiffness, 0.0);
  EXPECT_TRUE(std::isinf(held.dt_critical));
}

TEST(Stability, DashpotsEnterThroughJurysCriterion) {
  const Pair p = two_grains(1e-6);
  const double inv_m = 1.0 / p.g.m[0] + 1.0 / p.g.m[1];
  ContactParams c = springs_only(NormalLaw::linear, 0.05);
  c.c_n = 50.0;  // N s/m: heavy enough to matter
  const StabilityEstimate e = estimate(p, c);
  const double lk = kMargin * c.k_n * inv_m, lc = kMargin * c.c_n * inv_m;
  EXPECT_NEAR(e.lambda_damping, lc / kMargin, 1e-6 * lc);
  EXPECT_NEAR(e.dt_critical, (std::sqrt(lc * lc + 4 * lk) - lc) / lk, 1e-6 * e.dt_critical);
  EXPECT_NEAR(e.dt_dashpots_only, 2.0 / lc, 1e-6 * e.dt_dashpots_only);
  // h^2 lambda_K + 2 h lambda_C = 4 at the limit.
  const double h = e.dt_critical;
  EXPECT_NEAR(kMargin * (h * h * e.lambda_stiffness + 2 * h * e.lambda_damping), 4.0, 1e-9);
  // Table I's moment dashpot against a small sphere's inertia: c_theta (1/I_A + 1/I_B).
  ContactParams table = ContactParams{};
  const StabilityEstimate t = estimate(p, table);
  const double moment_rate = table.c_theta * (1 / p.g.I[0] + 1 / p.g.I[1]);
  EXPECT_NEAR(t.lambda_damping, moment_rate, 1e-3 * moment_rate);
  EXPECT_EQ(t.limited_by, "dashpots");
}

TEST(Stability, JuryPerModeWhenStiffestAndMostDampedModesDiffer) {
  // Two systems side by side. Grain 0 slides in x against a wall x = 0 (y and theta held):
  // one undamped mode, lambda_K = k_n / m. Grain 1 turns in place on the held grain 2: the
  // rolling-moment spring and dashpot alone (k_s = k_r = 0), lambda_K = k_theta / I and
  // lambda_C = c_theta / I. The limit is the smaller of the two modes' own Jury limits, above
  // the Jury limit of the two maxima taken together.
  Pair p;
  const double r = 0.005, overlap = 1e-6;
  const MassProperties mass = mass_properties(MassModel::sphere, 2000.0, r, 1.0);
  p.g.add({r - overlap, 0.0}, r, mass);
  p.g.add({1.0, 0.0}, r, mass);
  p.g.add({1.0 + 2.0 * r - overlap, 0.0}, r, mass);
  p.g.held[0] = hold_y | hold_theta;
  p.g.held[1] = hold_x | hold_y;
  p.g.held[2] = hold_all;
  p.walls.resize(1);
  p.walls[0].p0 = {0.0, -1.0};
  p.walls[0].p1 = {0.0, 1.0};
  p.pairs = {{0, PairKey::wall_bit}, {1, 2}};
  const ContactParams wall = springs_only(NormalLaw::linear, 0.4);
  const double lambda_1 = wall.k_n / mass.m;  // 1/s^2
  ContactParams turn = springs_only(NormalLaw::linear, 0.0);
  turn.k_theta = 0.25 * lambda_1 * mass.I;  // lambda_K of the turning mode: a quarter of lambda_1
  turn.c_theta = 5e5 * mass.I;              // lambda_C = 5e5 1/s
  auto jury = [](double k, double c) { return (std::sqrt(c * c + 4.0 * k) - c) / k; };
  const double exact = std::min(2.0 / std::sqrt(lambda_1), jury(0.25 * lambda_1, 5e5));
  const double of_maxima = jury(kMargin * lambda_1, kMargin * 5e5);
  ASSERT_GT(exact, 1.2 * of_maxima);
  const StabilityEstimate e = estimate_stability(p.g, p.walls, p.pairs, {&turn, &wall});
  EXPECT_NEAR(e.lambda_stiffness, lambda_1, 1e-6 * lambda_1);
  EXPECT_NEAR(e.lambda_damping, 5e5, 1e-6 * 5e5);
  // The margin raises both eigenvalues of the limiting mode by 1%; the bisection stops within 0.1%.
  const double expected = jury(kMargin * 0.25 * lambda_1, kMargin * 5e5);
  EXPECT_LE(e.dt_critical, expected * (1 + 1e-9));
  EXPECT_GE(e.dt_critical, expected / 1.001);
}

namespace {

// A random cluster of 30 touching grains (radii spread, some DOFs held) on a wall, and Table I's
// law with a random k_s, in the paper's rolling mode on odd trials and the torque one on even.
struct Cluster {
  Pair p;
  ContactParams c;
};
Cluster random_cluster(std::mt19937_64& rng, int trial) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Cluster cl;
  Pair& p = cl.p;
  for (int k = 0; k < 30; ++k) {
    const double r = 0.004 + 0.002 * (unit(rng) + 1) / 2;
    p.g.add({0.05 * unit(rng), 0.02 + 0.03 * unit(rng)}, r, mass_properties(MassModel::sphere, 2000.0, r, 1.0));
  }
  p.walls.resize(1);
  p.walls[0].p0 = {-1, -0.011};
  p.walls[0].p1 = {1, -0.011};
  for (std::uint32_t i = 0; i < p.g.size(); ++i) {
    if (unit(rng) < -0.8) p.g.held[i] = static_cast<std::uint8_t>(1 + (trial + i) % 7);
    for (std::uint32_t j = i + 1; j < p.g.size(); ++j)
      if (std::hypot(p.g.x[i] - p.g.x[j], p.g.y[i] - p.g.y[j]) < 1.2 * (p.g.r[i] + p.g.r[j]))
        p.pairs.push_back({i, j});
    if (p.g.y[i] - p.g.r[i] < -0.005) p.pairs.push_back({i, PairKey::wall_bit});
  }
  cl.c.k_s = (0.05 + 0.5 * (unit(rng) + 1) / 2) * cl.c.k_n;  // Table I, both rolling mechanisms
  cl.c.rolling_force = trial % 2 ? RollingForceMode::paper : RollingForceMode::torque;
  return cl;
}

}  // namespace

TEST(Stability, PowerEstimateNeverExceedsGershgorin) {
  std::mt19937_64 rng(8);
  for (int trial = 0; trial < 20; ++trial) {
    const Cluster cl = random_cluster(rng, trial);
    const StabilityEstimate e = estimate_stability(cl.p.g, cl.p.walls, cl.p.pairs, {&cl.c, &cl.c});
    EXPECT_GT(e.lambda_stiffness, 0.0);
    EXPECT_LE(e.lambda_stiffness, e.gershgorin_stiffness * (1 + 1e-12)) << "trial " << trial;
  }
}

// The operator's products on several threads add each row's loads in the pairs' order, as one
// thread does: every field the same bits on 1, 2 and 3 threads, with the pairs sorted (few
// grains shared between the threads' parts) and shuffled (most shared), with dashpots clamped
// after (same_springs), and with more threads than contacts.
TEST(Stability, SameBitsOnOneTwoAndThreeThreads) {
  std::mt19937_64 rng(21);
  // Every field of `got` with the bits of `expected`'s.
  const auto expect_same_bits = [](const StabilityEstimate& expected, const StabilityEstimate& got,
                                   const std::string& context) {
    const auto fields = [](const StabilityEstimate& e) {
      return std::vector<double>{e.lambda_stiffness, e.lambda_damping,  e.gershgorin_stiffness,
                                 e.dt_critical,      e.dt_springs_only, e.dt_dashpots_only,
                                 e.dt_paper_eq38,    e.lambda_damping_uncapped, e.dt_uncapped};
    };
    const std::vector<double> want = fields(expected), have = fields(got);
    for (std::size_t k = 0; k < want.size(); ++k)
      EXPECT_EQ(std::memcmp(&have[k], &want[k], sizeof(double)), 0)
          << context << ", field " << k << ": " << have[k] << " against " << want[k];
  };
  for (int trial = 0; trial < 4; ++trial) {
    Cluster cl = random_cluster(rng, trial);
    if (trial % 2) std::shuffle(cl.p.pairs.begin(), cl.p.pairs.end(), rng);
    cl.c.c_theta = 1e-3;  // the moment dashpots' mode apart from the stiffest
    ContactParams clamped = cl.c;
    clamped.c_theta = 1e-4;
    ASSERT_GT(cl.p.pairs.size(), 14u);
    StabilityInput in{&cl.c, &cl.c}, in_clamped{&clamped, &clamped};
    const StabilityEstimate one = estimate_stability(cl.p.g, cl.p.walls, cl.p.pairs, in);
    const StabilityEstimate one_clamped =
        estimate_stability(cl.p.g, cl.p.walls, cl.p.pairs, in_clamped, &one);
    for (int threads : {2, 3}) {
      in.threads = in_clamped.threads = threads;
      const StabilityEstimate e = estimate_stability(cl.p.g, cl.p.walls, cl.p.pairs, in);
      const StabilityEstimate e_clamped =
          estimate_stability(cl.p.g, cl.p.walls, cl.p.pairs, in_clamped, &e);
      const std::string context =
          "trial " + std::to_string(trial) + ", " + std::to_string(threads) + " threads";
      expect_same_bits(one, e, context);
      expect_same_bits(one_clamped, e_clamped, "clamped, " + context);
      EXPECT_EQ(e.limited_by, one.limited_by);
    }
  }
  // More threads than contacts: one pair on 3 threads (two of them with no contact).
  const Pair pair = two_grains(1e-6);
  const ContactParams c;
  StabilityInput in{&c, &c};
  const StabilityEstimate one = estimate_stability(pair.g, pair.walls, pair.pairs, in);
  in.threads = 3;
  expect_same_bits(one, estimate_stability(pair.g, pair.walls, pair.pairs, in), "one pair");
}

// ---------------------------------------------------------------- the hexagonal lattice

namespace {

struct LatticeCase {
  double k_s_over_k_n = 0.4;
  MassModel mass = MassModel::sphere;
  RollingForceMode mode = RollingForceMode::paper;
};

// 10 x 10 S.G. lattice, pre-compressed by 1e-4 (overlaps 1e-6 m), perimeter held, Table I with
// all dashpots off and mu_s large: every contact closed and sticking. One tiny first step
// closes the contacts in the store so that the estimate sees them.
void build_lattice(Simulation& sim, const LatticeCase& c) {
  ContactParams p;  // Table I
  p.c_n = p.c_s = p.c_r = p.c_theta = 0.0;
  p.mu_s = 1e3;
  p.k_s = c.k_s_over_k_n * p.k_n;
  p.rolling_force = c.mode;
  sim.grain_contact = sim.wall_contact = p;
  HexLatticeDef def;
  def.columns = 10;
  def.rows = 10;
  def.compression = 1e-4;
  def.hold_perimeter = true;
  def.mass_model = c.mass;
  add_hex_lattice(sim, def);
  sim.dt = 1e-12;
  sim.step();
}

struct LatticeRun {
  double dt_critical = 0.0, dt_eq38 = 0.0;
  double growth = 0.0;  // max kinetic energy over the run / initial
  bool finite = true;
  int steps = 0;
  std::size_t closed = 0, slid = 0;
};

// Kicks the free grains (velocities ~1 mm/s, spins ~0.2 rad/s: amplitudes ~1e-9 m, far below
// the overlaps, so the contacts stay closed and linear) and runs at dt = factor * dt_critical
// (or eq. 38's dt when factor <= 0). Stops early once the kinetic energy has grown 1e8-fold.
LatticeRun run_lattice(const LatticeCase& c, double factor, int steps) {
  Simulation sim(5e-4);
  build_lattice(sim, c);
  LatticeRun out;
  const StabilityEstimate e = sim.stability();
  out.dt_critical = e.dt_critical;
  out.dt_eq38 = e.dt_paper_eq38;
  out.closed = sim.last_step().active_contacts;
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (std::size_t i = 0; i < sim.grains.size(); ++i) {
    if (sim.grains.held[i]) continue;
    sim.grains.vx[i] = 1e-3 * unit(rng);
    sim.grains.vy[i] = 1e-3 * unit(rng);
    sim.grains.omega[i] = 0.2 * unit(rng);
  }
  sim.dt = factor > 0.0 ? factor * e.dt_critical : e.dt_paper_eq38;
  const double ke0 = kinetic_energy(sim.grains);
  double ke_max = ke0;
  for (out.steps = 0; out.steps < steps; ++out.steps) {
    sim.step();
    out.slid += sim.last_step().sliding_contacts;
    const double ke = kinetic_energy(sim.grains);
    if (!std::isfinite(ke)) {
      out.finite = false;
      break;
    }
    ke_max = std::max(ke_max, ke);
    if (ke_max > 1e8 * ke0) break;
  }
  if (out.finite && out.steps == steps && sim.last_step().active_contacts != out.closed) out.closed = 0;
  out.growth = ke_max / ke0;
  return out;
}

bool bounded(const LatticeRun& r) { return r.finite && r.growth < 20.0; }
bool blew_up(const LatticeRun& r) { return !r.finite || r.growth > 1e4; }

}  // namespace

TEST(StabilityLattice, EstimateIsTightOnTheStickingLattice) {
  const int steps = 3000;
  for (const LatticeCase c : {LatticeCase{0.4, MassModel::sphere, RollingForceMode::paper},
                              LatticeCase{0.4, MassModel::sphere, RollingForceMode::torque},
                              LatticeCase{0.1, MassModel::sphere, RollingForceMode::paper},
                              LatticeCase{0.4, MassModel::disk, RollingForceMode::paper}}) {
    const std::string name = "k_s/k_n " + std::to_string(c.k_s_over_k_n) +
                             (c.mass == MassModel::disk ? " disk" : " sphere") +
                             (c.mode == RollingForceMode::torque ? " torque" : " paper");
    for (double factor : {0.9, 0.98}) {
      const LatticeRun r = run_lattice(c, factor, steps);
      EXPECT_TRUE(bounded(r)) << name << ": at " << factor << " x dt_critical the kinetic energy grew "
                              << r.growth << "-fold in " << r.steps << " steps";
      EXPECT_EQ(r.steps, steps);
      EXPECT_GT(r.closed, 200u) << name << ": every contact stays closed";
      EXPECT_EQ(r.slid, 0u) << name << ": nothing slides";
    }
    for (double factor : {1.02, 1.1}) {
      const LatticeRun r = run_lattice(c, factor, steps);
      EXPECT_TRUE(blew_up(r)) << name << ": at " << factor << " x dt_critical the kinetic energy grew only "
                              << r.growth << "-fold in " << r.steps << " steps";
    }
  }
}

TEST(StabilityLattice, EstimateIsNotAboveTheRealLimit) {
  // dt_critical is the limit itself: a run just under it must be stable. On this lattice with
  // k_s/k_n = 0.1 the largest eigenvalues form a dense band, and 400 power iterations (the
  // default cap) stop below the top one.
  const LatticeCase c{0.1, MassModel::sphere, RollingForceMode::paper};
  const LatticeRun r = run_lattice(c, 0.999, 4000);
  EXPECT_TRUE(bounded(r)) << "at 0.999 x dt_critical (" << 0.999 * r.dt_critical
                          << " s) the kinetic energy grew " << r.growth << "-fold in " << r.steps
                          << " steps: the real limit is below the estimate";
}

TEST(StabilityLattice, PaperEq38IsUnstableWhenKsOverKnIs04) {
  // MODEL.md section 5: with sticking contacts the rotation mode (~30 k_s/m for sphere inertia)
  // is stiffer than any normal mode; at k_s/k_n = 0.4 eq. 38's 0.75 sqrt(m/k_n) exceeds the limit.
  const LatticeCase c{0.4, MassModel::sphere, RollingForceMode::paper};
  const LatticeRun r = run_lattice(c, 0.0, 3000);
  EXPECT_GT(r.dt_eq38, r.dt_critical);
  EXPECT_TRUE(blew_up(r)) << "eq. 38 (dt " << r.dt_eq38 << " s, " << r.dt_eq38 / r.dt_critical
                          << " x dt_critical): kinetic energy grew only " << r.growth << "-fold";
  // With a soft sliding spring eq. 38 is stable, as the paper found on its slopes.
  const LatticeCase soft{0.1, MassModel::sphere, RollingForceMode::paper};
  const LatticeRun s = run_lattice(soft, 0.0, 3000);
  EXPECT_LT(s.dt_eq38, s.dt_critical);
  EXPECT_TRUE(bounded(s));
}

TEST(StabilityLattice, EstimateAtLeastTheRotationModesRayleighQuotient) {
  // An independent lower bound for the (symmetric, torque-mode, equal-radii) stiffness: every
  // free grain turning by 1 rad. Each closed contact then has du_s = r (theta_A + theta_B),
  // du_r = r (theta_A - theta_B), dtheta_r = theta_A - theta_B and no normal motion, so
  //   R = sum [k_s du_s^2 + k_r du_r^2 + k_theta dtheta_r^2] / sum_free I.
  Simulation sim(5e-4);
  build_lattice(sim, {0.4, MassModel::sphere, RollingForceMode::torque});
  const ContactParams& p = sim.grain_contact;
  const Grains& g = sim.grains;
  double energy = 0.0, inertia = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i)
    if (!g.held[i]) inertia += g.I[i];
  for (std::size_t c = 0; c < sim.contacts().size(); ++c) {
    if (!(sim.contacts().history.u_n_prev[c] > 0.0)) continue;
    const PairKey k = sim.contacts().keys[c];
    const double ta = g.held[k.a] ? 0.0 : 1.0, tb = g.held[k.b] ? 0.0 : 1.0;
    const double du_s = g.r[k.a] * ta + g.r[k.b] * tb, du_r = g.r[k.a] * ta - g.r[k.b] * tb;
    energy += p.k_s * du_s * du_s + p.k_r * du_r * du_r + p.k_theta * (ta - tb) * (ta - tb);
  }
  const double rayleigh = energy / inertia;
  const StabilityEstimate e = sim.stability();
  EXPECT_GE(e.lambda_stiffness, rayleigh * (1 - 1e-9));
  // ... and below the infinite lattice's uniform rotation, 12 k_s r^2 / I = 30 k_s / m.
  EXPECT_GT(rayleigh, 0.5 * 30 * p.k_s / g.m[0]);
}

TEST(StabilityLattice, ClampedDashpotsReuseWhatTheSpringsSet) {
  // A scene that lowers c_theta (or c_s, c_r) asks again with the first estimate: what depends
  // on the springs and the normal dashpot alone is taken from it, bit for bit what a fresh
  // estimate finds, and the rest is computed anew.
  Simulation sim(5e-4);
  build_lattice(sim, {});
  for (ContactParams* p : {&sim.grain_contact, &sim.wall_contact}) {
    p->c_n = 0.4;
    p->c_s = p->c_r = 2.0;
    p->c_theta = 0.4;
  }
  const StabilityEstimate before = sim.stability();
  for (ContactParams* p : {&sim.grain_contact, &sim.wall_contact}) {
    p->c_s = p->c_r = 0.5;
    p->c_theta = 1e-3;
  }
  const StabilityEstimate fresh = sim.stability();
  const StabilityEstimate reused = sim.stability({}, &before);
  ASSERT_NE(fresh.lambda_damping, before.lambda_damping) << "the capped dashpots changed it";
  const auto same = [](double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; };
  for (const auto field :
       {&StabilityEstimate::lambda_stiffness, &StabilityEstimate::lambda_damping,
        &StabilityEstimate::gershgorin_stiffness, &StabilityEstimate::dt_critical,
        &StabilityEstimate::dt_springs_only, &StabilityEstimate::dt_dashpots_only,
        &StabilityEstimate::dt_paper_eq38, &StabilityEstimate::lambda_damping_uncapped,
        &StabilityEstimate::dt_uncapped})
    EXPECT_TRUE(same(reused.*field, fresh.*field)) << reused.*field << " against " << fresh.*field;
  EXPECT_EQ(reused.limited_by, fresh.limited_by);
}
