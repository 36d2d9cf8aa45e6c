// The contact law as pure functions (MODEL.md section 3): normal force and its energy,
// the capped spring-dashpot shared by the sliding force, the rolling force and the rolling
// moment, and the whole law in its fixed order.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "contact_law.h"

using namespace rolldem;

namespace {

// Table I's stiffnesses with a chosen normal law and dashpots.
ContactParams table_one(NormalLaw law = NormalLaw::exponential) {
  ContactParams p;
  p.normal_law = law;
  return p;
}

// Reference energy of the normal spring, integral_0^u k_N(v) v dv, by composite 8-point
// Gauss-Legendre quadrature in long double (independent of the code's closed form and series).
long double quadrature_energy(NormalLaw law, long double k_n, long double u, long double s) {
  static const long double node[4] = {0.1834346424956498049394761423601839806668L,
                                      0.5255324099163289858177390491892463490420L,
                                      0.7966664774136267395915539364758304368372L,
                                      0.9602898564975362316835608685694729904283L};
  static const long double weight[4] = {0.3626837833783619829651504492771956121941L,
                                        0.3137066458778872873379622019866013132603L,
                                        0.2223810344533744705443559944262408844301L,
                                        0.1012285362903762591525313543099621901154L};
  auto integrand = [&](long double v) {
    return law == NormalLaw::linear ? k_n * v : k_n * v * std::exp(v / s);
  };
  const int panels = 256;
  const long double h = u / panels;
  long double sum = 0.0L;
  for (int p = 0; p < panels; ++p) {
    const long double mid = (p + 0.5L) * h, half = 0.5L * h;
    for (int k = 0; k < 4; ++k)
      sum += weight[k] * half * (integrand(mid - half * node[k]) + integrand(mid + half * node[k]));
  }
  return sum;
}

void expect_same_result(const ContactResult& a, const ContactResult& b) {
  EXPECT_EQ(a.loads.f_n, b.loads.f_n);
  EXPECT_EQ(a.loads.f_s, b.loads.f_s);
  EXPECT_EQ(a.loads.f_r, b.loads.f_r);
  EXPECT_EQ(a.loads.f_t, b.loads.f_t);
  EXPECT_EQ(a.loads.m_r, b.loads.m_r);
  EXPECT_EQ(a.loads.k_n_tangent, b.loads.k_n_tangent);
  EXPECT_EQ(a.loads.dissipated, b.loads.dissipated);
  EXPECT_EQ(a.loads.sliding, b.loads.sliding);
  EXPECT_EQ(a.history.f_s, b.history.f_s);
  EXPECT_EQ(a.history.f_r, b.history.f_r);
  EXPECT_EQ(a.history.m_s, b.history.m_s);
  EXPECT_EQ(a.history.u_n_prev, b.history.u_n_prev);
}

constexpr double kDt = 1e-6;       // s
constexpr double kRadiusSum = 0.01;  // two 5 mm grains, m

}  // namespace

// ---------------------------------------------------------------- normal force (eqs. 34-35)

TEST(NormalForce, LinearSpringPlusDashpot) {
  const NormalResult r = normal_force(NormalLaw::linear, 1e6, 2.0, 1e-5, 0.5e-5, 0.01, 1e-6);
  EXPECT_DOUBLE_EQ(r.f_n, 1e6 * 1e-5 + 2.0 * 0.5e-5 / 1e-6);
  EXPECT_DOUBLE_EQ(r.k_tangent, 1e6);
  EXPECT_DOUBLE_EQ(r.dissipated, 2.0 * 0.5e-5 * 0.5e-5 / 1e-6);
}

