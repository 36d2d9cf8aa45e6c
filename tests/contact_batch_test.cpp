// The force pass's SIMD fast path (src/contact_batch.h) against the scalar functions it
// replaces, lane by lane and bit for bit, on random two-disk contacts: every build this CPU
// runs, every mechanism set, both rolling-force modes and both normal laws, with the sliding
// branches and without.
#include "contact_batch.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "contact_store.h"
#include "force_pass.h"
#include "grain_records.h"
#include "state_digest.h"

using namespace rolldem;
using rolldem::testing_support::bits;

namespace {

// A batch's contacts and grains (their records, grain_records.h): contact l joins grains
// keys[l].a and keys[l].b (or a wall).
struct Lanes : GrainRecordFields {
  PairList keys;
  ContactHistories history;  // the kernel writes it in place
  BatchInput input() {
    return {keys.data(),        history.f_s.data(),      history.f_r.data(),
            history.m_s.data(), history.u_n_prev.data(), records.data()};
  }
};

// A grain at rest position (x, y) of radius r, with the velocities and spin of a shaken panel.
std::uint32_t add_grain(std::mt19937_64& rng, Lanes& lanes, double x, double y, double r) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double vx = unit(rng), vy = unit(rng), omega = 300.0 * unit(rng);
  // theta and m, which the kernel does not read, as values it would notice.
  const double record[kGrainRecordDoubles] = {x, y, vx, vy, omega, r, 1e300, -1e300};
  lanes.records.insert(lanes.records.end(), record, record + kGrainRecordDoubles);
  lanes.point_fields();
  return static_cast<std::uint32_t>(lanes.x.size() - 1);
}

// A grain about 5 mm in radius somewhere in a 0.2 m square.
std::uint32_t add_random_grain(std::mt19937_64& rng, Lanes& lanes) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double x = 0.1 * unit(rng), y = 0.1 * unit(rng), r = 0.005 * (1.0 + 0.02 * unit(rng));
  return add_grain(rng, lanes, x, y, r);
}

// A random contact of two grains about 5 mm in radius: overlap ratios u_n / (r_A + r_B) from
// -0.01 (apart) to 0.12 (beyond exp_small's series), spins and velocities of a shaken panel,
// histories up to twice their caps, some first met (NaN), some just opened, some walls. A is
// the grain `shared_a` when given (several contacts on one grain), else a new one.
void add_random_contact(std::mt19937_64& rng, Lanes& lanes, double k_n,
                        std::optional<std::uint32_t> shared_a = std::nullopt) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0), fraction(0.0, 1.0);
  const std::uint32_t a = shared_a ? *shared_a : add_random_grain(rng, lanes);
  const double r_a = lanes.r[a], r_b = 0.005 * (1.0 + 0.02 * unit(rng));
  const double ratio = -0.01 + 0.13 * fraction(rng);
  const double d = (r_a + r_b) * (1.0 - ratio);
  const double angle = 3.14159 * unit(rng);
  const double ax = lanes.x[a], ay = lanes.y[a];
  const std::uint32_t b =
      add_grain(rng, lanes, ax - d * std::cos(angle), ay - d * std::sin(angle), r_b);
  lanes.keys.push_back({a, fraction(rng) < 0.05 ? PairKey::wall_bit : b});
  const double cap = 0.5 * k_n * std::abs(ratio) * (r_a + r_b);
  const double pick = fraction(rng);
  const double u_n_prev = pick < 0.05  ? std::numeric_limits<double>::quiet_NaN()
                          : pick < 0.1 ? 1e-6 * fraction(rng)  // closed last step
                                       : (ratio + 1e-4 * unit(rng)) * (r_a + r_b);
  lanes.history.push_back(
      {2.0 * cap * unit(rng), 0.2 * cap * unit(rng), 2e-4 * cap * unit(rng), u_n_prev});
}

struct Tally {
  int fast = 0, apart = 0, scalar = 0, sliding = 0, total_cap = 0;
  int sliding_to_scalar = 0;  // lanes that slide, left to the scalar law by a kernel without
                              // the sliding branches
};

