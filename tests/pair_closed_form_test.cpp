// Two-body cases against closed forms (derivations: docs/closed-forms.md).
//
// Every case runs grain A against grain B or the wall through the full engine (PairLab:
// broad phase, contact store, force pass, leapfrog) and compares with a formula derived
// independently of the engine. Masses and inertias are recomputed here from the radius and
// density, not taken from the engine. Each check is within 0.5% unless the comment (and the
// document) states a wider tolerance and why.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "closed_forms.h"
#include "pair_lab.h"

using namespace rolldem;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kRho = 2000.0;
constexpr double kTol = 5e-3;  // the default relative tolerance, 0.5%

struct Inertia {
  double m = 0.0;  // kg
  double I = 0.0;  // kg m^2
};
Inertia sphere(double r) {
  const double m = 4.0 / 3.0 * kPi * r * r * r * kRho;
  return {m, 0.4 * m * r * r};
}
Inertia flat_disk(double r, double thickness) {
  const double m = kRho * kPi * r * r * thickness;
  return {m, 0.5 * m * r * r};
}

// A law with every mechanism off but a linear normal spring: tests switch on what they need.
ContactParams bare_linear(double k_n) {
  ContactParams p;
  p.normal_law = NormalLaw::linear;
  p.k_n = k_n;
  p.c_n = 0.0;
  p.k_s = 0.0;
  p.c_s = 0.0;
  p.mu_s = 0.0;
  p.k_r = 0.0;
  p.c_r = 0.0;
  p.mu_r = 0.0;
  p.k_theta = 0.0;
  p.c_theta = 0.0;
  p.rolling_eccentricity = 0.0;
  return p;
}

double rel_err(double got, double want) { return std::abs(got - want) / std::abs(want); }

// Prints the measured error so the run documents itself, then checks it.
void expect_close(const std::string& what, double got, double want, double tol = kTol) {
  const double e = rel_err(got, want);
  std::printf("  [closed-form] %-46s got % .9e want % .9e rel.err %.2e (tol %.1e)\n",
              what.c_str(), got, want, e, tol);
  EXPECT_LE(e, tol) << what << ": got " << got << ", closed form " << want;
}
void expect_small(const std::string& what, double got, double bound) {
  std::printf("  [closed-form] %-46s |got| % .3e bound %.3e\n", what.c_str(), std::abs(got),
              bound);
  EXPECT_LE(std::abs(got), bound) << what;
}

// ---------------------------------------------------------------------------------------
// Case 1: the 1-DOF impact (docs s.1): closed form in tools/study/closed_forms.h.

// Independent reference for the same ODE: RK4 with a step of t/200000, clipped force.
struct ImpactReference {
  double t_force = 0, t_overlap = 0, restitution = 0, f_peak = 0;
};
ImpactReference impact_reference(double k, double c, double m_eff, double v0, bool clip = true) {
  const double h = kPi / std::sqrt(k / m_eff) / 200000.0;
  // Inside the contact (the loop stops when u < 0), the clipped (or, for comparison, the
  // unclipped) force.
  auto acc = [&](double u, double v) {
    const double f = k * u + c * v;
    return -(clip ? std::max(0.0, f) : f) / m_eff;
  };
  double u = 0.0, v = v0, t = 0.0;
  ImpactReference r;
  bool clipped = false;
  for (int i = 0; i < 10000000; ++i) {
    const double k1u = v, k1v = acc(u, v);
    const double k2u = v + 0.5 * h * k1v, k2v = acc(u + 0.5 * h * k1u, v + 0.5 * h * k1v);
    const double k3u = v + 0.5 * h * k2v, k3v = acc(u + 0.5 * h * k2u, v + 0.5 * h * k2v);
    const double k4u = v + h * k3v, k4v = acc(u + h * k3u, v + h * k3v);
    const double u1 = u + h / 6.0 * (k1u + 2 * k2u + 2 * k3u + k4u);
    const double v1 = v + h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    const double force0 = k * u + c * v, force1 = k * u1 + c * v1;
    r.f_peak = std::max(r.f_peak, force1);
    if (!clipped && force0 > 0.0 && force1 <= 0.0) {
      r.t_force = t + h * force0 / (force0 - force1);
      clipped = true;
    }
    if (u1 <= 0.0) {
      const double frac = u / (u - u1);  // linear interpolation to u = 0
      r.t_overlap = t + h * frac;
      r.restitution = -(v + frac * (v1 - v)) / v0;
      if (!clipped) r.t_force = r.t_overlap;
      return r;
    }
    u = u1;
    v = v1;
    t += h;
  }
  return r;
}

// Times where value(row) > 0 begins and ends, linearly interpolated between rows.
struct Interval {
  double begin = NAN, end = NAN;
};
Interval positive_interval(const std::vector<PairLabRow>& rows,
                           const std::function<double(const PairLabRow&)>& value) {
  Interval out;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const double v0 = value(rows[i - 1]), v1 = value(rows[i]);
    if (std::isnan(out.begin) && v0 <= 0.0 && v1 > 0.0)
      out.begin = rows[i - 1].t + (rows[i].t - rows[i - 1].t) * (-v0) / (v1 - v0);
    if (!std::isnan(out.begin) && v0 > 0.0 && v1 <= 0.0) {
      out.end = rows[i - 1].t + (rows[i].t - rows[i - 1].t) * v0 / (v0 - v1);
      break;
    }
  }
  return out;
}

// Largest normal force over the rows.
double peak_force(const std::vector<PairLabRow>& rows) {
  double peak = 0.0;
  for (const PairLabRow& r : rows) peak = std::max(peak, r.f_n);
  return peak;
}
// The force pulse ends between the last row with f_n > 0 and the next: take the midpoint.
double force_end_time(const std::vector<PairLabRow>& rows) {
  for (std::size_t i = rows.size() - 1; i > 0; --i)
    if (rows[i - 1].f_n > 0.0) return 0.5 * (rows[i - 1].t + rows[i].t);
  return NAN;
}

// The ledger's balance (EnergyLedger::balance(), including the rolling force's excess work).
double balance(const PairLabRow& r) { return r.balance; }
// Largest |balance - initial balance| over the rows.
double balance_drift_max(const std::vector<PairLabRow>& rows) {
  double worst = 0.0;
  for (const PairLabRow& r : rows) worst = std::max(worst, std::abs(balance(r) - balance(rows.front())));
  return worst;
}

// Least-squares slope of y(t) over rows with t in [t0, t1].
double slope(const std::vector<PairLabRow>& rows, double t0, double t1,
             const std::function<double(const PairLabRow&)>& y) {
  double n = 0, st = 0, sy = 0, stt = 0, sty = 0;
  for (const PairLabRow& r : rows) {
    if (r.t < t0 || r.t > t1) continue;
    const double v = y(r);
    n += 1;
    st += r.t;
    sy += v;
    stt += r.t * r.t;
    sty += r.t * v;
  }
  return (n * sty - st * sy) / (n * stt - st * st);
}
// Mean of y over rows with t in [t0, t1].
double mean_of(const std::vector<PairLabRow>& rows, double t0, double t1,
               const std::function<double(const PairLabRow&)>& y) {
  double n = 0, s = 0;
  for (const PairLabRow& r : rows)
    if (r.t >= t0 && r.t <= t1) {
      s += y(r);
      n += 1;
    }
  return s / n;
}

