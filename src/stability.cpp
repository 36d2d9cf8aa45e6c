#include "stability.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>

#include "contact_kinematics.h"
#include "force_pass.h"
#include "slot_groups.h"
#include "thread_balance.h"
#include "thread_team.h"

namespace rolldem {

namespace {

// One contact, linearised: geometry frozen, springs (or dashpots) as linear elements.
struct LinearContact {
  std::uint32_t a = 0, b = 0;
  bool wall = false;
  Vec2 centre_a, centre_b, normal;
  double r_a = 0.0, r_b = 0.0;
  DiskDiskGeometry geometry;  // grain-grain: disk_disk_frame's part that the motion leaves
  const ContactParams* params = nullptr;
  ContactMechanisms used;  // mechanisms_used(*params), found once
  double k_n_tangent = 0.0;
  // The slot that takes A's (B's) loads when that grain is shared between threads
  // (NetworkOperator::share_rows), else kDirect: its rows take them as found.
  std::uint32_t slot_a = kDirect, slot_b = kDirect;
  static constexpr std::uint32_t kDirect = 0xFFFFFFFF;
};

// damping_uncapped: only the normal dashpot, the one no Coulomb cap bounds.
enum class Operator { stiffness, damping, damping_uncapped };

// The frame of DOF perturbations q = (x, y, theta) of A and B, and A's displacement relative to
// B's (the wall's: none).
struct LinearFrame {
  ContactFrame f;
  Vec2 relative;
};
inline LinearFrame linear_frame(const LinearContact& c, const std::array<double, 6>& q) {
  const DiskMotion a{c.centre_a, {q[0], q[1]}, q[2], c.r_a};
  if (!c.wall) {
    const DiskMotion b{c.centre_b, {q[3], q[4]}, q[5], c.r_b};
    return {disk_disk_increments(c.geometry, a, b), a.displacement - b.displacement};
  }
  return {disk_wall_frame(a, WallMotion{c.normal, c.centre_b, {}, 0.0}), a.displacement};
}

// Loads (on A, on B) of operator `op` in the frame `lf`.
inline PairLoads linear_loads(const LinearContact& c, const LinearFrame& lf, Operator op) {
  const ContactFrame& f = lf.f;
  const Vec2 relative = lf.relative;
  const ContactParams& p = *c.params;
  const bool stiff = op == Operator::stiffness;
  const ContactMechanisms& used = c.used;
  ContactLoads l;
  l.f_n = (stiff ? c.k_n_tangent : p.c_n) * -dot(relative, f.n);
  if (op == Operator::damping_uncapped) return distribute_loads(f, c.r_a, c.wall ? c.r_a : c.r_b, l, p.rolling_force);
  l.f_s = -(stiff ? p.k_s : p.c_s) * f.inc.du_s;
  if (used.rolling_force) l.f_r = -(stiff ? p.k_r : p.c_r) * f.inc.du_r;
  if (used.rolling_moment) l.m_r = -(stiff ? p.k_theta : p.c_theta) * f.inc.dtheta_r;
  return distribute_loads(f, c.r_a, c.wall ? c.r_a : c.r_b, l, p.rolling_force);
}

class NetworkOperator {
 public:
  NetworkOperator(const Grains& g, const Walls& walls, const PairList& pairs,
                  const StabilityInput& in)
      : grains_(g), threads_(std::clamp(in.threads, 1, ThreadTeam::kMaxThreads)) {
    dof_free_.resize(dofs());
    dof_inertia_.resize(dofs());
    for (std::size_t k = 0; k < dofs(); ++k) {
      dof_free_[k] = free_dof(k);
      dof_inertia_[k] = inertia(k);
    }
    for (const PairKey& key : pairs) {
      LinearContact c;
      c.a = key.a;
      c.centre_a = {g.x[key.a], g.y[key.a]};
      c.r_a = g.r[key.a];
      double overlap;
      if (key.is_wall()) {
        const WallPoint wp = closest_point(walls[key.wall_index()], c.centre_a);
        c.wall = true;
        c.centre_b = wp.point;
        c.normal = wp.normal;
        c.params = in.wall_contact;
        overlap = c.r_a - wp.distance;
        c.r_b = c.r_a;
      } else {
        c.b = key.b;
        c.centre_b = {g.x[key.b], g.y[key.b]};
        c.r_b = g.r[key.b];
        c.geometry = disk_disk_geometry(c.centre_a, c.centre_b, c.r_a, c.r_b);
        c.params = in.grain_contact;
        overlap = c.geometry.frame.inc.u_n;
      }
      c.used = mechanisms_used(*c.params);
      const NormalResult nr = normal_force(c.params->normal_law, c.params->k_n, 0.0,
                                           std::max(overlap, 1e-300), std::max(overlap, 1e-300),
                                           c.r_a + c.r_b, 1.0);
      c.k_n_tangent = nr.k_tangent;
      contacts_.push_back(c);
    }
    share_rows();
  }