// Compares lane l of the kernel's output with the scalar path's (force_pass.cpp's scalar_contact
// for a grain pair) from the history `h` the lane started with, and counts what kind of lane it
// was. `in` holds the histories as the kernel left them; `sliding_branches`: the kernel ran with
// them (ContactKernel's `sliding`).
template <ContactMechanisms M>
void check_lane(const Lanes& in, const ContactHistory& h, const ContactBatch& out, std::size_t l,
                const ContactParams& p, double dt, bool sliding_branches, Tally& tally) {
  SCOPED_TRACE("lane " + std::to_string(l));
  const auto motion = [&](std::size_t i) {
    return DiskMotion{{in.x[i], in.y[i]}, {in.vx[i] * dt, in.vy[i] * dt}, in.omega[i] * dt,
                      in.r[i]};
  };
  const PairKey key = in.keys[l];
  const DiskMotion a = motion(key.a), b = motion(key.is_wall() ? key.a : key.b);
  const std::int64_t status = out.status[l];
  const ContactHistory after = in.history.get(l);
  // A lane left to the scalar law keeps the history it came with, bit for bit.
  const auto expect_unchanged = [&] {
    EXPECT_EQ(bits(after.f_s), bits(h.f_s));
    EXPECT_EQ(bits(after.f_r), bits(h.f_r));
    EXPECT_EQ(bits(after.m_s), bits(h.m_s));
    EXPECT_EQ(bits(after.u_n_prev), bits(h.u_n_prev));
  };
  if (key.is_wall()) {
    EXPECT_EQ(status, ContactBatch::scalar) << "a wall goes to the scalar law";
    expect_unchanged();
    ++tally.scalar;
    return;
  }
  const Vec2 branch = a.centre - b.centre;
  const double reach = a.r + b.r;
  if (dot(branch, branch) >= reach * reach && !(h.u_n_prev > 0.0)) {
    EXPECT_EQ(status, ContactBatch::apart);
    EXPECT_TRUE(after.f_s == 0.0 && after.f_r == 0.0 && after.m_s == 0.0 &&
                std::isnan(after.u_n_prev))
        << "an apart lane's history is cleared";
    EXPECT_EQ(out.dissipated[l], 0.0);
    EXPECT_EQ(out.rolling_work[l], 0.0);
    ++tally.apart;
    return;
  }
  const ContactFrame frame = disk_disk_frame(a, b);
  const ContactResult result = contact_law<M>(p, frame.inc, h, dt);
  const bool first_met = std::isnan(h.u_n_prev);
  const double ratio = frame.inc.u_n / frame.inc.radius_sum;
  const bool regular = !first_met && frame.inc.u_n > 0.0 && result.loads.f_n > 0.0 &&
                       (p.normal_law == NormalLaw::linear || ratio < detail::kExpHalvedSeriesEnd);
  if (!regular) {
    EXPECT_EQ(status, ContactBatch::scalar);
    expect_unchanged();
    ++tally.scalar;
    return;
  }
  if (!sliding_branches && result.loads.sliding) {
    EXPECT_EQ(status, ContactBatch::scalar) << "a sliding lane without the sliding branches";
    expect_unchanged();
    ++tally.sliding_to_scalar;
    return;
  }
  if (status != ContactBatch::fast) {
    ADD_FAILURE() << "status " << status << ", want fast";
    return;
  }
  EXPECT_EQ(out.sliding[l] != 0, result.loads.sliding);
  ++tally.fast;
  tally.sliding += result.loads.sliding;
  tally.total_cap += std::abs(result.loads.f_s) + std::abs(result.loads.f_r) >=
                     p.mu_s * result.loads.f_n * (1.0 - 1e-12);
  EXPECT_EQ(bits(after.f_s), bits(result.history.f_s));
  EXPECT_EQ(bits(after.f_r), bits(result.history.f_r));
  EXPECT_EQ(bits(after.m_s), bits(result.history.m_s));
  EXPECT_EQ(bits(after.u_n_prev), bits(result.history.u_n_prev));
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
void check_level(SimdLevel level, const ContactParams& p, bool sliding_branches) {
  const double dt = 2e-7;
  std::mt19937_64 rng(17);
  Tally tally;
  for (int batch = 0; batch < 200; ++batch) {
    Lanes in;
    ContactBatch out;
    // Full batches and short ones (a block's last batch).
    const std::size_t n = batch % 5 == 4 ? 1 + batch % ContactBatch::kLanes : ContactBatch::kLanes;
    if (batch % 2 == 0) {
      for (std::size_t l = 0; l < n; ++l) add_random_contact(rng, in, p.k_n);
    } else {
      // Three contacts a grain, the A grains first and consecutive, as in the store (sorted by
      // A).
      for (std::size_t l = 0; l < n; l += 3) add_random_grain(rng, in);
      for (std::size_t l = 0; l < n; ++l)
        add_random_contact(rng, in, p.k_n, static_cast<std::uint32_t>(l / 3));
    }
    const std::vector<ContactHistory> before = in.history.records();
    ContactKernel(p, M, dt, level)(in.input(), n, out, sliding_branches);
    for (std::size_t l = 0; l < n; ++l)
      check_lane<M>(in, before[l], out, l, p, dt, sliding_branches, tally);
    if (::testing::Test::HasFailure()) return;
  }
  // Each kind of lane occurs, and most are fast: the comparison is not vacuous.
  EXPECT_GT(tally.apart, 100);
  EXPECT_GT(tally.scalar, 200);
  if (sliding_branches) {
    EXPECT_GT(tally.fast, 1500);
    EXPECT_GT(tally.sliding, 200);
    if (M.rolling_force) {
      EXPECT_GT(tally.total_cap, 50);
    }
  } else {
    EXPECT_GT(tally.fast, 800);
    EXPECT_GT(tally.sliding_to_scalar, 200);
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
      for (const bool sliding_branches : {true, false}) {
        SCOPED_TRACE(sliding_branches ? "with the sliding branches" : "without them");
        check_level<ContactMechanisms{true, true}>(level, p, sliding_branches);
        check_level<ContactMechanisms{true, false}>(level, p, sliding_branches);
        check_level<ContactMechanisms{false, true}>(level, p, sliding_branches);
        check_level<ContactMechanisms{false, false}>(level, p, sliding_branches);
      }
    }
  }
  EXPECT_GE(levels_run, 1);
}