// ---- head-on runs ----

constexpr double kKn = 5e6;  // Table II normal stiffness, N/m

struct HeadOn {
  std::vector<PairLabRow> rows;
  double m_eff = 0, v0 = 0, c = 0;
  double e_measured = 0;
};

// What both geometries share: c from the damping ratio zeta, dt from the contact duration, a
// gap of `gap_steps` steps of approach placed by `place(cfg, gap)`, and the run.
template <typename Place>
HeadOn run_head_on(double zeta, int steps_per_contact, double m_eff, double v0, double gap_steps,
                   PairLabConfig cfg, Place place) {
  HeadOn h;
  h.m_eff = m_eff;
  h.v0 = v0;
  h.c = 2.0 * zeta * std::sqrt(kKn * h.m_eff);
  const ImpactClosedForm f = impact_closed_form(kKn, h.c, h.m_eff, h.v0);
  cfg.contact = bare_linear(kKn);
  cfg.contact.c_n = h.c;
  cfg.dt = f.t_unclipped / steps_per_contact;
  const double gap = gap_steps * h.v0 * cfg.dt;
  place(cfg, gap);
  cfg.t_end = gap / h.v0 + 1.3 * f.t_unclipped;
  PairLab lab(cfg);
  h.rows = lab.run_all();
  return h;
}

// Disk-disk: A (r_a) from the left at +va, B (r_b) from the right at -vb.
HeadOn head_on_disks(double zeta, int steps_per_contact) {
  const double r_a = 0.005, r_b = 0.0075, va = 0.3, vb = 0.2;
  const Inertia A = sphere(r_a), B = sphere(r_b);
  PairLabConfig cfg;
  cfg.r_a = r_a;
  cfg.r_b = r_b;
  cfg.velocity_a = {va, 0.0};
  cfg.velocity_b = {-vb, 0.0};
  HeadOn h = run_head_on(zeta, steps_per_contact, A.m * B.m / (A.m + B.m), va + vb, 7.3, cfg,
                         [&](PairLabConfig& c, double gap) {
                           c.position_a = {-(r_a + r_b) - gap, 0.0};
                           c.position_b = {0.0, 0.0};
                         });
  const PairLabRow& last = h.rows.back();
  // n = (-1, 0) (from B to A): separation speed (v_A - v_B).n after over approach speed.
  h.e_measured = -(last.vx_a - last.vx_b) / h.v0;
  return h;
}

// Against the wall y = 0, falling at 0.4 m/s.
HeadOn head_on_wall(double zeta, int steps_per_contact) {
  const double r_a = 0.005;
  PairLabConfig cfg;
  cfg.wall = true;
  cfg.r_a = r_a;
  cfg.velocity_a = {0.0, -0.4};
  HeadOn h = run_head_on(zeta, steps_per_contact, sphere(r_a).m, 0.4, 5.7, cfg,
                         [&](PairLabConfig& c, double gap) {
                           c.position_b = {0.0, 0.0};
                           c.position_a = {0.0, r_a + gap};
                         });
  h.e_measured = h.rows.back().vy_a / h.v0;
  return h;
}

// The Coulomb cap binds at every step of the contact: F_T = -mu F_N (the slip is along +x).
void expect_sliding_throughout(const std::vector<PairLabRow>& rows, double mu) {
  for (const PairLabRow& row : rows)
    if (row.f_n > 0.0) {
      ASSERT_NEAR(row.f_t, -mu * row.f_n, 1e-12 * row.f_n) << "t = " << row.t;
    }
}

void check_head_on(const HeadOn& h, const std::string& label) {
  const ImpactClosedForm f = impact_closed_form(kKn, h.c, h.m_eff, h.v0);
  const Interval overlap = positive_interval(h.rows, [](const PairLabRow& r) { return r.u_n; });
  ASSERT_FALSE(std::isnan(overlap.end)) << "contact never ended";
  expect_close(label + " overlap duration", overlap.end - overlap.begin, f.t_overlap);
  expect_close(label + " force duration t*", force_end_time(h.rows) - overlap.begin, f.t_force);
  expect_close(label + " peak force", peak_force(h.rows), f.f_peak);
  expect_close(label + " restitution", h.e_measured, f.restitution);
}

// ---- a disk resting on the wall y = 0 under gravity (tilted for the incline) ----

struct Resting {
  PairLabConfig cfg;
  Inertia body;
};
Resting resting_on_wall(const ContactParams& p, double r, Vec2 gravity, bool disk_model = false) {
  Resting s;
  s.body = disk_model ? flat_disk(r, 1.0) : sphere(r);
  s.cfg.wall = true;
  s.cfg.r_a = r;
  if (disk_model) s.cfg.mass_model = MassModel::disk;
  s.cfg.contact = p;
  s.cfg.gravity = gravity;
  const double u0 = s.body.m * -gravity.y / p.k_n;  // static overlap, linear law
  s.cfg.position_b = {0.0, 0.0};
  s.cfg.position_a = {0.0, r - u0};
  return s;
}

}  // namespace

// =======================================================================================
// 1. Head-on impacts, linear normal law.

TEST(PairClosedFormImpact, ClippedClosedFormMatchesOdeReference) {
  // The derivation of t*, e and the peak (docs s.1.3) against an RK4 integration of the same
  // clipped ODE with 200000 steps per half period: no engine involved. Agreement to 1e-6.
  const double m = 5e-4, k = kKn, v0 = 0.5;
  for (double zeta : {0.0, 0.05, 0.2, 0.4}) {
    const double c = 2.0 * zeta * std::sqrt(k * m);
    const ImpactClosedForm f = impact_closed_form(k, c, m, v0);
    const ImpactReference r = impact_reference(k, c, m, v0);
    const std::string z = "zeta " + std::to_string(zeta);
    expect_close(z + " t* (closed vs RK4)", f.t_force, r.t_force, 1e-6);
    expect_close(z + " overlap time (closed vs RK4)", f.t_overlap, r.t_overlap, 1e-6);
    expect_close(z + " restitution (closed vs RK4)", f.restitution, r.restitution, 1e-6);
    expect_close(z + " peak force (closed vs RK4)", f.f_peak, r.f_peak, 1e-6);
    const ImpactReference un = impact_reference(k, c, m, v0, false);
    expect_close(z + " unclipped e = exp(-g pi/wd) (vs RK4)", f.e_unclipped, un.restitution, 1e-6);
    expect_close(z + " unclipped overlap pi/wd (vs RK4)", f.t_unclipped, un.t_overlap, 1e-6);
    if (zeta > 0.0) {
      // Clipping matters: the clipped e is larger than exp(-gamma pi/omega_d).
      EXPECT_GT(f.restitution, f.e_unclipped * (1.0 + 1e-3)) << z;
      std::printf("  [closed-form] %s: e clipped %.6f vs unclipped %.6f; overlap %.6e vs pi/wd %.6e\n",
                  z.c_str(), f.restitution, f.e_unclipped, f.t_overlap, f.t_unclipped);
    }
  }
}