TEST(NormalForce, ExponentialSecantValueAndTangent) {
  const double k_n = 2.5e8, s = kRadiusSum;
  for (double u : {1e-9, 1e-6, 1e-4, 5e-4, 2e-3}) {
    const NormalResult r = normal_force(NormalLaw::exponential, k_n, 0.0, u, u, s, kDt);
    // Secant reading (MODEL.md): F = k_N(u) u with k_N = k_n exp(u / (r_A + r_B)).
    EXPECT_DOUBLE_EQ(r.f_n, k_n * std::exp(u / s) * u) << "u = " << u;
    // Tangent: dF/du by a central difference of the force itself.
    const double h = 1e-3 * u;
    const double fp = normal_force(NormalLaw::exponential, k_n, 0.0, u + h, u + h, s, kDt).f_n;
    const double fm = normal_force(NormalLaw::exponential, k_n, 0.0, u - h, u - h, s, kDt).f_n;
    EXPECT_NEAR(r.k_tangent, (fp - fm) / (2 * h), 1e-6 * r.k_tangent) << "u = " << u;
    EXPECT_EQ(r.dissipated, 0.0);
  }
  // Against the linear law the exponential one is stiffer by exp(u/s) exactly.
  const double u = 1e-3;
  EXPECT_DOUBLE_EQ(normal_force(NormalLaw::exponential, k_n, 0, u, u, s, kDt).f_n /
                       normal_force(NormalLaw::linear, k_n, 0, u, u, s, kDt).f_n,
                   std::exp(u / s));
}

TEST(NormalForce, PushesAApartAndVanishesWhenOpen) {
  for (NormalLaw law : {NormalLaw::linear, NormalLaw::exponential}) {
    EXPECT_GT(normal_force(law, 1e8, 0.4, 1e-6, 1e-6, kRadiusSum, kDt).f_n, 0.0);
    for (double u : {0.0, -1e-9, -1e-3}) {
      const NormalResult r = normal_force(law, 1e8, 0.4, u, -2e-3, kRadiusSum, kDt);
      EXPECT_EQ(r.f_n, 0.0);
      EXPECT_EQ(r.k_tangent, 0.0);
      EXPECT_EQ(r.dissipated, 0.0);
    }
    // Opening from a compressed state: the spring's energy is booked as lost.
    const NormalResult open = normal_force(law, 1e8, 0.4, -1e-7, 2e-6, kRadiusSum, kDt);
    EXPECT_EQ(open.f_n, 0.0);
    EXPECT_DOUBLE_EQ(open.dissipated, normal_spring_energy(law, 1e8, 2e-6, kRadiusSum));
  }
}

TEST(NormalForce, DashpotClippedAtZeroWhileSeparating) {
  const double k_n = 1e6, c_n = 2.0, dt = 1e-6;
  for (NormalLaw law : {NormalLaw::linear, NormalLaw::exponential}) {
    const double u_prev = 2e-5, u = 1e-5;  // separating: du = -1e-5 in one step
    const double spring = normal_force(law, k_n, 0.0, u, u, kRadiusSum, dt).f_n;
    ASSERT_LT(spring - c_n * (u_prev - u) / dt, 0.0) << "the dashpot must win for this test";
    const NormalResult r = normal_force(law, k_n, c_n, u, u_prev, kRadiusSum, dt);
    EXPECT_EQ(r.f_n, 0.0) << "no attraction from the dashpot";
    EXPECT_GT(r.k_tangent, 0.0);
    // The spring unloads transmitting nothing: all it released is lost.
    EXPECT_DOUBLE_EQ(r.dissipated, normal_spring_energy(law, k_n, u_prev, kRadiusSum) -
                                       normal_spring_energy(law, k_n, u, kRadiusSum));
    // A slower separation keeps a positive force: spring minus dashpot.
    const double u_slow = u_prev - 1e-12;
    const NormalResult slow = normal_force(law, k_n, c_n, u_slow, u_prev, kRadiusSum, dt);
    const double spring_slow = normal_force(law, k_n, 0.0, u_slow, u_slow, kRadiusSum, dt).f_n;
    EXPECT_NEAR(slow.f_n, spring_slow - c_n * 1e-12 / dt, 1e-12 * spring_slow);
    EXPECT_GT(slow.f_n, 0.0);
  }
}

