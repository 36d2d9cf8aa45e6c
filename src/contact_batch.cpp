#include "contact_batch.h"

#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>

#include "grain_records.h"

namespace rolldem {

namespace {

using LaneParams = ContactKernel::Params;

struct LaneCapped {
  double value, spring, dissipated;
  std::int64_t capped;  // 0 or 1: lanes' flags as wide as their doubles, so that they vectorize
};

// detail::capped_spring_dashpot_inv with both branches evaluated and selected. Without kCapped
// only the branch within the cap: a lane whose cap binds is flagged `capped`, and its other
// fields are not the law's.
template <bool kCapped>
[[gnu::always_inline]] inline LaneCapped lane_capped(double k, double c, double spring,
                                                     double increment, double cap,
                                                     double inv_dt) {
  const double trial_spring = spring - k * increment;
  const double damping = c * increment * inv_dt;
  const double trial = trial_spring - damping;
  const bool within = std::abs(trial) <= cap;
  if constexpr (kCapped) {
    const double capped_value = std::copysign(cap, trial);
    // std::clamp(trial_spring, -cap, cap), comparison for comparison.
    const double clamped =
        trial_spring < -cap ? -cap : (cap < trial_spring ? cap : trial_spring);
    const double spring_energy_change =
        clamped == trial_spring
            ? -0.5 * increment * (spring + trial_spring)
            : spring_energy(clamped, k) - spring_energy(spring, k);
    const double capped_loss = -capped_value * increment - spring_energy_change;
    return {within ? trial : capped_value, within ? trial_spring : clamped,
            within ? damping * increment : capped_loss, within ? 0 : 1};
  } else {
    return {trial, trial_spring, damping * increment, within ? 0 : 1};
  }
}

// One side's (A's or B's) grain fields, lane by lane, staged for a full batch from the grains'
// records (stage_side): fields[k][l] is slot k of lane l's grain's record (slot_x .. slot_r).
struct SideFields {
  static constexpr std::size_t kFields = 6;  // x, y, vx, vy, omega, r
  alignas(64) double fields[kFields][ContactBatch::kLanes];
};

// Fills `side` for a full batch: kB, each lane's B grain (its A for a wall, as lane() reads it),
// else its A. kWidth lanes at a time, their records loaded whole in vectors of the build's
// register width and transposed into the fields (grain_records.h's gather_fields: eight records
// by transpose8 in the AVX-512 build, four by 4 x 4 transposes of their halves in the AVX2 one),
// instead of a load a lane and field.
template <bool kB, int kWidth>
[[gnu::always_inline]] inline void stage_side(const BatchInput& in, SideFields& side) {
  static_assert(ContactBatch::kLanes % kWidth == 0);
  static_assert(slot_x == 0 && slot_y == 1 && slot_vx == 2 && slot_vy == 3 && slot_omega == 4 &&
                slot_r == 5);
#pragma GCC unroll 8
  for (std::size_t group = 0; group < ContactBatch::kLanes / kWidth; ++group) {
    const double* records[kWidth];
#pragma GCC unroll 8
    for (int l = 0; l < kWidth; ++l) {
      const PairKey key = in.keys[kWidth * group + l];
      const std::uint32_t grain = kB && !key.is_wall() ? key.b : key.a;
      records[l] = in.records + kGrainRecordDoubles * grain;
    }
    FieldVector<kWidth> fields[kGrainRecordDoubles];
    gather_fields<kWidth>(records, fields);
#pragma GCC unroll 8
    for (std::size_t k = 0; k < SideFields::kFields; ++k)
      store_vector(&side.fields[k][kWidth * group], fields[k]);
  }
}

// A lane's grain's fields: staged (lane l of `side`) or from its record by index.
struct LaneGrain {
  double x, y, vx, vy, omega, r;
};
template <bool kStaged>
[[gnu::always_inline]] inline LaneGrain lane_grain(const BatchInput& __restrict in,
                                                   const SideFields& __restrict side,
                                                   std::size_t l, std::uint32_t index) {
  if constexpr (kStaged) {
    const auto& f = side.fields;
    return {f[slot_x][l],  f[slot_y][l],     f[slot_vx][l],
            f[slot_vy][l], f[slot_omega][l], f[slot_r][l]};
  } else {
    const std::size_t at = kGrainRecordDoubles * static_cast<std::size_t>(index);
    return {in.records[at + slot_x],  in.records[at + slot_y],     in.records[at + slot_vx],
            in.records[at + slot_vy], in.records[at + slot_omega], in.records[at + slot_r]};
  }
}

// One lane: disk_disk_frame, the first-met overlap, contact_law<M>, rolling_force_excess_work
// and distribute_loads, each step as in the scalar functions (MODEL.md sections 2-4). kStaged:
// A's fields from `a_side` and B's from `b_side`, else from the records by index. kSliding: the
// branches where the sliding cap or the total cap binds too; without (for a batch where no
// contact slid at the last steps), a lane that slides goes to the scalar law.
template <ContactMechanisms M, bool kPaper, bool kStaged, bool kSliding>
[[gnu::always_inline]] inline void lane(const BatchInput& __restrict in, ContactBatch& __restrict b,
                                        std::size_t l, const LaneParams& p,
                                        const SideFields& __restrict a_side,
                                        const SideFields& __restrict b_side) {
  // The key as one 8-byte load (A the low half, B the high; stage_a_side's static_assert): when
  // a lane reads only one half, GCC peels the loop "for gaps" and a 16-lane batch runs scalar.
  std::uint64_t key;
  std::memcpy(&key, in.keys + l, sizeof key);
  const auto key_a = static_cast<std::uint32_t>(key);
  const auto key_b = static_cast<std::uint32_t>(key >> 32);
  const bool wall = (key_b & PairKey::wall_bit) != 0;
  const std::uint32_t i = key_a, j = wall ? key_a : key_b;
  const double h_f_s = in.f_s[l], h_f_r = in.f_r[l], h_m_s = in.m_s[l];
  const double h_u_n_prev = in.u_n_prev[l];
  const LaneGrain a = lane_grain<kStaged>(in, a_side, l, i);
  const LaneGrain b_grain = lane_grain<kStaged>(in, b_side, l, j);
  const double a_x = a.x, a_y = a.y, a_vx = a.vx, a_vy = a.vy, a_omega = a.omega, r_a = a.r;
  const double b_x = b_grain.x, b_y = b_grain.y, b_vx = b_grain.vx, b_vy = b_grain.vy;
  const double b_omega = b_grain.omega, r_b = b_grain.r;
  // motion_of: displacements over the step.
  const double a_dx = a_vx * p.dt, a_dy = a_vy * p.dt, a_dtheta = a_omega * p.dt;
  const double b_dx = b_vx * p.dt, b_dy = b_vy * p.dt, b_dtheta = b_omega * p.dt;
  // The pass's apart test, then disk_disk_frame.
  const double branch_x = a_x - b_x, branch_y = a_y - b_y;
  const double distance_sq = branch_x * branch_x + branch_y * branch_y;
  const double reach = r_a + r_b;
  const bool apart = (distance_sq >= reach * reach) & !(h_u_n_prev > 0.0) & !wall;
  const double d = std::sqrt(distance_sq);
  const double inv_d = 1.0 / d;
  const double n_x = inv_d * branch_x, n_y = inv_d * branch_y;
  const double x_x = n_y, x_y = -n_x;  // contact_tangent
  const double rel_x = a_dx - b_dx, rel_y = a_dy - b_dy;
  const double dtheta_o = (n_x * rel_y - n_y * rel_x) * inv_d;
  const double da = r_a * (a_dtheta - dtheta_o);
  const double db = r_b * (b_dtheta - dtheta_o);
  const double u_n = r_a + r_b - d;
  const double du_s = da + db;
  const double du_r = da - db;
  const double dtheta_r = a_dtheta - b_dtheta;
  const double radius_sum = r_a + r_b;
  // r_eff of the torque mode (distribute_loads, rolling_force_excess_work).
  const double r_eff = kPaper ? 0.0 : 2.0 * r_a * r_b / (r_a + r_b);
  const bool first_met = h_u_n_prev != h_u_n_prev;  // NaN: overlap unknown

  // normal_force, eqs. 34-35; exp_small's series only (the scalar law takes the rest): one
  // tail, at the ratio or at half of it.
  const double ratio = u_n / radius_sum;
  const bool whole = ratio < detail::kExpSeriesEnd;
  const double tail = detail::exp_tail(whole ? ratio : 0.5 * ratio);
  const double series = detail::exp_from_tail(tail, whole ? 1.0 : 2.0 + tail);
  const double k_secant = p.exponential != 0 ? p.k_n * series : p.k_n;
  const double du = u_n - h_u_n_prev;
  const double spring = k_secant * u_n;
  const double damping = p.c_n * du * p.inv_dt;
  const double trial = spring + damping;
  // Bitwise, not short-circuit: no branches in a lane.
  const bool regular = (u_n > 0.0) & (trial >= 0.0) &
                       ((p.exponential == 0) | (ratio < detail::kExpHalvedSeriesEnd)) &
                       !first_met & !wall;
  const double f_n = trial;
  const double normal_dissipated = damping * du;

  // Sliding force, eqs. 20-22, then the rolling force and the total cap, eqs. 26-27.
  const LaneCapped slide =
      lane_capped<kSliding>(p.k_s, p.c_s, h_f_s, du_s, p.mu_s * f_n, p.inv_dt);
  double f_s = slide.value, f_r = 0.0, spring_s = slide.spring, spring_r = 0.0;
  double tangential_dissipated = slide.dissipated;
  std::int64_t sliding = slide.capped;
  if constexpr (M.rolling_force) {
    const LaneCapped roll =
        lane_capped<true>(p.k_r, p.c_r, h_f_r, du_r, p.mu_r * f_n, p.inv_dt);
    f_r = roll.value;
    spring_r = roll.spring;
    tangential_dissipated += roll.dissipated;
    const double cap = p.mu_s * f_n;
    const double total = std::abs(f_s) + std::abs(f_r);
    const bool binds = total > cap;
    if constexpr (kSliding) {
      const double factor = total > 0.0 ? cap / total : 0.0;
      const double capped_f_s = f_s * factor, capped_f_r = f_r * factor;
      const double capped_spring_s = spring_s * factor, capped_spring_r = spring_r * factor;
      const double capped_dissipated =
          detail::capped_loss(capped_f_s, du_s, h_f_s, capped_spring_s, p.k_s) +
          detail::capped_loss(capped_f_r, du_r, h_f_r, capped_spring_r, p.k_r);
      f_s = binds ? capped_f_s : f_s;
      f_r = binds ? capped_f_r : f_r;
      spring_s = binds ? capped_spring_s : spring_s;
      spring_r = binds ? capped_spring_r : spring_r;
      tangential_dissipated = binds ? capped_dissipated : tangential_dissipated;
      sliding = binds ? 1 : sliding;
    } else {
      sliding |= static_cast<std::int64_t>(binds);  // the lane goes to the scalar law
    }
  }
  double dissipated = normal_dissipated + tangential_dissipated;
  double m_r = 0.0, m_s = 0.0;
  if constexpr (M.rolling_moment) {
    // Rolling resistance moment, eqs. 23-25.
    const LaneCapped moment = lane_capped<true>(p.k_theta, p.c_theta, h_m_s, dtheta_r,
                                                p.eccentricity * f_n, p.inv_dt);
    m_r = moment.value;
    m_s = moment.spring;
    dissipated += moment.dissipated;
  }

  // rolling_force_excess_work (two grains).
  double rolling_work = 0.0;
  if constexpr (M.rolling_force) {
    const double spring_share = f_r * du_r;
    if constexpr (kPaper) {
      rolling_work =
          f_r * ((a_dx + b_dx) * x_x + (a_dy + b_dy) * x_y + r_a * a_dtheta - r_b * b_dtheta) -
          spring_share;
    } else {
      rolling_work = f_r * r_eff * dtheta_r - spring_share;
    }
  }

  // distribute_loads, eq. 36.
  const double normal_x = f_n * n_x, normal_y = f_n * n_y;
  if constexpr (kPaper) {
    b.fa_x[l] = normal_x + (f_s + f_r) * x_x;
    b.fa_y[l] = normal_y + (f_s + f_r) * x_y;
    b.fb_x[l] = -normal_x + (f_r - f_s) * x_x;
    b.fb_y[l] = -normal_y + (f_r - f_s) * x_y;
    b.moment_a[l] = r_a * (f_s + f_r) + m_r;
    b.moment_b[l] = r_b * (f_s - f_r) - m_r;
  } else {
    const double force_ax = normal_x + f_s * x_x, force_ay = normal_y + f_s * x_y;
    b.fa_x[l] = force_ax;
    b.fa_y[l] = force_ay;
    b.fb_x[l] = -force_ax;
    b.fb_y[l] = -force_ay;
    b.moment_a[l] = r_a * f_s + r_eff * f_r + m_r;
    b.moment_b[l] = r_b * f_s - r_eff * f_r - m_r;
  }

  const bool fast = regular & (kSliding || sliding == 0);
  b.status[l] = apart ? ContactBatch::apart : fast ? ContactBatch::fast : ContactBatch::scalar;
  b.sliding[l] = sliding;
  b.dissipated[l] = apart ? 0.0 : dissipated;
  b.rolling_work[l] = apart ? 0.0 : rolling_work;
  // The history: cleared when apart (the previous overlap unknown), the law's when fast, else
  // as it was.
  in.f_s[l] = apart ? 0.0 : fast ? spring_s : h_f_s;
  in.f_r[l] = apart ? 0.0 : fast ? spring_r : h_f_r;
  in.m_s[l] = apart ? 0.0 : fast ? m_s : h_m_s;
  in.u_n_prev[l] = apart ? std::numeric_limits<double>::quiet_NaN() : fast ? u_n : h_u_n_prev;
}

template <ContactMechanisms M, bool kStaged, bool kSliding>
[[gnu::always_inline]] inline void lanes_of(const BatchInput& __restrict in, std::size_t n,
                                            ContactBatch& __restrict b, const LaneParams& p,
                                            const SideFields& __restrict a_side,
                                            const SideFields& __restrict b_side) {
  if (p.paper) {
#pragma omp simd
    for (std::size_t l = 0; l < n; ++l)
      lane<M, true, kStaged, kSliding>(in, b, l, p, a_side, b_side);
  } else {
#pragma omp simd
    for (std::size_t l = 0; l < n; ++l)
      lane<M, false, kStaged, kSliding>(in, b, l, p, a_side, b_side);
  }
}

// kStageWidth (the build's register width in doubles; 0: none): a full batch's A
// and B fields staged from the records (stage_side); else each lane reads its grains' records.
// The same values either way, so the same bits.
template <ContactMechanisms M, int kStageWidth, bool kSliding>
[[gnu::always_inline]] inline void lanes(const BatchInput& __restrict in, std::size_t n,
                                         ContactBatch& __restrict b, const LaneParams& p) {
  SideFields a_side, b_side;
  if constexpr (kStageWidth > 0) {
    if (n == ContactBatch::kLanes) {
      stage_side<false, kStageWidth>(in, a_side);
      stage_side<true, kStageWidth>(in, b_side);
      return lanes_of<M, true, kSliding>(in, n, b, p, a_side, b_side);
    }
  }
  lanes_of<M, false, kSliding>(in, n, b, p, a_side, b_side);
}

// One build of the kernel per instruction set; the bodies are the same source.
using Kernel = ContactKernel::Entry;

template <int kStageWidth, bool kSliding>
[[gnu::always_inline]] inline void dispatch_mechanisms(const BatchInput& in, std::size_t n,
                                                       ContactBatch& b, const LaneParams& p,
                                                       ContactMechanisms m) {
  if (m.rolling_force && m.rolling_moment)
    return lanes<ContactMechanisms{true, true}, kStageWidth, kSliding>(in, n, b, p);
  if (m.rolling_force)
    return lanes<ContactMechanisms{true, false}, kStageWidth, kSliding>(in, n, b, p);
  if (m.rolling_moment)
    return lanes<ContactMechanisms{false, true}, kStageWidth, kSliding>(in, n, b, p);
  lanes<ContactMechanisms{false, false}, kStageWidth, kSliding>(in, n, b, p);
}

// Each build with the sliding branches and without, as functions apart (one function holding
// both variants ran the branched one 5% slower). The AVX-512 and AVX2 builds stage a full
// batch's fields eight and four lanes at a time; the SSE2 build reads them lane by lane: staged
// two at a time, its dense panel took 103.7 against 99.1 ns a particle-step, where the AVX2
// build's took 43.5 against 47.1 staged (docs/benchmarks.md, session 26).
template <bool kSliding>
void kernel_baseline(const BatchInput& in, std::size_t n, ContactBatch& b, const LaneParams& p,
                     ContactMechanisms m) {
  dispatch_mechanisms<0, kSliding>(in, n, b, p, m);
}
template <bool kSliding>
ROLLDEM_BUILD_AVX2 void kernel_avx2(const BatchInput& in, std::size_t n, ContactBatch& b,
                                    const LaneParams& p, ContactMechanisms m) {
  dispatch_mechanisms<4, kSliding>(in, n, b, p, m);
}
template <bool kSliding>
ROLLDEM_BUILD_AVX512 void kernel_avx512(const BatchInput& in, std::size_t n, ContactBatch& b,
                                        const LaneParams& p, ContactMechanisms m) {
  dispatch_mechanisms<8, kSliding>(in, n, b, p, m);
}

}  // namespace

ContactKernel::ContactKernel(const ContactParams& p, ContactMechanisms m, double dt,
                             SimdLevel level)
    : params_{dt,
              1.0 / dt,
              p.normal_law == NormalLaw::exponential ? 1 : 0,
              p.rolling_force == RollingForceMode::paper,
              p.k_n,
              p.c_n,
              p.k_s,
              p.c_s,
              p.mu_s,
              p.k_r,
              p.c_r,
              p.mu_r,
              p.k_theta,
              p.c_theta,
              p.rolling_eccentricity},
      mechanisms_(m),
      with_sliding_(
          build_for<Kernel>(level, kernel_baseline<true>, kernel_avx2<true>, kernel_avx512<true>)),
      without_sliding_(build_for<Kernel>(level, kernel_baseline<false>, kernel_avx2<false>,
                                         kernel_avx512<false>)) {}

}  // namespace rolldem