// The undamped forms, written out: contact time pi/omega, peak force v0 sqrt(k m_eff), peak
// overlap v0/omega, e = 1.
void check_undamped(const HeadOn& h, const std::string& label) {
  const double omega = std::sqrt(kKn / h.m_eff);
  const Interval overlap = positive_interval(h.rows, [](const PairLabRow& r) { return r.u_n; });
  expect_close(label + " contact time pi/omega", overlap.end - overlap.begin, kPi / omega);
  expect_close(label + " peak force v0 sqrt(k m)", peak_force(h.rows), h.v0 * std::sqrt(kKn * h.m_eff));
  expect_close(label + " restitution 1", h.e_measured, 1.0);
  expect_close(label + " peak overlap v0/omega",
               std::max_element(h.rows.begin(), h.rows.end(),
                                [](auto& a, auto& b) { return a.u_n < b.u_n; })->u_n,
               h.v0 / omega);
}

TEST(PairClosedFormImpact, UndampedDiskDisk) {
  const HeadOn h = head_on_disks(0.0, 2000);
  check_undamped(h, "disk-disk undamped");
  check_head_on(h, "disk-disk undamped");
}

TEST(PairClosedFormImpact, DampedClippedDiskDisk) {
  const HeadOn h = head_on_disks(0.2, 2000);
  check_head_on(h, "disk-disk zeta=0.2");
  const ImpactClosedForm f = impact_closed_form(kKn, h.c, h.m_eff, h.v0);
  // The unclipped forms are measurably wrong for this engine (it clips): more than 10x tol.
  EXPECT_GT(rel_err(h.e_measured, f.e_unclipped), 10 * kTol);
}

TEST(PairClosedFormImpact, UndampedWall) { check_undamped(head_on_wall(0.0, 2000), "wall undamped"); }

TEST(PairClosedFormImpact, DampedClippedWall) {
  for (double zeta : {0.05, 0.2}) {
    const HeadOn h = head_on_wall(zeta, 2000);
    check_head_on(h, "wall zeta=" + std::to_string(zeta).substr(0, 4));
  }
}

TEST(PairClosedFormImpact, DiskDiskMomentumConserved) {
  // Head-on, no tangential mechanisms: m_a v_a + m_b v_b constant to round-off.
  const HeadOn h = head_on_disks(0.2, 500);
  const Inertia A = sphere(0.005), B = sphere(0.0075);
  const double p0 = A.m * h.rows.front().vx_a + B.m * h.rows.front().vx_b;
  const double scale = A.m * 0.3;
  for (const PairLabRow& r : h.rows)
    ASSERT_LE(std::abs(A.m * r.vx_a + B.m * r.vx_b - p0), 1e-12 * scale) << "t = " << r.t;
}

// =======================================================================================
// 2. Oblique impacts, rolling mechanisms off.

namespace {
// Disk on wall, v_t / v_n = 7.5 > mu (1+e) (1 + m r^2/I) = 3.3 (sphere, e = 0.73): the cap
// binds throughout. c_s = 2 N s/m: at first touch the normal dashpot makes the cap mu c_n v_n
// = 1.45 N at once, and the tangential trial c_s v_t must exceed it from the first step for
// "throughout" to hold (with Table's c_s = 0.4 the first ~15 steps stick; docs s.2.1).
struct ObliqueSliding {
  std::vector<PairLabRow> rows;
  double r = 0.005, v_n = 0.2, v_t = 1.5, mu = 0.5, zeta = 0.1, c = 0.0;
  Inertia body;
};
ObliqueSliding oblique_wall_sliding() {
  ObliqueSliding s;
  s.body = sphere(s.r);
  s.c = 2.0 * s.zeta * std::sqrt(kKn * s.body.m);
  const ImpactClosedForm f = impact_closed_form(kKn, s.c, s.body.m, s.v_n);
  PairLabConfig cfg;
  cfg.wall = true;
  cfg.r_a = s.r;
  cfg.contact = bare_linear(kKn);
  cfg.contact.c_n = s.c;
  cfg.contact.k_s = 2e6;
  cfg.contact.c_s = 2.0;
  cfg.contact.mu_s = s.mu;
  cfg.dt = f.t_unclipped / 2000;
  cfg.position_a = {0.0, s.r};
  cfg.velocity_a = {s.v_t, -s.v_n};
  cfg.t_end = 1.2 * f.t_unclipped;
  PairLab lab(cfg);
  s.rows = lab.run_all();
  return s;
}
}  // namespace

TEST(PairClosedFormOblique, WallSlidingThroughout) {
  const ObliqueSliding s = oblique_wall_sliding();
  const Inertia& A = s.body;
  const double r = s.r, v_n = s.v_n, v_t = s.v_t, mu = s.mu;
  const ImpactClosedForm f = impact_closed_form(kKn, s.c, A.m, v_n);
  const PairLabRow& last = s.rows.back();
  ASSERT_GT(last.vy_a, 0.0);
  const ObliqueSlidingClosedForm o = oblique_sliding_closed_form(f.restitution, v_n, v_t, mu, A.m, A.I, r);
  ASSERT_TRUE(o.slides_throughout);
  expect_sliding_throughout(s.rows, mu);
  expect_close("wall sliding rebound normal velocity e v_n", last.vy_a, f.restitution * v_n);
  expect_close("wall sliding dv_t = -mu (1+e) v_n", last.vx_a - v_t, o.v_t_after - v_t);
  expect_close("wall sliding omega' = -mu (1+e) v_n m r/I", last.omega_a, o.omega_after);
}