  std::size_t dofs() const { return 3 * grains_.size(); }

  bool free_dof(std::size_t k) const {
    static constexpr std::uint8_t bits[3] = {hold_x, hold_y, hold_theta};
    return !(grains_.held[k / 3] & bits[k % 3]);
  }
  double inertia(std::size_t k) const { return k % 3 == 2 ? grains_.I[k / 3] : grains_.m[k / 3]; }

  // out = M^-1 (K or C) v on the free DOFs; with `second`, also second = M^-1 (second_op) v,
  // from the same frames. Every row's sum in the pairs' order, on any count of threads
  // (share_rows), so the same bits.
  void apply(const std::vector<double>& v, std::vector<double>& out, Operator op,
             std::vector<double>* second = nullptr, Operator second_op = Operator::damping) const {
    if (second)
      apply_with<true>(v, out, op, second, second_op);
    else
      apply_with<false>(v, out, op, nullptr, second_op);
  }

  // Largest |eigenvalue| of M^-1 (K or C) by power iteration from a fixed pseudo-random start.
  double largest_eigenvalue(Operator op, const StabilityInput& in) const {
    std::vector<double> v = random_start();
    return power_iteration([&](const std::vector<double>& x, std::vector<double>& y) { apply(x, y, op); },
                           v, in);
  }

  // Largest eigenvalue of h^2 M^-1 K + 2 h M^-1 C (C: `damping`'s dashpots), continuing the
  // power iteration from `v` (left at the top eigenvector's estimate).
  double largest_combined(double h, Operator damping, std::vector<double>& v,
                          const StabilityInput& in) const {
    std::vector<double> spring(dofs());
    return power_iteration(
        [&](const std::vector<double>& x, std::vector<double>& y) {
          apply(x, spring, Operator::stiffness, &y, damping);
          for (std::size_t k = 0; k < y.size(); ++k) y[k] = h * h * spring[k] + 2.0 * h * y[k];
        },
        v, in);
  }

  std::vector<double> random_start() const {
    std::vector<double> v(dofs());
    std::mt19937_64 rng(12345);
    std::uniform_real_distribution<double> uniform(-1.0, 1.0);
    for (std::size_t k = 0; k < v.size(); ++k) v[k] = free_dof(k) ? uniform(rng) : 0.0;
    return v;
  }

  // Max over DOFs of the row sum of |M^-1 K|.
  double gershgorin(Operator op) const {
    std::vector<double> row(dofs(), 0.0);
    for (const LinearContact& c : contacts_) {
      const int local = c.wall ? 3 : 6;
      std::array<std::array<double, 6>, 6> block{};
      for (int col = 0; col < local; ++col) {
        std::array<double, 6> q{};
        q[col] = 1.0;
        const PairLoads l = linear_loads(c, linear_frame(c, q), op);
        const double response[6] = {l.force_a.x, l.force_a.y, l.moment_a,
                                    l.force_b.x, l.force_b.y, l.moment_b};
        for (int r = 0; r < local; ++r) block[r][col] = -response[r];
      }
      auto global = [&](int r) { return r < 3 ? 3 * c.a + r : 3 * c.b + (r - 3); };
      for (int r = 0; r < local; ++r)
        for (int col = 0; col < local; ++col)
          if (free_dof(global(col))) row[global(r)] += std::abs(block[r][col]);
    }
    double worst = 0.0;
    for (std::size_t k = 0; k < row.size(); ++k)
      if (free_dof(k)) worst = std::max(worst, row[k] / inertia(k));
    return worst;
  }

 private:
  // The frame of contact c for the DOF vector v.
  LinearFrame frame_of(const LinearContact& c, const std::vector<double>& v) const {
    std::array<double, 6> q{};
    for (int d = 0; d < 3; ++d) q[d] = v[3 * c.a + d];
    if (!c.wall)
      for (int d = 0; d < 3; ++d) q[3 + d] = v[3 * c.b + d];
    return linear_frame(c, q);
  }