// ---------------------------------------------------------------- normal spring energy

TEST(NormalSpringEnergy, LinearIsHalfKUSquared) {
  EXPECT_DOUBLE_EQ(normal_spring_energy(NormalLaw::linear, 5e6, 1e-4, kRadiusSum), 0.5 * 5e6 * 1e-8);
  EXPECT_EQ(normal_spring_energy(NormalLaw::linear, 5e6, 0.0, kRadiusSum), 0.0);
  EXPECT_EQ(normal_spring_energy(NormalLaw::linear, 5e6, -1e-4, kRadiusSum), 0.0);
  EXPECT_EQ(normal_spring_energy(NormalLaw::exponential, 5e6, -1e-4, kRadiusSum), 0.0);
}

TEST(NormalSpringEnergy, MatchesQuadratureOnBothBranches) {
  const double k_n = 2.5e8, s = kRadiusSum;
  // x = u/s below 0.05 takes the series, above it the closed form.
  for (double x : {1e-9, 1e-6, 1e-4, 1e-3, 0.01, 0.03, 0.0499, 0.05, 0.0501, 0.08, 0.2, 0.5, 1.0,
                   2.0}) {
    const double u = x * s;
    for (NormalLaw law : {NormalLaw::linear, NormalLaw::exponential}) {
      const double got = normal_spring_energy(law, k_n, u, s);
      const double want = static_cast<double>(quadrature_energy(law, k_n, u, s));
      EXPECT_NEAR(got, want, 1e-12 * want) << "x = " << x << (law == NormalLaw::linear ? " linear" : " exp");
    }
  }
}

TEST(NormalSpringEnergy, DerivativeIsTheSecantForce) {
  const double k_n = 2.5e8, s = kRadiusSum;
  for (double x : {1e-3, 0.02, 0.0495, 0.0505, 0.3}) {
    const double u = x * s, h = 1e-4 * u;
    const double dE = (normal_spring_energy(NormalLaw::exponential, k_n, u + h, s) -
                       normal_spring_energy(NormalLaw::exponential, k_n, u - h, s)) / (2 * h);
    const double f = normal_force(NormalLaw::exponential, k_n, 0.0, u, u, s, kDt).f_n;
    EXPECT_NEAR(dE, f, 1e-7 * f) << "x = " << x;
  }
}

TEST(NormalSpringEnergy, ContinuousAtTheSeriesSwitch) {
  const double k_n = 2.5e8, s = kRadiusSum;
  // The two neighbouring overlaps whose ratio u/s straddles 0.05.
  double below = 0.05 * s, above = 0.05 * s;
  while (below / s >= 0.05) below = std::nextafter(below, 0.0);
  while (above / s < 0.05) above = std::nextafter(above, 1.0);
  const double e_below = normal_spring_energy(NormalLaw::exponential, k_n, below, s);
  const double e_above = normal_spring_energy(NormalLaw::exponential, k_n, above, s);
  const double reference = static_cast<double>(quadrature_energy(NormalLaw::exponential, k_n, above, s));
  EXPECT_NEAR(e_below, e_above, 1e-12 * reference);
  EXPECT_NEAR(e_below, reference, 1e-12 * reference);
  EXPECT_NEAR(e_above, reference, 1e-12 * reference);
}

// ---------------------------------------------------------------- capped spring-dashpot

TEST(CappedSpringDashpot, UncappedIsIncrementalSpringPlusDashpot) {
  const SpringDashpot law{1e6, 0.5};
  const CappedResult r = capped_spring_dashpot(law, 3.0, 2e-7, 100.0, kDt);
  EXPECT_DOUBLE_EQ(r.spring, 3.0 - 1e6 * 2e-7);
  EXPECT_DOUBLE_EQ(r.value, 3.0 - 1e6 * 2e-7 - 0.5 * 2e-7 / kDt);
  EXPECT_FALSE(r.capped);
  EXPECT_DOUBLE_EQ(r.dissipated, 0.5 * 2e-7 * 2e-7 / kDt);
}

