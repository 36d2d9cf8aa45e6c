// The force pass's SIMD fast path (src/contact_batch.h) against the scalar functions it
// replaces, lane by lane and bit for bit, on random two-disk contacts: every build this CPU
// runs, every mechanism set, both rolling-force modes and both normal laws.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>

#include "contact_batch.h"
#include "force_pass.h"

using namespace rolldem;

namespace {

std::uint64_t bits(double v) {
  std::uint64_t u;
  std::memcpy(&u, &v, sizeof u);
  return u;
}

// A random contact of two grains about 5 mm in radius: overlap ratios u_n / (r_A + r_B) from
// -0.01 (apart) to 0.06 (beyond exp_small's series), spins and velocities of a shaken panel,
// histories up to twice their caps, some first met (NaN), some just opened, some walls.
void random_lane(std::mt19937_64& rng, BatchInput& in, std::size_t l, double k_n) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0), fraction(0.0, 1.0);
  const double r_a = 0.005 * (1.0 + 0.02 * unit(rng)), r_b = 0.005 * (1.0 + 0.02 * unit(rng));
  const double ratio = -0.01 + 0.07 * fraction(rng);
  const double d = (r_a + r_b) * (1.0 - ratio);
  const double angle = 3.14159 * unit(rng);
  in.ax[l] = 0.1 * unit(rng);
  in.ay[l] = 0.1 * unit(rng);
  in.bx[l] = in.ax[l] - d * std::cos(angle);
  in.by[l] = in.ay[l] - d * std::sin(angle);
  in.ar[l] = r_a;
  in.br[l] = r_b;
  in.avx[l] = unit(rng);
  in.avy[l] = unit(rng);
  in.aomega[l] = 300.0 * unit(rng);
  in.bvx[l] = unit(rng);
  in.bvy[l] = unit(rng);
  in.bomega[l] = 300.0 * unit(rng);
  const double cap = 0.5 * k_n * std::abs(ratio) * (r_a + r_b);
  in.h_f_s[l] = 2.0 * cap * unit(rng);
  in.h_f_r[l] = 0.2 * cap * unit(rng);
  in.h_m_s[l] = 2e-4 * cap * unit(rng);
  const double pick = fraction(rng);
  in.h_u_n_prev[l] = pick < 0.05   ? std::numeric_limits<double>::quiet_NaN()
                     : pick < 0.1  ? 1e-6 * fraction(rng)  // closed last step
                                   : (ratio + 1e-4 * unit(rng)) * (r_a + r_b);
  in.wall[l] = fraction(rng) < 0.05;
}

struct Tally {
  int fast = 0, apart = 0, scalar = 0, sliding = 0, total_cap = 0;
};

// Compares lane l of the kernel's output with the scalar path's (force_pass.cpp's scalar_contact
// for a grain pair), and counts what kind of lane it was.
template <ContactMechanisms M>
void check_lane(const BatchInput& in, const ContactBatch& out, std::size_t l,
                const ContactParams& p, double dt, Tally& tally) {
  SCOPED_TRACE("lane " + std::to_string(l));
  const DiskMotion a{{in.ax[l], in.ay[l]}, {in.avx[l] * dt, in.avy[l] * dt}, in.aomega[l] * dt,
                     in.ar[l]};
  const DiskMotion b{{in.bx[l], in.by[l]}, {in.bvx[l] * dt, in.bvy[l] * dt}, in.bomega[l] * dt,
                     in.br[l]};
  const std::int64_t status = out.status[l];
  if (in.wall[l]) {
    EXPECT_EQ(status, ContactBatch::scalar) << "a wall goes to the scalar law";
    ++tally.scalar;
    return;
  }
  const Vec2 branch = a.centre - b.centre;
  const double reach = a.r + b.r;
  ContactHistory h{in.h_f_s[l], in.h_f_r[l], in.h_m_s[l], in.h_u_n_prev[l]};
  if (dot(branch, branch) >= reach * reach && !(h.u_n_prev > 0.0)) {
    EXPECT_EQ(status, ContactBatch::apart);
    ++tally.apart;
    return;
  }
  const ContactFrame frame = disk_disk_frame(a, b);
  const ContactResult result = contact_law<M>(p, frame.inc, h, dt);
  const bool first_met = std::isnan(h.u_n_prev);
  const double ratio = frame.inc.u_n / frame.inc.radius_sum;
  const bool regular = !first_met && frame.inc.u_n > 0.0 && result.loads.f_n > 0.0 &&
                       (p.normal_law == NormalLaw::linear || ratio < 0.05);
  if (!regular) {
    EXPECT_EQ(status, ContactBatch::scalar);
    ++tally.scalar;
    return;
  }
  ASSERT_EQ(status, ContactBatch::fast);
  ++tally.fast;
  tally.sliding += result.loads.sliding;
  tally.total_cap += std::abs(result.loads.f_s) + std::abs(result.loads.f_r) >=
                     p.mu_s * result.loads.f_n * (1.0 - 1e-12);
  EXPECT_EQ(out.sliding[l] != 0, result.loads.sliding);
  EXPECT_EQ(bits(out.f_s[l]), bits(result.history.f_s));
  EXPECT_EQ(bits(out.f_r[l]), bits(result.history.f_r));
  EXPECT_EQ(bits(out.m_s[l]), bits(result.history.m_s));
  EXPECT_EQ(bits(out.u_n[l]), bits(result.history.u_n_prev));
  EXPECT_EQ(bits(out.dissipated[l]), bits(result.loads.dissipated));
  if constexpr (M.rolling_force) {
    const double work =
        rolling_force_excess_work(frame, a, b, false, result.loads.f_r, p.rolling_force);
    EXPECT_EQ(bits(out.rolling_work[l]), bits(work));
  }
  const PairLoads loads = distribute_loads(frame, a.r, b.r, result.loads, p.rolling_force);
  EXPECT_EQ(bits(out.fa_x[l]), bits(loads.force_a.x));
  EXPECT_EQ(bits(out.fa_y[l]), bits(loads.force_a.y));
  EXPECT_EQ(bits(out.moment_a[l]), bits(loads.moment_a));
  EXPECT_EQ(bits(out.fb_x[l]), bits(loads.force_b.x));
  EXPECT_EQ(bits(out.fb_y[l]), bits(loads.force_b.y));
  EXPECT_EQ(bits(out.moment_b[l]), bits(loads.moment_b));
}