  // Subtracts a load (force, N; moment, N m) from grain's three rows of `into`.
  static void subtract(std::vector<double>& into, std::uint32_t grain, Vec2 force, double moment) {
    into[3 * grain] -= force.x;
    into[3 * grain + 1] -= force.y;
    into[3 * grain + 2] -= moment;
  }

  // Rows [first_row, end_row) of `sum`, the loads' sum, divided by their DOF's inertia (zero
  // where held).
  void divide_by_inertia(std::vector<double>& sum, std::size_t first_row,
                         std::size_t end_row) const {
    for (std::size_t k = first_row; k < end_row; ++k)
      sum[k] = dof_free_[k] ? sum[k] / dof_inertia_[k] : 0.0;
  }

  // Which thread writes each grain's rows in apply: thread t finds the loads of the contacts
  // [part_begin(n, t), part_begin(n, t + 1)); a grain all of whose contacts are one thread's
  // (or that has none: the thread of its index's part) is that thread's, and its rows take the
  // loads as found, in contact order; a grain with contacts of several threads is shared: each
  // of its contacts' loads goes to a slot of its own, and the slots are added in contact order
  // after. So every row's sum is the one contact order gives on one thread. On pairs sorted by
  // A (as a simulation's) only grains near the parts' cuts are shared; on one thread none is.
  void share_rows() {
    const std::size_t n_contacts = contacts_.size(), n_grains = grains_.size();
    constexpr std::uint8_t kNone = 0xFF, kShared = 0xFE;
    static_assert(ThreadTeam::kMaxThreads < kShared);
    owner_.assign(n_grains, kNone);
    for (int t = 0; t < threads_; ++t)
      for (std::size_t k = part_begin(n_contacts, t); k < part_begin(n_contacts, t + 1); ++k) {
        const LinearContact& c = contacts_[k];
        for (const std::uint32_t grain : {c.a, c.wall ? c.a : c.b}) {
          std::uint8_t& o = owner_[grain];
          o = o == kNone || o == t ? static_cast<std::uint8_t>(t) : kShared;
        }
      }
    for (int t = 0; t < threads_; ++t)
      for (std::size_t i = part_begin(n_grains, t); i < part_begin(n_grains, t + 1); ++i)
        if (owner_[i] == kNone) owner_[i] = static_cast<std::uint8_t>(t);
    // The slots, numbered in contact order, and each shared grain's list of them (so in contact
    // order too).
    std::vector<std::uint32_t> shared_index(n_grains, LinearContact::kDirect);
    for (std::size_t i = 0; i < n_grains; ++i)
      if (owner_[i] == kShared) {
        shared_index[i] = static_cast<std::uint32_t>(shared_grains_.size());
        shared_grains_.push_back(static_cast<std::uint32_t>(i));
      }
    std::vector<std::uint32_t> slot_group;  // each slot's shared grain (its shared_index)
    for (LinearContact& c : contacts_) {
      if (owner_[c.a] == kShared) {
        c.slot_a = static_cast<std::uint32_t>(slot_group.size());
        slot_group.push_back(shared_index[c.a]);
      }
      if (!c.wall && owner_[c.b] == kShared) {
        c.slot_b = static_cast<std::uint32_t>(slot_group.size());
        slot_group.push_back(shared_index[c.b]);
      }
    }
    const std::size_t slots = slot_group.size();
    group_slots(shared_grains_.size(), slots, [&](std::size_t s) { return slot_group[s]; },
                shared_offsets_, shared_slots_);
    slot_loads_.resize(slots);
    second_slot_loads_.resize(slots);
  }