TEST(CappedSpringDashpot, IncrementGivesAnOpposingForce) {
  const SpringDashpot law{1e6, 0.5};
  for (double du : {1e-9, 1e-7}) {
    EXPECT_LT(capped_spring_dashpot(law, 0.0, du, 1e9, kDt).value, 0.0);
    EXPECT_GT(capped_spring_dashpot(law, 0.0, -du, 1e9, kDt).value, 0.0);
    EXPECT_LT(capped_spring_dashpot(law, 0.0, du, 1e9, kDt).spring, 0.0);
  }
}

TEST(CappedSpringDashpot, CapBindsAndSpringIsResetToTheCap) {
  const SpringDashpot law{1e6, 0.0};
  const double cap = 1.0;
  // Trial 0.5 - 1e6 * 3e-6 = -2.5: beyond the cap.
  const CappedResult r = capped_spring_dashpot(law, 0.5, 3e-6, cap, kDt);
  EXPECT_TRUE(r.capped);
  EXPECT_EQ(r.value, -cap);
  EXPECT_EQ(r.spring, -cap) << "no hidden over-stretch";
  // The next step starts from the capped value: no motion, the cap still acts, not binding.
  const CappedResult still = capped_spring_dashpot(law, r.spring, 0.0, cap, kDt);
  EXPECT_EQ(still.value, -cap);
  EXPECT_FALSE(still.capped);
  // A small reversal unloads at once from the cap (an over-stretched spring would not).
  const CappedResult back = capped_spring_dashpot(law, r.spring, -1e-7, cap, kDt);
  EXPECT_FALSE(back.capped);
  EXPECT_DOUBLE_EQ(back.value, -cap + 1e6 * 1e-7);
  // The other sign.
  const CappedResult neg = capped_spring_dashpot(law, -0.5, -3e-6, cap, kDt);
  EXPECT_EQ(neg.value, cap);
  EXPECT_EQ(neg.spring, cap);
}

TEST(CappedSpringDashpot, DashpotSitsInsideTheCap) {
  // Spring within the cap, spring + dashpot beyond it: the cap acts, the spring is kept.
  const SpringDashpot law{1e6, 10.0};
  const double cap = 1.0, du = 5e-7;  // spring -0.5, dashpot -5
  const CappedResult r = capped_spring_dashpot(law, 0.0, du, cap, kDt);
  EXPECT_TRUE(r.capped);
  EXPECT_EQ(r.value, -cap);
  EXPECT_DOUBLE_EQ(r.spring, -1e6 * du);
}

TEST(CappedSpringDashpot, DissipationBookkeeping) {
  // Pure Coulomb slip (no spring): the loss is cap |du|.
  {
    const CappedResult r = capped_spring_dashpot({0.0, 3.0}, 0.0, 2e-6, 0.7, kDt);
    EXPECT_TRUE(r.capped);
    EXPECT_DOUBLE_EQ(r.dissipated, 0.7 * 2e-6);
  }
  // Steady sliding with the spring already at the cap: again cap |du|, the spring keeps its energy.
  {
    const CappedResult r = capped_spring_dashpot({1e6, 0.0}, -0.7, 2e-6, 0.7, kDt);
    EXPECT_DOUBLE_EQ(r.dissipated, 0.7 * 2e-6);
    EXPECT_EQ(r.spring, -0.7);
  }
  // In general when capped: the work of the motion on the contact minus what the spring kept.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int capped = 0, free = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const SpringDashpot law{std::pow(10.0, 4 + 4 * (unit(rng) + 1) / 2),
                            (unit(rng) + 1) * 0.5 * std::pow(10.0, 2 * unit(rng))};
    const double cap = std::pow(10.0, 2 * unit(rng));
    const double spring = cap * unit(rng);  // a history always lies within its cap
    const double du = std::pow(10.0, -9 + 4 * (unit(rng) + 1) / 2) * (unit(rng) < 0 ? -1 : 1);
    const CappedResult r = capped_spring_dashpot(law, spring, du, cap, kDt);
    auto energy = [&](double f) { return 0.5 * f * f / law.k; };
    if (r.capped) {
      ++capped;
      const double expected = -r.value * du - (energy(r.spring) - energy(spring));
      EXPECT_NEAR(r.dissipated, expected, 1e-9 * (std::abs(r.value * du) + energy(spring)));
    } else {
      ++free;
      EXPECT_DOUBLE_EQ(r.dissipated, law.c * du * du / kDt);
    }
    EXPECT_GE(r.dissipated, -1e-12 * (std::abs(r.value * du) + energy(spring)))
        << "k " << law.k << " c " << law.c << " cap " << cap << " spring " << spring << " du " << du;
    EXPECT_LE(std::abs(r.value), cap);
    EXPECT_LE(std::abs(r.spring), cap);
  }
  EXPECT_GT(capped, 1000);
  EXPECT_GT(free, 1000);
}