TEST(PairClosedFormOblique, WallStickingTunedSpring) {
  // k_s = k_n I/(I + m r^2): the slip oscillator (mass m_t = m I/(I+m r^2)) has the normal
  // frequency, so F_T/F_N = -(m_t/m)(v_t/v_n) is constant and, being 0.286 < mu = 0.5, the
  // contact sticks throughout; the slip velocity reverses (docs s.2.2).
  const double r = 0.005, v_n = 0.2, v_t = 0.2, mu = 0.5;
  const Inertia A = sphere(r);
  const double m_t = A.m * A.I / (A.I + A.m * r * r);
  const ObliqueStickingClosedForm f = oblique_sticking_closed_form(kKn, v_n, v_t, mu, A.m, A.I, r);
  ASSERT_TRUE(f.sticks_throughout);
  PairLabConfig cfg;
  cfg.wall = true;
  cfg.r_a = r;
  cfg.contact = bare_linear(kKn);
  cfg.contact.k_s = f.k_s;
  cfg.contact.mu_s = mu;
  const double t_c = kPi * std::sqrt(A.m / kKn);
  cfg.dt = t_c / 2000;
  cfg.position_a = {0.0, r};  // touching: the slip and the overlap start together
  cfg.velocity_a = {v_t, -v_n};
  cfg.t_end = 1.2 * t_c;
  PairLab lab(cfg);
  const std::vector<PairLabRow> rows = lab.run_all();
  const double peak = peak_force(rows);
  const double ratio = f.force_ratio;
  double worst = 0.0;
  for (const PairLabRow& row : rows)
    if (row.f_n > 0.05 * peak) {
      ASSERT_LT(std::abs(row.f_t), mu * row.f_n) << "slid at t = " << row.t;
      worst = std::max(worst, rel_err(row.f_t / row.f_n, ratio));
    }
  std::printf("  [closed-form] wall sticking F_T/F_N = %.6f: worst rel.err %.2e\n", ratio, worst);
  EXPECT_LE(worst, kTol);
  const PairLabRow& last = rows.back();
  expect_close("wall sticking rebound v_t' = v_t (1 - 2 m_t/m)", last.vx_a, f.v_t_after);
  expect_close("wall sticking omega' = -2 v_t m_t r/I", last.omega_a, f.omega_after);
  expect_close("wall sticking slip reversed v_t' + r w' = -v_t", last.vx_a + r * last.omega_a, -v_t);
  expect_close("wall sticking peak F_T = m_t v_t omega",
               std::max_element(rows.begin(), rows.end(),
                                [](auto& a, auto& b) { return std::abs(a.f_t) < std::abs(b.f_t); })
                   ->f_t,
               -m_t * v_t * std::sqrt(kKn / A.m));
}

TEST(PairClosedFormOblique, WallStickThenMicroSlipAgainstReference) {
  // Table ratio k_s/k_n = 0.4: the slip oscillator is faster than the normal one
  // (omega_t/omega_n = sqrt(0.4 (1 + m r^2/I)) = 1.18), F_T/F_N is no longer constant and the
  // contact, sticking at first (k_s v_t/(k_n v_n) = 0.2 < mu), slips near the end (Maw,
  // Barber & Fawcett). No closed form: the reference is the 2-DOF contact ODE (normal spring;
  // incremental tangential spring reset to the Coulomb cap) integrated inside the test by
  // velocity Verlet with a step 200x smaller than the engine's (docs s.2.2).
  const double r = 0.005, v_n = 0.2, v_t = 0.1, mu = 0.5, k_s = 0.4 * kKn;
  const Inertia A = sphere(r);
  const double m_t = A.m * A.I / (A.I + A.m * r * r);
  const double t_c = kPi * std::sqrt(A.m / kKn);
  PairLabConfig cfg;
  cfg.wall = true;
  cfg.r_a = r;
  cfg.contact = bare_linear(kKn);
  cfg.contact.k_s = k_s;
  cfg.contact.mu_s = mu;
  cfg.dt = t_c / 2000;
  cfg.position_a = {0.0, r};
  cfg.velocity_a = {v_t, -v_n};
  cfg.t_end = 1.2 * t_c;
  PairLab lab(cfg);
  const std::vector<PairLabRow> rows = lab.run_all();
  bool stuck_first = false, slipped_later = false;
  for (const PairLabRow& row : rows) {
    if (row.f_n <= 0.0) continue;
    const bool capped = std::abs(std::abs(row.f_t) - mu * row.f_n) <= 1e-12 * row.f_n;
    if (!capped && row.t < 0.5 * t_c) stuck_first = true;
    if (capped && row.t > 0.5 * t_c) slipped_later = true;
  }
  EXPECT_TRUE(stuck_first);
  EXPECT_TRUE(slipped_later);
  // Reference: u'' = -k_n u/m, s'' = F_T/m_t, F_T incremental, |F_T| <= mu k_n u.
  const double h = cfg.dt / 200.0;
  double u = 0.0, w = v_n, s_rate = v_t, f_t = 0.0, impulse_t = 0.0;
  double a_u = 0.0;
  for (int i = 0; i < 100000000 && u >= 0.0; ++i) {
    // half kick, drift, force, half kick (the tangential force as a function of the drift).
    w += 0.5 * h * a_u;
    s_rate += 0.5 * h * f_t / m_t;
    impulse_t += 0.5 * h * f_t;
    u += h * w;
    const double f_n = u > 0.0 ? kKn * u : 0.0;
    f_t = std::clamp(f_t - k_s * h * s_rate, -mu * f_n, mu * f_n);
    a_u = -f_n / A.m;
    w += 0.5 * h * a_u;
    s_rate += 0.5 * h * f_t / m_t;
    impulse_t += 0.5 * h * f_t;
  }
  const PairLabRow& last = rows.back();
  expect_close("stick/micro-slip tangential impulse (vs ref)", A.m * (last.vx_a - v_t), impulse_t);
  expect_close("stick/micro-slip omega' = r J_t/I (vs ref)", last.omega_a, r * impulse_t / A.I);
  std::printf("  [closed-form] stick/micro-slip: J_t/(mu J_n) = %.4f (1 would be sliding throughout)\n",
              impulse_t / (-mu * 2.0 * A.m * v_n));
}

TEST(PairClosedFormOblique, DiskDiskSlidingThroughout) {
  // Two equal spheres; relative velocity (normal v_n, tangential v_t), sliding throughout:
  // both spins change by -mu r J_n / I with J_n = m_eff (1 + e) v_n, and the tangential
  // relative velocity by -mu J_n (2/m) (docs s.2.3). k_n = 5e7 keeps the contact short so the
  // turn of the normal during it (2.5e-4 rad) and the centrifugal term stay below 0.1%.
  const double r = 0.005, v_n = 0.05, v_t = 0.25, mu = 0.5, k_n = 5e7, zeta = 0.1;
  const Inertia A = sphere(r);
  const double m_eff = 0.5 * A.m;
  const double c = 2.0 * zeta * std::sqrt(k_n * m_eff);
  const ImpactClosedForm f = impact_closed_form(k_n, c, m_eff, v_n);
  PairLabConfig cfg;
  cfg.r_a = cfg.r_b = r;
  cfg.contact = bare_linear(k_n);
  cfg.contact.c_n = c;
  cfg.contact.k_s = 0.4 * k_n;
  cfg.contact.c_s = 5.0;  // > mu c_n v_n / v_t: the cap binds from the first step (s.2.1)
  cfg.contact.mu_s = mu;
  cfg.dt = f.t_unclipped / 2000;
  cfg.position_a = {-r, 0.0};  // n = (-1, 0), x = (0, 1)
  cfg.position_b = {r, 0.0};
  cfg.velocity_a = {0.5 * v_n, 0.5 * v_t};
  cfg.velocity_b = {-0.5 * v_n, -0.5 * v_t};
  cfg.t_end = 1.2 * f.t_unclipped;
  PairLab lab(cfg);
  const std::vector<PairLabRow> rows = lab.run_all();
  expect_sliding_throughout(rows, mu);
  const PairLabRow& last = rows.back();
  const double j_n = m_eff * (1.0 + f.restitution) * v_n;
  expect_close("disk-disk sliding omega_A' = -mu r J_n/I", last.omega_a, -mu * r * j_n / A.I);
  expect_close("disk-disk sliding omega_B' = -mu r J_n/I", last.omega_b, -mu * r * j_n / A.I);
  // Final frame: n from B to A.
  const double dx = last.x_a - last.x_b, dy = last.y_a - last.y_b, d = std::hypot(dx, dy);
  const Vec2 n{dx / d, dy / d}, x{n.y, -n.x};
  const Vec2 rel{last.vx_a - last.vx_b, last.vy_a - last.vy_b};
  expect_close("disk-disk sliding rebound normal e v_n", dot(rel, n), f.restitution * v_n);
  expect_close("disk-disk sliding d(v_rel.x) = -2 mu J_n/m", dot(rel, x) - v_t, -2.0 * mu * j_n / A.m);
}