template <ContactMechanisms M>
void check_level(SimdLevel level, const ContactParams& p) {
  const double dt = 2e-7;
  std::mt19937_64 rng(17);
  Tally tally;
  for (int batch = 0; batch < 200; ++batch) {
    BatchInput in;
    ContactBatch out;
    // Full batches and short ones (a block's last batch).
    const std::size_t n = batch % 5 == 4 ? 1 + batch % ContactBatch::kLanes : ContactBatch::kLanes;
    for (std::size_t l = 0; l < n; ++l) random_lane(rng, in, l, p.k_n);
    contact_batch(in, n, out, p, M, dt, level);
    for (std::size_t l = 0; l < n; ++l) check_lane<M>(in, out, l, p, dt, tally);
    if (::testing::Test::HasFailure()) return;
  }
  // Each kind of lane occurs, and most are fast: the comparison is not vacuous.
  EXPECT_GT(tally.fast, 1500);
  EXPECT_GT(tally.apart, 100);
  EXPECT_GT(tally.scalar, 200);
  EXPECT_GT(tally.sliding, 200);
  if (M.rolling_force) {
    EXPECT_GT(tally.total_cap, 50);
  }
}

}  // namespace

TEST(ContactBatch, LanesEqualTheScalarPathBitForBit) {
  ContactParams torque_linear;
  torque_linear.rolling_force = RollingForceMode::torque;
  torque_linear.normal_law = NormalLaw::linear;
  ContactParams paper_linear;
  paper_linear.normal_law = NormalLaw::linear;
  ContactParams torque_exponential;
  torque_exponential.rolling_force = RollingForceMode::torque;
  int levels_run = 0;
  for (SimdLevel level : {SimdLevel::baseline, SimdLevel::avx2, SimdLevel::avx512}) {
    if (!simd_level_supported(level)) continue;
    ++levels_run;
    SCOPED_TRACE(simd_level_name(level));
    for (const ContactParams& p :
         {ContactParams{}, torque_linear, paper_linear, torque_exponential}) {
      SCOPED_TRACE(std::string(p.normal_law == NormalLaw::linear ? "linear, " : "exponential, ") +
                   (p.rolling_force == RollingForceMode::paper ? "paper" : "torque"));
      check_level<ContactMechanisms{true, true}>(level, p);
      check_level<ContactMechanisms{true, false}>(level, p);
      check_level<ContactMechanisms{false, true}>(level, p);
      check_level<ContactMechanisms{false, false}>(level, p);
    }
  }
  EXPECT_GE(levels_run, 1);
}

TEST(ContactBatch, LevelsResolveToWhatTheCpuRuns) {
  const SimdLevel best = resolve_simd_level(SimdLevel::best);
  EXPECT_NE(best, SimdLevel::best);
  EXPECT_NE(best, SimdLevel::scalar);
  EXPECT_TRUE(simd_level_supported(best));
  EXPECT_EQ(resolve_simd_level(SimdLevel::scalar), SimdLevel::scalar);
  EXPECT_TRUE(simd_level_supported(SimdLevel::baseline));
  if (simd_level_supported(SimdLevel::avx512)) {
    EXPECT_EQ(best, SimdLevel::avx512);
  }
}

TEST(ContactBatch, ExpSeriesWithinAnUlpOfExp) {
  // exp_small's long series replaces std::exp on [1e-3, 0.05) (the lanes cannot call it).
  double worst = 0.0;
  for (int k = 0; k <= 10000; ++k) {
    const double x = 1e-3 + (0.05 - 1e-3) * k / 10000.0;
    const double want = std::exp(x);
    worst = std::max(worst, std::abs(exp_small(x) - want) / want);
  }
  EXPECT_LE(worst, std::numeric_limits<double>::epsilon());
  EXPECT_EQ(exp_small(0.07), std::exp(0.07));
}