// ---------------------------------------------------------------- the whole law

namespace {
// A closed contact with a steady overlap (no normal dashpot work).
ContactIncrements closed(double u_n, double du_s = 0, double du_r = 0, double dtheta_r = 0) {
  return {u_n, du_s, du_r, dtheta_r, kRadiusSum};
}
ContactHistory steady(double u_n) { return {0.0, 0.0, 0.0, u_n}; }
}  // namespace

TEST(ContactLaw, SignsOpposeEveryIncrement) {
  const ContactParams p = table_one();
  const double u = 1e-6;
  const ContactResult r = contact_law(p, closed(u, 1e-10, 2e-10, 3e-8), steady(u), kDt);
  EXPECT_GT(r.loads.f_n, 0.0);
  EXPECT_LT(r.loads.f_s, 0.0);
  EXPECT_LT(r.loads.f_r, 0.0);
  EXPECT_LT(r.loads.m_r, 0.0);
  EXPECT_EQ(r.loads.f_t, r.loads.f_s + r.loads.f_r);
  EXPECT_FALSE(r.loads.sliding);
  const ContactResult m = contact_law(p, closed(u, -1e-10, -2e-10, -3e-8), steady(u), kDt);
  EXPECT_DOUBLE_EQ(m.loads.f_s, -r.loads.f_s);
  EXPECT_DOUBLE_EQ(m.loads.f_r, -r.loads.f_r);
  EXPECT_DOUBLE_EQ(m.loads.m_r, -r.loads.m_r);
  // Values: incremental springs plus dashpots.
  EXPECT_DOUBLE_EQ(r.loads.f_s, -p.k_s * 1e-10 - p.c_s * 1e-10 / kDt);
  EXPECT_DOUBLE_EQ(r.loads.f_r, -p.k_r * 2e-10 - p.c_r * 2e-10 / kDt);
  EXPECT_DOUBLE_EQ(r.loads.m_r, -p.k_theta * 3e-8 - p.c_theta * 3e-8 / kDt);
  EXPECT_DOUBLE_EQ(r.history.f_s, -p.k_s * 1e-10);
  EXPECT_DOUBLE_EQ(r.history.f_r, -p.k_r * 2e-10);
  EXPECT_DOUBLE_EQ(r.history.m_s, -p.k_theta * 3e-8);
  EXPECT_EQ(r.history.u_n_prev, u);
}

TEST(ContactLaw, SlidingCap) {
  ContactParams p = table_one(NormalLaw::linear);
  p.c_s = 0.0;
  const double u = 1e-6, f_n = p.k_n * u + p.c_n * 0.0;
  for (double sign : {1.0, -1.0}) {
    const ContactResult r = contact_law(p, closed(u, sign * 1e-4), steady(u), kDt);
    EXPECT_TRUE(r.loads.sliding);
    EXPECT_DOUBLE_EQ(r.loads.f_n, f_n);
    EXPECT_DOUBLE_EQ(r.loads.f_s, -sign * p.mu_s * f_n);
    EXPECT_DOUBLE_EQ(r.history.f_s, -sign * p.mu_s * f_n) << "spring reset to the cap";
    // Next step, no further motion: the capped value acts, nothing over-stretched.
    const ContactResult next = contact_law(p, closed(u), r.history, kDt);
    EXPECT_DOUBLE_EQ(next.loads.f_s, -sign * p.mu_s * f_n);
    EXPECT_FALSE(next.loads.sliding);
  }
}