// =======================================================================================
// 3. A spinning disk dropped on the wall: spin turns into tangential velocity by friction.

TEST(PairClosedFormSpin, SpinningDiskHitsWall) {
  const double r = 0.005, v_n = 0.2, omega0 = 400.0, mu = 0.5;  // r omega0 = 10 v_n
  const Inertia A = sphere(r);
  PairLabConfig cfg;
  cfg.wall = true;
  cfg.r_a = r;
  cfg.contact = bare_linear(kKn);
  cfg.contact.k_s = 2e6;
  cfg.contact.c_s = 0.4;
  cfg.contact.mu_s = mu;
  const double t_c = kPi * std::sqrt(A.m / kKn);
  cfg.dt = t_c / 2000;
  cfg.position_a = {0.0, r + 3.3 * v_n * cfg.dt};
  cfg.velocity_a = {0.0, -v_n};
  cfg.omega_a = omega0;
  cfg.t_end = 1.3 * t_c;
  PairLab lab(cfg);
  const std::vector<PairLabRow> rows = lab.run_all();
  // Sliding throughout needs r omega0 > mu (1 + e) v_n (1 + m r^2/I) = 0.7 m/s.
  expect_sliding_throughout(rows, mu);
  const PairLabRow& last = rows.back();
  const double e = 1.0;  // undamped normal
  expect_close("spin rebound v_n' = v_n", last.vy_a, e * v_n);
  expect_close("spin v_t' = -mu (1+e) v_n", last.vx_a, -mu * (1 + e) * v_n);
  expect_close("spin d omega = -mu (1+e) v_n m r/I", last.omega_a - omega0,
               -mu * (1 + e) * v_n * A.m * r / A.I);
}

// =======================================================================================
// 4. Rolling to a stop under the rolling-moment cap e F_N.

namespace {
struct RollToStop {
  std::vector<PairLabRow> rows;
  double v0 = 0, r = 0, e = 0, g = 0, decel = 0, t_stop = 0, d_stop = 0;
  Inertia body;
};
RollToStop roll_to_stop() {
  RollToStop s;
  s.r = 0.005;
  s.v0 = 0.01;
  s.e = 2e-4;
  s.g = 9.81;
  ContactParams p = bare_linear(kKn);
  p.c_n = 0.4;
  p.k_s = 2e6;
  p.c_s = 0.4;
  p.mu_s = 0.5;
  p.k_theta = 1.0;
  p.c_theta = 0.0;  // MODEL's 0.4 is ~1e3 x critical here and needs dt < 5.2e-8 s (docs s.4.4)
  p.rolling_eccentricity = s.e;
  Resting rest = resting_on_wall(p, s.r, {0.0, -s.g});
  s.body = rest.body;
  const RollToStopClosedForm f = roll_to_stop_closed_form(s.e, s.g, s.v0, s.body.m, s.body.I, s.r);
  s.decel = f.deceleration;
  s.t_stop = f.t_stop;
  s.d_stop = f.d_stop;
  rest.cfg.velocity_a = {s.v0, 0.0};
  rest.cfg.omega_a = -s.v0 / s.r;
  rest.cfg.dt = 1e-6;
  rest.cfg.t_end = 1.25 * s.t_stop;
  rest.cfg.every = 10;
  PairLab lab(rest.cfg);
  s.rows = lab.run_all();
  return s;
}
}  // namespace

TEST(PairClosedFormRolling, RollsToStopUnderMomentCap) {
  const RollToStop s = roll_to_stop();
  const double m = s.body.m;
  // Friction holds the contact in rolling: |F_T| = m a = (e/r)/(1 + I/(m r^2)) m g << mu m g.
  double t_stop = NAN, x_stop = NAN;
  for (std::size_t i = 1; i < s.rows.size(); ++i)
    if (s.rows[i - 1].vx_a > 0.0 && s.rows[i].vx_a <= 0.0) {
      const double w = s.rows[i - 1].vx_a / (s.rows[i - 1].vx_a - s.rows[i].vx_a);
      t_stop = s.rows[i - 1].t + w * (s.rows[i].t - s.rows[i - 1].t);
      x_stop = s.rows[i - 1].x_a + w * (s.rows[i].x_a - s.rows[i - 1].x_a);
      break;
    }
  ASSERT_FALSE(std::isnan(t_stop)) << "never stopped";
  expect_close("roll-to-stop deceleration e m g r/(I + m r^2)",
               -slope(s.rows, 0.05 * s.t_stop, 0.9 * s.t_stop, [](const PairLabRow& r) { return r.vx_a; }),
               s.decel);
  expect_close("roll-to-stop stop time v0/a", t_stop, s.t_stop);
  expect_close("roll-to-stop stop distance v0^2/(2a)", x_stop, s.d_stop);
  expect_close("roll-to-stop rest position after 1.25 t_stop", s.rows.back().x_a, s.d_stop);
  // Rolling holds: the slip only rings once at the start, when the moment jumps to its cap:
  // s'' = F_T/m_t + r M/I with m_t = m I/(I + m r^2), so |s'| <= (r e m g/I)/omega_t.
  const double I = s.body.I, k_s = 2e6, k_theta = 1.0;
  const double m_t = m * I / (I + m * s.r * s.r);
  const double slip_ring = s.r * s.e * m * s.g / I / std::sqrt(k_s / m_t);
  double worst_slip = 0.0, rocking = 0.0;
  for (const PairLabRow& r : s.rows) {
    worst_slip = std::max(worst_slip, std::abs(r.vx_a + s.r * r.omega_a));
    if (r.t > t_stop + 0.005) rocking = std::max(rocking, std::abs(r.vx_a));
  }
  expect_small("roll-to-stop slip |v + r omega| (rolls)", worst_slip, 1.01 * slip_ring);
  // Stopped, it rocks about the final rest state on the two springs of the stuck contact:
  // m x'' = -k_s (x + r theta), I theta'' = -r k_s (x + r theta) - k_theta theta, starting at
  // rest from theta = -e m g/k_theta (moment spring at its cap) and slip m a/k_s (the friction
  // that decelerated it). The slow mode (rolling about the contact point, ~1e-8 m of travel)
  // carries |v| = omega_L |q_L X_L| (docs s.4.3); the fast slip mode is damped by c_s before
  // the window opens (t > t_stop + 5 ms, decay e^-3.3 of an already 10x smaller part).
  {
    const double rr = s.r, kk = k_s, kt = k_theta;
    const double B = m * (kk * rr * rr + kt) + I * kk;
    const double wl2 = (B - std::sqrt(B * B - 4.0 * m * I * kk * kt)) / (2.0 * m * I);
    const double X = -kk * rr / (kk - m * wl2);  // mode shape (X, Theta = 1)
    const double theta0 = -s.e * m * s.g / kt, x0 = m * s.decel / kk - rr * theta0;
    const double q = (m * X * x0 + I * theta0) / (m * X * X + I);
    const double v_rock = std::sqrt(wl2) * std::abs(q * X);
    expect_close("roll-to-stop rocking |v| = omega_L |q_L X_L|", rocking, v_rock);
    // The rigid-rolling estimate r e m g/sqrt(k_theta (I + m r^2)) misses the tangential
    // spring's compliance (1.4% here) and is only printed.
    std::printf("  [closed-form] rigid-rolling rocking estimate %.6e (rel.err %.2e)\n",
                rr * s.e * m * s.g / std::sqrt(kt * (I + m * rr * rr)),
                rel_err(rocking, rr * s.e * m * s.g / std::sqrt(kt * (I + m * rr * rr))));
  }
  // While rolling: M_r = e F_N = e m g and F_T = -m a.
  expect_close("roll-to-stop M_r = e m g",
               mean_of(s.rows, 0.05 * s.t_stop, 0.9 * s.t_stop, [](const PairLabRow& r) { return r.m_r; }),
               s.e * m * s.g);
  expect_close("roll-to-stop F_T = -m a",
               mean_of(s.rows, 0.05 * s.t_stop, 0.9 * s.t_stop, [](const PairLabRow& r) { return r.f_t; }),
               -m * s.decel);
}