  // apply, built with and without the second operator.
  template <bool kSecond>
  void apply_with(const std::vector<double>& v, std::vector<double>& out, Operator op,
                  std::vector<double>* second, Operator second_op) const {
    const std::size_t n_contacts = contacts_.size(), n_grains = grains_.size();
    ThreadTeam& team = ThreadTeam::local();
    team.run(threads_, [&](int t) {
      for (std::size_t i = 0; i < n_grains; ++i)
        if (owner_[i] == t) {
          std::fill_n(out.begin() + 3 * i, 3, 0.0);
          if constexpr (kSecond) std::fill_n(second->begin() + 3 * i, 3, 0.0);
        }
      for (std::size_t k = part_begin(n_contacts, t); k < part_begin(n_contacts, t + 1); ++k) {
        const LinearContact& c = contacts_[k];
        const LinearFrame frame = frame_of(c, v);
        const auto onto = [&c](std::vector<double>& into, std::vector<SlotLoads>& slots,
                               const PairLoads& l) {
          if (c.slot_a == LinearContact::kDirect)
            subtract(into, c.a, l.force_a, l.moment_a);
          else
            slots[c.slot_a] = {l.force_a, l.moment_a};
          if (c.wall) return;
          if (c.slot_b == LinearContact::kDirect)
            subtract(into, c.b, l.force_b, l.moment_b);
          else
            slots[c.slot_b] = {l.force_b, l.moment_b};
        };
        onto(out, slot_loads_, linear_loads(c, frame, op));
        if constexpr (kSecond) onto(*second, second_slot_loads_, linear_loads(c, frame, second_op));
      }
      team.barrier();  // every slot written
      const std::size_t n_shared = shared_grains_.size();
      for (std::size_t s = part_begin(n_shared, t); s < part_begin(n_shared, t + 1); ++s) {
        const std::uint32_t grain = shared_grains_[s];
        const auto sum = [&](std::vector<double>& into, const std::vector<SlotLoads>& slots) {
          std::fill_n(into.begin() + 3 * grain, 3, 0.0);
          for (std::uint32_t k = shared_offsets_[s]; k < shared_offsets_[s + 1]; ++k)
            subtract(into, grain, slots[shared_slots_[k]].force, slots[shared_slots_[k]].moment);
        };
        sum(out, slot_loads_);
        if constexpr (kSecond) sum(*second, second_slot_loads_);
      }
      team.barrier();  // every row summed
      const std::size_t first_row = 3 * part_begin(n_grains, t);
      const std::size_t end_row = 3 * part_begin(n_grains, t + 1);
      divide_by_inertia(out, first_row, end_row);
      if constexpr (kSecond) divide_by_inertia(*second, first_row, end_row);
    });
  }

  template <typename Apply>
  double power_iteration(const Apply& apply_op, std::vector<double>& v, const StabilityInput& in) const {
    std::vector<double> w(dofs());
    double lambda = 0.0;
    double v_norm = std::sqrt(dot_free(v, v));
    for (int it = 0; it < in.max_iterations; ++it) {
      if (v_norm == 0.0) return 0.0;
      divide_rows(v, v_norm);
      apply_op(v, w);
      const double next = std::sqrt(dot_free(w, w));
      v.swap(w);
      if (it > 10 && std::abs(next - lambda) <= in.tolerance * next) return next;
      lambda = next;
      v_norm = next;  // the norm of the new v, as a second sum would find it
    }
    return lambda;
  }
  double dot_free(const std::vector<double>& a, const std::vector<double>& b) const {
    double s = 0.0;
    for (std::size_t k = 0; k < a.size(); ++k) s += a[k] * b[k];
    return s;
  }
  // v /= n, on the threads (each its rows, as apply splits them).
  void divide_rows(std::vector<double>& v, double n) const {
    const std::size_t n_grains = v.size() / 3;
    ThreadTeam::local().run(threads_, [&](int t) {
      const std::size_t end = 3 * part_begin(n_grains, t + 1);
      for (std::size_t k = 3 * part_begin(n_grains, t); k < end; ++k) v[k] /= n;
    });
  }
  // Where thread t's part of n items begins (of the grains' rows, the contacts, the shared
  // grains): the even cut the step's loops use without a balance (thread_balance.h).
  std::size_t part_begin(std::size_t n, int t) const { return cut_begin(nullptr, threads_, t, n); }