TEST(ContactLaw, RollingForceCap) {
  ContactParams p = table_one(NormalLaw::linear);
  p.c_r = 0.0;
  const double u = 1e-6, f_n = p.k_n * u;
  const ContactResult r = contact_law(p, closed(u, 0.0, 1e-3), steady(u), kDt);
  EXPECT_DOUBLE_EQ(r.loads.f_r, -p.mu_r * f_n);
  EXPECT_DOUBLE_EQ(r.history.f_r, -p.mu_r * f_n);
  EXPECT_EQ(r.loads.f_s, 0.0);
  const ContactResult next = contact_law(p, closed(u, 0.0, -1e-9), r.history, kDt);
  EXPECT_DOUBLE_EQ(next.loads.f_r, -p.mu_r * f_n + p.k_r * 1e-9);
}

TEST(ContactLaw, TotalTangentialCapScalesBothByOneFactor) {
  ContactParams p = table_one(NormalLaw::linear);
  p.c_s = p.c_r = 0.0;
  p.mu_s = 0.5;
  p.mu_r = 0.4;
  p.k_r = p.k_s;
  const double u = 1e-6, f_n = p.k_n * u;  // 250 N: caps 125 N (sliding and total), 100 N
  // F_s alone 0.4 F_N and F_r alone 0.3 F_N: each under its own cap, together 0.7 F_N.
  const double du_s = 0.4 * f_n / p.k_s, du_r = -0.3 * f_n / p.k_r;
  const ContactResult r = contact_law(p, closed(u, du_s, du_r), steady(u), kDt);
  EXPECT_TRUE(r.loads.sliding);
  EXPECT_NEAR(std::abs(r.loads.f_s) + std::abs(r.loads.f_r), p.mu_s * f_n, 1e-12 * f_n);
  EXPECT_NEAR(r.loads.f_s, -0.4 * f_n * 0.5 / 0.7, 1e-12 * f_n);
  EXPECT_NEAR(r.loads.f_r, 0.3 * f_n * 0.5 / 0.7, 1e-12 * f_n);
  EXPECT_NEAR(r.history.f_s, r.loads.f_s, 1e-12 * f_n) << "springs reset to what acts";
  EXPECT_NEAR(r.history.f_r, r.loads.f_r, 1e-12 * f_n);
  EXPECT_DOUBLE_EQ(r.loads.f_t, r.loads.f_s + r.loads.f_r);
  // Loss: work of the motion minus what the springs kept.
  const double kept = spring_energy(r.history.f_s, p.k_s) + spring_energy(r.history.f_r, p.k_r);
  EXPECT_NEAR(r.loads.dissipated, -r.loads.f_s * du_s - r.loads.f_r * du_r - kept, 1e-9 * kept);
  EXPECT_GT(r.loads.dissipated, 0.0);
}