// =======================================================================================
// 5. A disk on an incline (gravity tilted by alpha; the wall stays y = 0).

namespace {
ContactParams incline_params() {
  ContactParams p = bare_linear(kKn);
  p.c_n = 0.4;
  p.k_s = 2e6;
  p.c_s = 0.4;
  p.mu_s = 0.5;
  p.k_theta = 1.0;
  p.c_theta = 0.0;
  p.rolling_eccentricity = 1e-4;  // e/r = 0.02 for r = 5 mm
  return p;
}
std::vector<PairLabRow> run_incline(const ContactParams& p, double tan_alpha, double t_end,
                                    bool disk_model, Inertia* body) {
  const double g = 9.81, alpha = std::atan(tan_alpha);
  Resting rest = resting_on_wall(p, 0.005, {g * std::sin(alpha), -g * std::cos(alpha)}, disk_model);
  *body = rest.body;
  rest.cfg.dt = 1e-6;
  rest.cfg.t_end = t_end;
  rest.cfg.every = 5;
  PairLab lab(rest.cfg);
  EXPECT_LT(lab.dt(), lab.stability().dt_critical);
  return lab.run_all();
}
}  // namespace

TEST(PairClosedFormIncline, Stays) {
  // tan(alpha) = 0.005 < e/r = 0.02 (and < mu): the moment and friction hold it. Holding
  // needs M_r = m g r sin(alpha), F_T = -m g sin(alpha). Light dashpots on the moment and
  // the slip (c_theta = 1e-4, c_s = 10) damp the start-up ringing; they do not enter the
  // static values.
  ContactParams p = incline_params();
  p.c_theta = 1e-4;
  p.c_s = 10.0;
  Inertia A;
  const double tan_alpha = 0.005, g = 9.81, r = 0.005, alpha = std::atan(tan_alpha);
  const double t_end = 0.02;
  const std::vector<PairLabRow> rows = run_incline(p, tan_alpha, t_end, false, &A);
  const double f_t = mean_of(rows, 0.5 * t_end, t_end, [](const PairLabRow& q) { return q.f_t; });
  const double m_r = mean_of(rows, 0.5 * t_end, t_end, [](const PairLabRow& q) { return q.m_r; });
  expect_close("incline stays F_T = -m g sin(alpha)", f_t, -A.m * g * std::sin(alpha));
  expect_close("incline stays M_r = m g r sin(alpha)", m_r, A.m * g * r * std::sin(alpha));
  // Had it rolled without rolling resistance it would have gone g sin(a)/(1+I/mr^2) t^2/2.
  const double free_roll = 0.5 * g * std::sin(alpha) / (1.0 + A.I / (A.m * r * r)) * t_end * t_end;
  expect_small("incline stays |x(t_end)|", rows.back().x_a, 1e-3 * free_roll);
  // It settles where the two springs hold it: slip m g sin/k_s, rotation -m g r sin/k_theta.
  expect_close("incline stays x = m g sin (1/k_s + r^2/k_theta)",
               mean_of(rows, 0.5 * t_end, t_end, [](const PairLabRow& q) { return q.x_a; }),
               A.m * g * std::sin(alpha) * (1.0 / p.k_s + r * r / p.k_theta));
}

TEST(PairClosedFormIncline, RollsWithMomentCap) {
  // e/r = 0.02 < tan(alpha) = 0.2 < ((1+k) mu - e/r)/k (k = I/(m r^2)): it rolls, with
  // a = g (sin a - (e/r) cos a)/(1 + k). Disk mass model (k = 1/2) for once. Its slip mode
  // (m_t = m/3 = 0.052 kg, omega_t = 6.2e3 rad/s) rings when gravity is switched on: c_s = 300
  // (half critical) damps it within 2 ms; the dashpot carries nothing in steady rolling.
  ContactParams p = incline_params();
  p.c_s = 300.0;
  Inertia A;
  const double tan_alpha = 0.2, g = 9.81, r = 0.005, alpha = std::atan(tan_alpha);
  const double t_end = 0.02;
  const std::vector<PairLabRow> rows = run_incline(p, tan_alpha, t_end, true, &A);
  const double k = A.I / (A.m * r * r), e_r = p.rolling_eccentricity / r;
  const double a = g * (std::sin(alpha) - e_r * std::cos(alpha)) / (1.0 + k);
  const double f_n = A.m * g * std::cos(alpha);
  auto vx = [](const PairLabRow& q) { return q.vx_a; };
  const double t0 = 0.25 * t_end;
  expect_close("incline rolls a = g(sin - e/r cos)/(1+k)", slope(rows, t0, t_end, vx), a);
  expect_close("incline rolls F_T = m a - m g sin",
               mean_of(rows, t0, t_end, [](const PairLabRow& q) { return q.f_t; }),
               A.m * a - A.m * g * std::sin(alpha));
  expect_close("incline rolls M_r = e F_N",
               mean_of(rows, t0, t_end, [](const PairLabRow& q) { return q.m_r; }),
               p.rolling_eccentricity * f_n);
  double worst_slip = 0.0;
  for (const PairLabRow& q : rows)
    if (q.t >= t0) worst_slip = std::max(worst_slip, std::abs(q.vx_a + r * q.omega_a));
  expect_small("incline rolls slip |v + r omega|", worst_slip, 1e-3 * std::abs(rows.back().vx_a));
}