TEST(ContactBatch, LevelsResolveToWhatTheCpuRuns) {
  const SimdLevel best = resolve_simd_level(SimdLevel::best);
  EXPECT_NE(best, SimdLevel::best);
  EXPECT_NE(best, SimdLevel::baseline) << "slower than the scalar path";
  EXPECT_TRUE(simd_level_supported(best));
  EXPECT_EQ(resolve_simd_level(SimdLevel::scalar), SimdLevel::scalar);
  EXPECT_TRUE(simd_level_supported(SimdLevel::baseline));
  if (simd_level_supported(SimdLevel::avx512)) {
    EXPECT_EQ(best, SimdLevel::avx512);
  }
}

TEST(ContactBatch, ExpSeriesWithinAnUlpOfExp) {
  // exp_small's series replaces std::exp below 0.1 (the lanes cannot call it): to x^8 below
  // 0.05, exp(x/2)^2 from its tail on [0.05, 0.1). Against expl, in ulps of the result:
  // std::exp is within 0.5 (correctly rounded nearly everywhere).
  const auto ulps_off = [](double x) {
    const double got = exp_small(x);
    const long double want = std::exp(static_cast<long double>(x));
    return static_cast<double>(std::abs(static_cast<long double>(got) - want) /
                               (std::nextafter(got, 2.0 * got) - got));
  };
  double worst_long = 0.0, worst_halved = 0.0;
  for (int k = 0; k <= 20000; ++k) {
    worst_long = std::max(worst_long, ulps_off(0.05 * k / 20000.0));
    worst_long = std::max(worst_long, ulps_off(1e-9 * std::pow(1e6, k / 20000.0)));  // to 1e-3
    worst_halved = std::max(worst_halved, ulps_off(0.05 + 0.05 * k / 20001.0));
  }
  EXPECT_LE(worst_long, 0.6);
  EXPECT_LE(worst_halved, 0.75);
  EXPECT_EQ(exp_small(0.1), std::exp(0.1));
  EXPECT_EQ(exp_small(0.12), std::exp(0.12));
}