TEST(ContactLaw, CapsHoldForRandomIncrementsAndHistories) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (NormalLaw law : {NormalLaw::linear, NormalLaw::exponential}) {
    ContactParams p = table_one(law);
    p.mu_r = 0.3;  // so that the total cap binds often
    ContactHistory h = steady(1e-6);
    int binding = 0;
    for (int step = 0; step < 20000; ++step) {
      const double u = 1e-6 * (1.0 + 0.5 * unit(rng));
      const ContactIncrements inc = closed(u, 1e-6 * unit(rng) * std::abs(unit(rng)),
                                           1e-6 * unit(rng) * std::abs(unit(rng)),
                                           1e-2 * unit(rng) * std::abs(unit(rng)));
      const ContactResult r = contact_law(p, inc, h, kDt);
      const double f_n = r.loads.f_n, tol = 1e-12 * f_n;
      ASSERT_GE(f_n, 0.0);
      EXPECT_LE(std::abs(r.loads.f_s), p.mu_s * f_n + tol);
      EXPECT_LE(std::abs(r.loads.f_r), p.mu_r * f_n + tol);
      EXPECT_LE(std::abs(r.loads.f_s) + std::abs(r.loads.f_r), p.mu_s * f_n + tol);
      EXPECT_LE(std::abs(r.loads.m_r), p.rolling_eccentricity * f_n + tol);
      // What is stored exceeds what may act by no more than the dashpot's part: the dashpot
      // sits inside the cap, so when F_N drops while a dashpot holds the acting value under
      // the cap, the spring keeps f* = F* + c du/dt (|f*| <= cap + |c du/dt|).
      const double d_s = std::abs(p.c_s * inc.du_s / kDt), d_r = std::abs(p.c_r * inc.du_r / kDt);
      const double d_m = std::abs(p.c_theta * inc.dtheta_r / kDt);
      EXPECT_LE(std::abs(r.history.f_s), p.mu_s * f_n + d_s + tol);
      EXPECT_LE(std::abs(r.history.f_r), p.mu_r * f_n + d_r + tol);
      EXPECT_LE(std::abs(r.history.f_s) + std::abs(r.history.f_r), p.mu_s * f_n + d_s + d_r + tol);
      EXPECT_LE(std::abs(r.history.m_s), p.rolling_eccentricity * f_n + d_m + tol);
      EXPECT_GE(r.loads.dissipated, -1e-12 * (std::abs(r.loads.f_t) * 1e-6 + 1e-12));
      binding += r.loads.sliding;
      h = r.history;
    }
    EXPECT_GT(binding, 1000);
  }
}

TEST(ContactLaw, RollingMomentCap) {
  ContactParams p = table_one(NormalLaw::linear);
  p.c_theta = 0.0;
  const double u = 1e-6, f_n = p.k_n * u, cap = p.rolling_eccentricity * f_n;
  const ContactResult r = contact_law(p, closed(u, 0, 0, -1.0), steady(u), kDt);
  EXPECT_DOUBLE_EQ(r.loads.m_r, cap);
  EXPECT_DOUBLE_EQ(r.history.m_s, cap);
  EXPECT_FALSE(r.loads.sliding) << "the moment cap is not sliding";
  const ContactResult next = contact_law(p, closed(u, 0, 0, 1e-6), r.history, kDt);
  EXPECT_DOUBLE_EQ(next.loads.m_r, cap - p.k_theta * 1e-6);
}

TEST(ContactLaw, HistoryClearedWhenTheContactOpens) {
  const ContactParams p = table_one();
  const ContactHistory h{-3.0, 0.2, -1e-3, 2e-6};
  for (double u : {0.0, -1e-8}) {
    const ContactResult r = contact_law(p, closed(u, 1e-7, 1e-7, 1e-5), h, kDt);
    EXPECT_EQ(r.history.f_s, 0.0);
    EXPECT_EQ(r.history.f_r, 0.0);
    EXPECT_EQ(r.history.m_s, 0.0);
    EXPECT_EQ(r.history.u_n_prev, u);
    EXPECT_EQ(r.loads.f_n, 0.0);
    EXPECT_EQ(r.loads.f_s, 0.0);
    EXPECT_EQ(r.loads.f_r, 0.0);
    EXPECT_EQ(r.loads.f_t, 0.0);
    EXPECT_EQ(r.loads.m_r, 0.0);
    // What the springs held is lost.
    EXPECT_DOUBLE_EQ(r.loads.dissipated,
                     normal_spring_energy(p.normal_law, p.k_n, 2e-6, kRadiusSum) +
                         spring_energy(-3.0, p.k_s) + spring_energy(0.2, p.k_r) +
                         spring_energy(-1e-3, p.k_theta));
  }
  // Reclosing starts from empty springs.
  const ContactResult reopened = contact_law(p, closed(-1e-8), h, kDt);
  const ContactResult reclosed = contact_law(p, closed(1e-7, 1e-9), reopened.history, kDt);
  EXPECT_DOUBLE_EQ(reclosed.history.f_s, -p.k_s * 1e-9);
}