TEST(PairClosedFormIncline, Slides) {
  // tan(alpha) = 2.5 > ((1+k) mu - e/r)/k = 1.7 (sphere, k = 0.4): it slides and spins up:
  // a = g (sin - mu cos), omega' = (e - mu r) m g cos / I.
  const ContactParams p = incline_params();
  Inertia A;
  const double tan_alpha = 2.5, g = 9.81, r = 0.005, alpha = std::atan(tan_alpha);
  const double t_end = 0.01;
  const std::vector<PairLabRow> rows = run_incline(p, tan_alpha, t_end, false, &A);
  const double mu = p.mu_s, e = p.rolling_eccentricity;
  const double a = g * (std::sin(alpha) - mu * std::cos(alpha));
  const double alpha_dot = (e - mu * r) * A.m * g * std::cos(alpha) / A.I;
  expect_close("incline slides a = g(sin - mu cos)",
               slope(rows, 0.1 * t_end, t_end, [](const PairLabRow& q) { return q.vx_a; }), a);
  expect_close("incline slides omega' = (e - mu r) m g cos/I",
               slope(rows, 0.1 * t_end, t_end, [](const PairLabRow& q) { return q.omega_a; }), alpha_dot);
  const double f_n = A.m * g * std::cos(alpha);
  expect_close("incline slides F_T = -mu F_N",
               mean_of(rows, 0.1 * t_end, t_end, [](const PairLabRow& q) { return q.f_t; }), -mu * f_n);
  expect_close("incline slides M_r = e F_N",
               mean_of(rows, 0.1 * t_end, t_end, [](const PairLabRow& q) { return q.m_r; }), e * f_n);
  const PairLabRow& last = rows.back();
  ASSERT_GT(last.vx_a + r * last.omega_a, 0.0) << "stopped sliding";
}

// =======================================================================================
// 6. The rolling force's momentum: torque mode conserves it, paper mode gains 2 F_r x.
// 7b. In paper mode the same pair shows the work it injects in the energy balance.

namespace {
// Equal spheres meet head-on along x (n = (-1, 0), x = (0, 1)) while counter-rotating
// (omega_A = -omega_B: no sliding, du_r = 2 r omega dt) and drifting together along x at V.
struct FreePair {
  std::vector<PairLabRow> rows;
  double m = 0, m_eff = 0, v0 = 0, V = 0, mu_r = 0, r = 0;
};
FreePair free_pair(RollingForceMode mode) {
  FreePair s;
  s.r = 0.005;
  s.v0 = 0.2;
  s.V = -1.0;
  s.m = sphere(s.r).m;
  s.m_eff = 0.5 * s.m;
  ContactParams p = bare_linear(kKn);
  p.k_s = 2e6;
  p.c_s = 0.4;
  p.mu_s = 0.5;
  p.k_r = 1e6;
  p.c_r = 0.4;
  p.mu_r = 0.05;
  p.rolling_force = mode;
  s.mu_r = p.mu_r;
  PairLabConfig cfg;
  cfg.r_a = cfg.r_b = s.r;
  cfg.contact = p;
  const double t_c = kPi * std::sqrt(s.m_eff / kKn);
  cfg.dt = t_c / 2000;
  cfg.position_a = {-s.r, 0.0};
  cfg.position_b = {s.r, 0.0};
  cfg.velocity_a = {0.5 * s.v0, s.V};
  cfg.velocity_b = {-0.5 * s.v0, s.V};
  cfg.omega_a = 200.0;
  cfg.omega_b = -200.0;
  cfg.t_end = 1.2 * t_c;
  PairLab lab(cfg);
  s.rows = lab.run_all();
  return s;
}
// Sum over steps of dt F_r x (x = n x e_z from the rows' positions), and of its power.
struct RollingForceSums {
  Vec2 impulse;        // sum dt F_r x, N s
  double work = 0.0;   // sum dt F_r x.(v_A + v_B), J
};
RollingForceSums rolling_force_sums(const std::vector<PairLabRow>& rows, double dt) {
  RollingForceSums s;
  for (const PairLabRow& q : rows) {
    if (q.f_r == 0.0) continue;
    const double dx = q.x_a - q.x_b, dy = q.y_a - q.y_b, d = std::hypot(dx, dy);
    const Vec2 x{dy / d, -dx / d};
    s.impulse = s.impulse + (dt * q.f_r) * x;
    s.work += dt * q.f_r * (x.x * (q.vx_a + q.vx_b) + x.y * (q.vy_a + q.vy_b));
  }
  return s;
}
}  // namespace

TEST(PairClosedFormMomentum, TorqueModeConservesMomentum) {
  const FreePair s = free_pair(RollingForceMode::torque);
  const PairLabRow& first = s.rows.front();
  double worst = 0.0;
  bool rolling_force_acted = false;
  for (const PairLabRow& q : s.rows) {
    worst = std::max(worst, std::hypot(s.m * (q.vx_a + q.vx_b - first.vx_a - first.vx_b),
                                       s.m * (q.vy_a + q.vy_b - first.vy_a - first.vy_b)));
    rolling_force_acted |= q.f_r != 0.0;
  }
  ASSERT_TRUE(rolling_force_acted);
  expect_small("torque mode |P - P0| (N s)", worst, 1e-13 * s.m * std::abs(s.V));
}

TEST(PairClosedFormMomentum, PaperModeGainsTwoFrX) {
  const FreePair s = free_pair(RollingForceMode::paper);
  const double dt = s.rows[1].t - s.rows[0].t;
  const PairLabRow& first = s.rows.front();
  const PairLabRow& last = s.rows.back();
  const Vec2 gain{s.m * (last.vx_a + last.vx_b - first.vx_a - first.vx_b),
                  s.m * (last.vy_a + last.vy_b - first.vy_a - first.vy_b)};
  const RollingForceSums sums = rolling_force_sums(s.rows, dt);
  // Rows carry velocities at whole steps (mean of the half steps), and the loads of that step:
  // the gain between two rows with the contact open at both is exactly sum dt 2 F_r x.
  expect_close("paper mode gain_y = sum 2 F_r x_y dt", gain.y, 2.0 * sums.impulse.y, 1e-9);
  expect_small("paper mode gain_x - sum 2 F_r x_x dt", gain.x - 2.0 * sums.impulse.x, 1e-9 * std::abs(gain.y));
  // Closed form: F_r capped at -mu_r F_N throughout, J_n = 2 m_eff v0 (undamped): gain
  // = -2 mu_r J_n along x = (0, 1).
  expect_close("paper mode gain = -2 mu_r J_n (closed form)", gain.y, -2.0 * s.mu_r * 2.0 * s.m_eff * s.v0);
  std::printf("  [closed-form] paper mode momentum gain %.6e N s = %.3f%% of the pair's |P0|\n", gain.y,
              100.0 * std::abs(gain.y) / (2.0 * s.m * std::abs(s.V)));
}

// =======================================================================================
// 7. Energy balance: kinetic + stored + dissipated - external - boundary stays constant.