  const Grains& grains_;
  int threads_;  // of apply's team runs
  std::vector<LinearContact> contacts_;
  std::vector<std::uint8_t> dof_free_;  // free_dof(k), a DOF each
  std::vector<double> dof_inertia_;     // inertia(k), kg or kg m^2
  // share_rows's layout: each grain's thread, or shared; the shared grains, and
  // from shared_offsets_[s] their slots in contact order; the slots' loads (N, N m) of apply's
  // operator and of its second.
  struct SlotLoads {
    Vec2 force;
    double moment = 0.0;
  };
  std::vector<std::uint8_t> owner_;
  std::vector<std::uint32_t> shared_grains_, shared_offsets_, shared_slots_;
  mutable std::vector<SlotLoads> slot_loads_, second_slot_loads_;
};

}  // namespace

double paper_eq38_dt(const Grains& grains, double k_n) {
  double m_min = std::numeric_limits<double>::infinity();
  for (double m : grains.m) m_min = std::min(m_min, m);
  return 0.75 * std::sqrt(m_min / k_n);
}

StabilityEstimate estimate_stability(const Grains& grains, const Walls& walls,
                                     const PairList& pairs, const StabilityInput& in,
                                     const StabilityEstimate* same_springs) {
  StabilityEstimate e;
  const NetworkOperator op(grains, walls, pairs, in);
  // Power iteration approaches the top of a tightly clustered spectrum from below and stops
  // short of it: on a 10x10 lattice at k_s/k_n = 0.1 it was 0.46% low after 400 iterations
  // (a dense eigensolve agrees with the converged value), which put dt 0.23% above the measured
  // limit. The margin keeps the estimate on the safe side.
  // The eigenvalues are reported as found; the limits below use them raised by this margin.
  constexpr double kShortfallMargin = 1.01;
  e.lambda_stiffness = same_springs ? same_springs->lambda_stiffness
                                     : op.largest_eigenvalue(Operator::stiffness, in);
  e.lambda_damping = op.largest_eigenvalue(Operator::damping, in);
  e.lambda_damping_uncapped = same_springs ? same_springs->lambda_damping_uncapped
                                           : op.largest_eigenvalue(Operator::damping_uncapped, in);
  e.gershgorin_stiffness =
      same_springs ? same_springs->gershgorin_stiffness : op.gershgorin(Operator::stiffness);
  const double inf = std::numeric_limits<double>::infinity();
  const double lk = kShortfallMargin * e.lambda_stiffness;
  const double lc = kShortfallMargin * e.lambda_damping;
  e.dt_springs_only = lk > 0.0 ? 2.0 / std::sqrt(lk) : inf;
  e.dt_dashpots_only = lc > 0.0 ? 2.0 / lc : inf;
  // Jury's limit h^2 lk + 2 h l < 4 for the damping eigenvalue l.
  auto limit = [&](double l) {
    return lk > 0.0 ? (std::sqrt(l * l + 4.0 * lk) - l) / lk : (l > 0.0 ? 2.0 / l : inf);
  };
  // Jury's criterion holds per mode: h^2 lambda_K,i + 2 h lambda_C,i < 4. The two maxima come
  // from different modes when the stiffest mode is lightly damped and the most damped one soft
  // (a sticking lattice: the uniform rotation loads the sliding springs and leaves the moment
  // dashpots idle, the counter-rotation the reverse), and limit(lc) is then too low (28% on a
  // lattice at c_theta = 1e-3 N m s/rad, docs/speed-accuracy-stability.md). The network's
  // limit is where the largest eigenvalue of h^2 M^-1 K + 2 h M^-1 C reaches 4 (exact where K
  // and C share their modes; measured safe where they do not): bisected in h between limit(l),
  // where that eigenvalue is at most h^2 lk + 2 h l = 4, and min(2/sqrt(lk), 2/l), where it is
  // at least 4.
  auto refined = [&](double l, Operator damping) {
    double lo = limit(l);
    if (!(lk > 0.0 && l > 0.0)) return lo;
    double hi = std::min(e.dt_springs_only, 2.0 / l);
    std::vector<double> v = op.random_start();  // each power iteration continues the last one
    while (hi / lo - 1.0 > 1e-3) {
      const double mid = std::sqrt(lo * hi);
      (kShortfallMargin * op.largest_combined(mid, damping, v, in) <= 4.0 ? lo : hi) = mid;
    }
    return lo;
  };
  e.dt_critical = refined(lc, Operator::damping);
  e.dt_uncapped = same_springs ? same_springs->dt_uncapped
                               : refined(kShortfallMargin * e.lambda_damping_uncapped,
                                         Operator::damping_uncapped);
  e.dt_paper_eq38 = paper_eq38_dt(grains, in.grain_contact->k_n);
  // Which term sets the limit: compare the two contributions h^2 lk and 2 h lc at the limit.
  const double h = e.dt_critical;
  const double spring_share = h * h * lk, damping_share = 2.0 * h * lc;
  if (spring_share > 3.0 * damping_share) e.limited_by = "springs";
  else if (damping_share > 3.0 * spring_share) e.limited_by = "dashpots";
  else e.limited_by = "springs and dashpots";
  return e;
}

}  // namespace rolldem