TEST(ContactLaw, SteadySlidingDissipatesCapTimesSlip) {
  ContactParams p = table_one(NormalLaw::linear);
  p.c_n = 0.0;
  ContactHistory h = steady(1e-6);
  const double du = 1e-6, f_n = p.k_n * 1e-6;  // k_s du = 100 N a step, cap 125 N
  double last = 0.0;
  for (int step = 0; step < 10; ++step) {
    const ContactResult r = contact_law<ContactMechanisms{false, false}>(p, closed(1e-6, du), h, kDt);
    h = r.history;
    last = r.loads.dissipated;
  }
  EXPECT_DOUBLE_EQ(last, p.mu_s * f_n * du);
}

TEST(ContactLaw, SwitchedOffMechanismsGiveTheSameNumbersAsZeroCoefficients) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (NormalLaw law : {NormalLaw::linear, NormalLaw::exponential}) {
    ContactParams none = table_one(law);
    none.k_r = none.c_r = none.mu_r = 0.0;
    none.k_theta = none.c_theta = none.rolling_eccentricity = 0.0;
    ContactParams force_only = table_one(law);
    force_only.k_theta = force_only.c_theta = force_only.rolling_eccentricity = 0.0;
    ContactParams moment_only = table_one(law);
    moment_only.k_r = moment_only.c_r = moment_only.mu_r = 0.0;
    ContactHistory h_none{}, h_force{}, h_moment{};
    h_none.u_n_prev = h_force.u_n_prev = h_moment.u_n_prev = 1e-6;
    int rolling_force_acted = 0, rolling_moment_acted = 0, slid = 0, opened = 0;
    for (int step = 0; step < 3000; ++step) {
      // Mostly closed, sometimes open; increments from sticking to sliding.
      const double u = 1e-6 * (0.8 + unit(rng));
      const ContactIncrements inc{u, 2e-7 * unit(rng) * std::abs(unit(rng)),
                                  2e-7 * unit(rng) * std::abs(unit(rng)),
                                  1e-4 * unit(rng) * std::abs(unit(rng)), kRadiusSum};
      const ContactResult a = contact_law<ContactMechanisms{false, false}>(none, inc, h_none, kDt);
      const ContactResult b = contact_law<ContactMechanisms{true, true}>(none, inc, h_none, kDt);
      expect_same_result(a, b);
      const ContactResult c = contact_law<ContactMechanisms{true, false}>(force_only, inc, h_force, kDt);
      const ContactResult d = contact_law<ContactMechanisms{true, true}>(force_only, inc, h_force, kDt);
      expect_same_result(c, d);
      const ContactResult e = contact_law<ContactMechanisms{false, true}>(moment_only, inc, h_moment, kDt);
      const ContactResult f = contact_law<ContactMechanisms{true, true}>(moment_only, inc, h_moment, kDt);
      expect_same_result(e, f);
      if (testing::Test::HasFailure()) {
        ADD_FAILURE() << "first difference at step " << step;
        return;
      }
      h_none = a.history;
      h_force = c.history;
      h_moment = e.history;
      rolling_force_acted += c.loads.f_r != 0.0;
      rolling_moment_acted += e.loads.m_r != 0.0;
      slid += a.loads.sliding;
      opened += u <= 0.0;
    }
    // The runs did exercise the law: the present mechanisms acted, caps bound, contacts opened.
    EXPECT_GT(rolling_force_acted, 1000);
    EXPECT_GT(rolling_moment_acted, 1000);
    EXPECT_GT(slid, 100);
    EXPECT_GT(opened, 100);
  }
}
