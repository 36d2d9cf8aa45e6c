// Inline body of contact_law<>: kept in a header so the force pass can inline it.
#pragma once

#include <algorithm>
#include <cmath>

namespace rolldem {

// Energy stored in a linear spring holding force f: f^2 / (2k), J. Zero for k = 0.
// f^2 (1/2k): the reciprocal depends on the parameters alone, so a loop over contacts takes it
// once (the force pass's SIMD lanes multiply instead of dividing).
inline double spring_energy(double f, double k) { return k > 0.0 ? f * f * (0.5 / k) : 0.0; }

namespace detail {

// exp(x) for the overlaps of the exponential law (x = u_N/(r_A+r_B)), by its Taylor series to
// x^8 below 0.05 (the omitted x^9/9! below 6e-18, 1/20 of an ulp; within 0.57 ulp of exp,
// sampled); below 0.1 as exp(x/2)^2 = 1 + t (2 + t) with t = exp(x/2) - 1 by the same series
// less its 1, so that only the last addition rounds at the scale of 1 (within 0.72 ulp, 95%
// correctly rounded; std::exp: 0.50); std::exp beyond. The series are what the SIMD lanes of
// the force pass evaluate (contact_batch.cpp), one tail a lane; std::exp is left to the scalar
// path. Loaded to 5-10% overlaps, the main job's panel has 6% of its contacts there
// (docs/benchmarks.md, session 14).
inline constexpr double kExpSeriesEnd = 0.05;
inline constexpr double kExpHalvedSeriesEnd = 0.1;
// exp(x) - 1 to x^8, for x < kExpSeriesEnd: x (c0 + c1 x + ... + c7 x^7), c_k = 1/(k+1)!, in
// Estrin's order (pairs, then pairs of pairs by x^2, then by x^4): 7 operations deep instead of
// Horner's 15, on the lanes' longest chain (overlap -> stiffness -> force -> caps -> loads).
inline double exp_tail(double x) {
  const double x2 = x * x;
  const double low = (1.0 + 0.5 * x) + (1.0 / 6.0 + (1.0 / 24.0) * x) * x2;
  const double high = (1.0 / 120.0 + (1.0 / 720.0) * x) + (1.0 / 5040.0 + (1.0 / 40320.0) * x) * x2;
  return x * (low + high * (x2 * x2));
}
// exp(x) from t = exp_tail(x) (x < kExpSeriesEnd: factor 1) or t = exp_tail(x / 2)
// (kExpSeriesEnd <= x < kExpHalvedSeriesEnd: factor 2 + t).
inline double exp_from_tail(double t, double factor) { return 1.0 + t * factor; }
inline double exp_small(double x) {
  if (x < kExpSeriesEnd) return exp_from_tail(exp_tail(x), 1.0);
  if (x < kExpHalvedSeriesEnd) {
    const double t = exp_tail(0.5 * x);
    return exp_from_tail(t, 2.0 + t);
  }
  return std::exp(x);
}

// After a cap has changed what acts, the step's loss is the work the relative motion did on
// the contact minus what the spring kept: D = -F du - (E(f_new) - E(f_old)).
inline double capped_loss(double acting, double increment, double spring_old,
                          double spring_new, double k) {
  return -acting * increment - (spring_energy(spring_new, k) - spring_energy(spring_old, k));
}

}  // namespace detail

using detail::exp_small;

inline NormalResult normal_force(NormalLaw law, double k_n, double c_n, double u_n, double u_n_prev,
                          double radius_sum, double dt) {
  NormalResult out;
  if (u_n <= 0.0) {
    // Opening: a spring still compressed at the previous step lets its energy go unused.
    if (u_n_prev > 0.0) out.dissipated = normal_spring_energy(law, k_n, u_n_prev, radius_sum);
    return out;
  }
  double k_secant = k_n;
  out.k_tangent = k_n;
  if (law == NormalLaw::exponential) {
    // Eq. 35: k_N = k_N0 exp(u/s), s = r_A + r_B; tangent d(k_N u)/du = k_N (1 + u/s).
    const double ratio = u_n / radius_sum;
    k_secant = k_n * exp_small(ratio);
    out.k_tangent = k_secant * (1.0 + ratio);
  }
  const double du = u_n - u_n_prev;
  const double spring = k_secant * u_n;
  const double damping = c_n * du * (1.0 / dt);  // 1/dt: hoisted out of the force pass's loop
  const double trial = spring + damping;         // eq. 34
  if (trial >= 0.0) {
    out.f_n = trial;
    out.dissipated = damping * du;
  } else {
    // Clipped at zero (MODEL.md decision): the spring unloads transmitting nothing.
    out.dissipated = normal_spring_energy(law, k_n, std::max(u_n_prev, 0.0), radius_sum) -
                     normal_spring_energy(law, k_n, u_n, radius_sum);
  }
  return out;
}

namespace detail {
// capped_spring_dashpot with 1/dt precomputed (the force pass calls it four times a contact).
inline CappedResult capped_spring_dashpot_inv(SpringDashpot law, double spring, double increment,
                                              double cap, double inv_dt) {
  const double trial_spring = spring - law.k * increment;
  const double damping = law.c * increment * inv_dt;
  const double trial = trial_spring - damping;
  CappedResult out;
  if (std::abs(trial) <= cap) {
    out.value = trial;
    out.spring = trial_spring;
    out.dissipated = damping * increment;  // dashpot power x dt
    return out;
  }
  out.capped = true;
  out.value = std::copysign(cap, trial);
  out.spring = std::clamp(trial_spring, -cap, cap);
  // Where the spring followed its law (not clamped), (s_new^2 - s_old^2)/2k = -du (s_old +
  // s_new)/2 exactly: the same loss without a division in the hot path.
  const double spring_energy_change =
      out.spring == trial_spring
          ? -0.5 * increment * (spring + trial_spring)
          : spring_energy(out.spring, law.k) - spring_energy(spring, law.k);
  out.dissipated = -out.value * increment - spring_energy_change;
  return out;
}
}  // namespace detail

namespace detail {
// The sliding and rolling forces of one contact after their own caps (eqs. 20-22), and their cost.
struct TangentialForces {
  double f_s = 0.0, f_r = 0.0;            // acting, N
  double spring_s = 0.0, spring_r = 0.0;  // new springs, N
  double dissipated = 0.0;                // J this step
  bool capped = false;                    // the sliding or the total cap binds
};

// Total tangential cap, eqs. 26-27, read for both bodies at once: A sees F_s + F_r and B (its own
// frame) F_s - F_r, so the binding total is |F_s| + |F_r| <= cap = mu_s F_N. Both springs are
// scaled by the same factor (MODEL.md decision), symmetric under A <-> B. du_s, du_r: the step's
// increments (m); spring_s_old, spring_r_old: the springs before the step (N); k_s, k_r: N/m.
inline void total_tangential_cap(TangentialForces& t, double cap, double du_s, double du_r,
                                 double spring_s_old, double spring_r_old, double k_s, double k_r) {
  const double total = std::abs(t.f_s) + std::abs(t.f_r);
  if (!(total > cap)) return;
  const double factor = total > 0.0 ? cap / total : 0.0;
  t.f_s *= factor;
  t.f_r *= factor;
  t.spring_s *= factor;
  t.spring_r *= factor;
  t.dissipated = capped_loss(t.f_s, du_s, spring_s_old, t.spring_s, k_s) +
                 capped_loss(t.f_r, du_r, spring_r_old, t.spring_r, k_r);
  t.capped = true;
}
}  // namespace detail

inline CappedResult capped_spring_dashpot(SpringDashpot law, double spring, double increment,
                                          double cap, double dt) {
  return detail::capped_spring_dashpot_inv(law, spring, increment, cap, 1.0 / dt);
}

template <ContactMechanisms M>
[[gnu::always_inline]] inline ContactResult contact_law(const ContactParams& p, const ContactIncrements& inc,
                          const ContactHistory& h, double dt) {
  ContactResult out;
  out.history.u_n_prev = inc.u_n;
  const NormalResult normal =
      normal_force(p.normal_law, p.k_n, p.c_n, inc.u_n, h.u_n_prev, inc.radius_sum, dt);
  ContactLoads& loads = out.loads;
  loads.f_n = normal.f_n;
  loads.k_n_tangent = normal.k_tangent;
  loads.dissipated = normal.dissipated;
  if (inc.u_n <= 0.0) {
    // Contact open: history cleared; what the springs held is lost (MODEL.md section 3).
    loads.dissipated += spring_energy(h.f_s, p.k_s);
    if constexpr (M.rolling_force) loads.dissipated += spring_energy(h.f_r, p.k_r);
    if constexpr (M.rolling_moment) loads.dissipated += spring_energy(h.m_s, p.k_theta);
    return out;
  }

  // Sliding force, eqs. 20-22: |F_s| <= mu_s F_N.
  const double inv_dt = 1.0 / dt;
  const CappedResult slide = detail::capped_spring_dashpot_inv({p.k_s, p.c_s}, h.f_s, inc.du_s,
                                                               p.mu_s * normal.f_n, inv_dt);
  detail::TangentialForces t{slide.value, 0.0, slide.spring, 0.0, slide.dissipated, slide.capped};

  if constexpr (M.rolling_force) {
    // Rolling friction force, eqs. 20-22: |F_r| <= mu_r F_N.
    const CappedResult roll = detail::capped_spring_dashpot_inv({p.k_r, p.c_r}, h.f_r, inc.du_r,
                                                                p.mu_r * normal.f_n, inv_dt);
    t.f_r = roll.value;
    t.spring_r = roll.spring;
    t.dissipated += roll.dissipated;
    detail::total_tangential_cap(t, p.mu_s * normal.f_n, inc.du_s, inc.du_r, h.f_s, h.f_r, p.k_s,
                                 p.k_r);
  }
  loads.f_s = t.f_s;
  loads.f_r = t.f_r;
  loads.f_t = t.f_s + t.f_r;
  loads.sliding = t.capped;  // the sliding or the total cap binds (not the rolling cap alone)
  loads.dissipated += t.dissipated;
  out.history.f_s = t.spring_s;
  out.history.f_r = t.spring_r;

  if constexpr (M.rolling_moment) {
    // Rolling resistance moment, eqs. 23-25: |M_r| <= e F_N.
    const CappedResult moment = detail::capped_spring_dashpot_inv(
        {p.k_theta, p.c_theta}, h.m_s, inc.dtheta_r, p.rolling_eccentricity * normal.f_n, inv_dt);
    loads.m_r = moment.value;
    loads.dissipated += moment.dissipated;
    out.history.m_s = moment.spring;
  }
  return out;
}

}  // namespace rolldem