TEST(PairClosedFormEnergy, HeadOnDampedImpactBalanceCloses) {
  // Disk-disk and wall, zeta = 0.2, 2000 steps per contact. The ledger books dashpot losses on
  // the step's lagged increment (c du^2/dt with du = v^{n-1/2} dt, as the paper's dashpot rate),
  // while the leapfrog's kinetic energy changes by F (du^n + du^{n+1})/2: the balance therefore
  // drifts at first order in dt by (docs/closed-forms.md, s.7)
  //     dB = 1/2 m_eff v0^2 gamma dt (1 + e^2),  gamma = c / (2 m_eff).
  // Checked: the final drift equals that term within 3%, and stays below 1e-3 KE0.
  for (int wall = 0; wall < 2; ++wall) {
    const HeadOn h = wall ? head_on_wall(0.2, 2000) : head_on_disks(0.2, 2000);
    const double ke0 = h.rows.front().kinetic;
    const ImpactClosedForm f = impact_closed_form(kKn, h.c, h.m_eff, h.v0);
    const std::string who = wall ? "wall" : "disk-disk";
    const double dt = f.t_unclipped / 2000;
    const double gamma = h.c / (2.0 * h.m_eff);
    const double e = h.e_measured;
    const double predicted = 0.5 * h.m_eff * h.v0 * h.v0 * gamma * dt * (1.0 + e * e);
    const double drift = balance(h.rows.back()) - balance(h.rows.front());
    expect_close(who + " damped balance drift = lagged-booking term", drift, predicted, 0.03);
    expect_small(who + " damped balance drift (max) / KE0", balance_drift_max(h.rows) / ke0, 1e-3);
    // Only the relative motion's energy 1/2 m_eff v0^2 is available to the dashpot.
    expect_close(who + " dissipated = 1/2 m_eff v0^2 (1 - e^2)", h.rows.back().dissipated,
                 0.5 * h.m_eff * h.v0 * h.v0 * (1.0 - f.restitution * f.restitution));
  }
}

TEST(PairClosedFormEnergy, BalanceDriftOrderOfConvergence) {
  // Undamped, the balance drift is the leapfrog's own O(dt^2); with a dashpot the lagged booking
  // makes it O(dt) (see HeadOnDampedImpactBalanceCloses). Halving dt must show exactly that.
  auto final_drift = [](double zeta, int steps) {
    const HeadOn h = head_on_wall(zeta, steps);
    return (balance(h.rows.back()) - balance(h.rows.front())) / h.rows.front().kinetic;
  };
  for (double zeta : {0.0, 0.2}) {
    const double d1 = final_drift(zeta, 1000), d2 = final_drift(zeta, 2000);
    const double order = std::log2(std::abs(d1 / d2));
    std::printf("  [closed-form] wall zeta %.1f: drift/KE0 %.3e (1000 steps), %.3e (2000): order %.2f\n",
                zeta, d1, d2, order);
    if (zeta == 0.0) EXPECT_GT(order, 1.8) << "undamped balance drift should be second order";
    else EXPECT_NEAR(order, 1.0, 0.1) << "damped balance drift should be first order";
  }
}

TEST(PairClosedFormEnergy, ObliqueSlidingBalanceCloses) {
  // The case of PairClosedFormOblique.WallSlidingThroughout (zeta = 0.2 normal dashpot and
  // Coulomb sliding, 2000 steps per contact). Both losses are booked on lagged increments, so
  // the balance closes to first order in dt: within 1e-3 KE0 here, and the ledger's dissipation
  // matches the kinetic energy actually lost within 5e-4 KE0.
  const ObliqueSliding s = oblique_wall_sliding();
  const double ke0 = s.rows.front().kinetic;
  const PairLabRow& last = s.rows.back();
  const double ke1 = 0.5 * s.body.m * (last.vx_a * last.vx_a + last.vy_a * last.vy_a) +
                     0.5 * s.body.I * last.omega_a * last.omega_a;
  expect_small("oblique sliding balance drift (max) / KE0", balance_drift_max(s.rows) / ke0, 1e-3);
  expect_small("oblique sliding dissipated - (KE0 - KE1), / KE0", (last.dissipated - (ke0 - ke1)) / ke0, 5e-4);
}

TEST(PairClosedFormEnergy, RollingToStopBalanceCloses) {
  // The cap's loss e m g |theta| = e m g d/r equals the rolling energy (m + I/r^2) v0^2/2.
  const RollToStop s = roll_to_stop();
  const double ke0 = 0.5 * (s.body.m + s.body.I / (s.r * s.r)) * s.v0 * s.v0;
  expect_small("roll-to-stop balance drift / KE0", balance_drift_max(s.rows) / ke0, 1e-5);
  expect_close("roll-to-stop dissipated = (m + I/r^2) v0^2/2", s.rows.back().dissipated, ke0);
}

TEST(PairClosedFormEnergy, TorqueModeFreePairBalanceCloses) {
  const FreePair s = free_pair(RollingForceMode::torque);
  const double ke0 = s.rows.front().kinetic;
  expect_small("torque mode free pair balance drift / KE0", balance_drift_max(s.rows) / ke0, 1e-5);
}

TEST(PairClosedFormEnergy, PaperModeInjectedWorkShowsInBalance) {
  // The paper-mode rolling force does work F_r x.(v_A + v_B) beyond what its spring books. The
  // ledger reports it as rolling_force_work; here it is the centre-of-mass kinetic energy change
  // W = V dP + dP^2/(4 m) with dP = -2 mu_r J_n (s.6). Computed independently from the recorded
  // f_r, it must equal the ledger's term; the balance without that term drifts by it, and the
  // full balance closes.
  const FreePair s = free_pair(RollingForceMode::paper);
  const double dt = s.rows[1].t - s.rows[0].t;
  const RollingForceSums sums = rolling_force_sums(s.rows, dt);
  const PairLabRow& first = s.rows.front();
  const PairLabRow& last = s.rows.back();
  const double ledger_work = last.rolling_force_work - first.rolling_force_work;
  const double drift_without = (last.balance + last.rolling_force_work) -
                               (first.balance + first.rolling_force_work);
  const double ke0 = first.kinetic;
  const double dP = -2.0 * s.mu_r * 2.0 * s.m_eff * s.v0;
  const double w_closed = s.V * dP + dP * dP / (4.0 * s.m);
  std::printf("  [closed-form] paper mode: injected work %.6e J (%.3f%% of KE0), ledger %.6e J, "
              "balance drift without it %.6e J\n",
              sums.work, 100.0 * sums.work / ke0, ledger_work, drift_without);
  expect_close("paper mode ledger rolling_force_work = injected work", ledger_work, sums.work, 1e-3);
  expect_close("paper mode balance drift without the term = injected work", drift_without,
               sums.work, 1e-3);
  expect_small("paper mode full balance drift / KE0", balance_drift_max(s.rows) / ke0, 1e-5);
  expect_close("paper mode injected work = V dP + dP^2/4m", sums.work, w_closed);
}
