#include "broad_phase.h"

#include <box2d/b2_common.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <string>

#include "grain_records.h"
#include "integrator.h"
#include "thread_team.h"

namespace rolldem {

namespace {

// Float conversions that never move a box edge inwards: conversion to the nearest float is
// off by at most |v| 2^-24, so stepping out by |v| 2^-22 (plus a tiny absolute amount for
// v ~ 0) first keeps the float on the outer side, without a branch.
constexpr double kOutward = 0x1p-22;
constexpr double kTiny = 1e-30;
float round_down(double v) { return static_cast<float>(v - std::abs(v) * kOutward - kTiny); }
float round_up(double v) { return static_cast<float>(v + std::abs(v) * kOutward + kTiny); }

b2AABB scaled_box(double x0, double y0, double x1, double y1, double scale) {
  b2AABB box;
  box.lowerBound.Set(round_down(x0 * scale), round_down(y0 * scale));
  box.upperBound.Set(round_up(x1 * scale), round_up(y1 * scale));
  return box;
}

// A grain's box: its centre (x, y) +- its radius r, in Box2D units (`scale` per metre), never
// inside the exact one (BroadPhase::grain_box).
b2AABB grain_box_of(double x, double y, double r, double scale) {
  return scaled_box(x - r, y - r, x + r, y + r, scale);
}

// Bounds for centre_range: the smallest float at least `v`, the largest at most.
float float_at_least(double v) {
  float f = static_cast<float>(v);
  if (static_cast<double>(f) < v) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  return f;
}
float float_at_most(double v) {
  float f = static_cast<float>(v);
  if (static_cast<double>(f) > v) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
  return f;
}
// A centre bound v (m) of a grain of radius r moved up (true) or down by 2^-40 (|v| + r) + 1e-300:
// more than the rounding of the test's own c -+ r and (c -+ r) s, and of the bound's arithmetic.
double inwards(double v, double r, bool up) {
  const double slack = (std::abs(v) + r) * 0x1p-40 + 1e-300;
  return up ? v + slack : v - slack;
}

// One grain's box test: whether its box at (x, y) with radius r has left the tree box of
// `inserted`, or with kAhead would have at x + v ahead (ahead in s).
template <bool kAhead>
[[gnu::always_inline]] inline bool outside_box(const b2AABB& inserted, double x, double y, double r,
                                               double vx, double vy, double ahead, double scale) {
  const b2AABB tree_box = tree_box_of(inserted);
  bool out = !tree_box_still_valid(tree_box, grain_box_of(x, y, r, scale));
  if constexpr (kAhead)
    out |= !tree_box_still_valid(tree_box, grain_box_of(x + vx * ahead, y + vy * ahead, r, scale));
  return out;
}
// The test of `count` grains from their fields in arrays (x, y, r; vx, vy for kAhead): one loop
// that the compiler vectorizes.
template <bool kAhead>
[[gnu::always_inline]] inline void mark_fields(
    const double* __restrict x, const double* __restrict y, const double* __restrict r,
    const double* __restrict vx, const double* __restrict vy, double ahead,
    const b2AABB* __restrict inserted, double scale, std::uint8_t* __restrict outside,
    std::size_t count) {
  for (std::size_t l = 0; l < count; ++l)
    outside[l] = outside_box<kAhead>(inserted[l], x[l], y[l], r[l], vx[l], vy[l], ahead, scale);
}
// Grains [begin, end)'s test (mark_grains_outside) from their records: 64 at a time staged as
// fields (kWidth records at a time loaded whole and transposed, kWidth the build's register
// width in doubles, grain_records.h; the rest one by one), then tested by mark_fields.
template <int kWidth, bool kAhead>
[[gnu::always_inline]] inline void mark_outside(const double* __restrict records, double ahead,
                                                const b2AABB* __restrict inserted, double scale,
                                                std::uint8_t* __restrict outside, std::size_t begin,
                                                std::size_t end) {
  constexpr std::size_t kChunk = 64;  // grains whose fields are staged at a time
  alignas(64) double x[kChunk], y[kChunk], r[kChunk], vx[kChunk], vy[kChunk];
  for (std::size_t first = begin; first < end; first += kChunk) {
    const std::size_t count = std::min(kChunk, end - first);
    std::size_t l = 0;
    for (; l + kWidth <= count; l += kWidth) {
      FieldVector<kWidth> fields[kGrainRecordDoubles];
      load_fields<kWidth>(records + kGrainRecordDoubles * (first + l), fields);
      store_vector(x + l, fields[slot_x]);
      store_vector(y + l, fields[slot_y]);
      store_vector(r + l, fields[slot_r]);
      if constexpr (kAhead) {
        store_vector(vx + l, fields[slot_vx]);
        store_vector(vy + l, fields[slot_vy]);
      }
    }
    for (; l < count; ++l) {
      const double* grain = records + kGrainRecordDoubles * (first + l);
      x[l] = grain[slot_x], y[l] = grain[slot_y], r[l] = grain[slot_r];
      vx[l] = grain[slot_vx], vy[l] = grain[slot_vy];
    }
    mark_fields<kAhead>(x, y, r, vx, vy, ahead, inserted + first, scale, outside + (first - begin),
                        count);
  }
}

// How many of `count` grains from their fields in arrays have left their tree boxes (the
// leapfrog's test, GrainBoxCheck).
[[gnu::always_inline]] inline std::size_t count_outside(const double* __restrict x,
                                                        const double* __restrict y,
                                                        const double* __restrict r,
                                                        const b2AABB* __restrict inserted,
                                                        double scale, std::size_t count) {
  std::size_t outside = 0;
  for (std::size_t l = 0; l < count; ++l)
    outside += outside_box<false>(inserted[l], x[l], y[l], r[l], 0.0, 0.0, 0.0, scale);
  return outside;
}
using CountFn = std::size_t (*)(const double*, const double*, const double*, const b2AABB*, double,
                                std::size_t);
std::size_t count_baseline(const double* x, const double* y, const double* r,
                           const b2AABB* inserted, double scale, std::size_t count) {
  return count_outside(x, y, r, inserted, scale, count);
}
ROLLDEM_BUILD_AVX2 std::size_t count_avx2(const double* x, const double* y, const double* r,
                                          const b2AABB* inserted, double scale, std::size_t count) {
  return count_outside(x, y, r, inserted, scale, count);
}
ROLLDEM_BUILD_AVX512 std::size_t count_avx512(const double* x, const double* y, const double* r,
                                              const b2AABB* inserted, double scale,
                                              std::size_t count) {
  return count_outside(x, y, r, inserted, scale, count);
}

// One build of it per instruction set and kAhead; the bodies are the same source.
using MarkFn = void (*)(const double*, double, const b2AABB*, double, std::uint8_t*, std::size_t,
                        std::size_t);
template <bool kAhead>
void mark_baseline(const double* records, double ahead, const b2AABB* inserted, double scale,
                   std::uint8_t* outside, std::size_t begin, std::size_t end) {
  mark_outside<2, kAhead>(records, ahead, inserted, scale, outside, begin, end);
}
template <bool kAhead>
ROLLDEM_BUILD_AVX2 void mark_avx2(const double* records, double ahead, const b2AABB* inserted,
                                  double scale, std::uint8_t* outside, std::size_t begin,
                                  std::size_t end) {
  mark_outside<4, kAhead>(records, ahead, inserted, scale, outside, begin, end);
}
template <bool kAhead>
ROLLDEM_BUILD_AVX512 void mark_avx512(const double* records, double ahead, const b2AABB* inserted,
                                      double scale, std::uint8_t* outside, std::size_t begin,
                                      std::size_t end) {
  mark_outside<8, kAhead>(records, ahead, inserted, scale, outside, begin, end);
}

std::uint32_t slot_of(std::uint32_t body, std::size_t grain_count) {
  return (body & PairKey::wall_bit) ? static_cast<std::uint32_t>(grain_count) +
                                          (body & ~PairKey::wall_bit)
                                    : body;
}

}  // namespace

BroadPhase::BroadPhase(double skin)
    : skin_(skin), scale_(b2_aabbExtension / skin), tree_(std::make_unique<b2DynamicTree>()) {}

void mark_grains_outside(SimdLevel level, const Grains& g, const std::vector<b2AABB>& inserted,
                         double scale, std::size_t begin, std::size_t end, std::uint8_t* outside,
                         double ahead) {
  const MarkFn mark =
      ahead > 0.0
          ? build_for<MarkFn>(level, mark_baseline<true>, mark_avx2<true>, mark_avx512<true>)
          : build_for<MarkFn>(level, mark_baseline<false>, mark_avx2<false>, mark_avx512<false>);
  mark(g.records.data(), ahead, inserted.data(), scale, outside, begin, end);
}

namespace {

// One axis of centre_range: the centres c for which the box [c - r, c + r] (m; in Box2D units
// v = (c - r) s and w = (c + r) s, rounded outwards by round_down / round_up to lo and hi) passes
// the test against the tree box [T1, T2] = inserted -+ M (M = b2_aabbExtension):
//  - T1 <= lo: round_down gives float(v - |v| 2^-22 - 1e-30), at least T1 (a float) once
//    v - |v| 2^-22 - 1e-30 >= T1, which holds once v >= T1 + |T1| 2^-21 + 2e-30 (for |v| near
//    |T1|, 1 / (1 - 2^-22) < 1 + 2^-21 with room);
//  - hi <= T2 likewise once w <= T2 - |T2| 2^-21 - 2e-30;
//  - the box not too small for the tree box, (lo - M) - 4M <= T1 in float: lo <= v (round_down
//    rounds v down by at least |v| 2^-22 before the float's half ulp, |v| 2^-24), and two float
//    subtractions round by at most an ulp of |T1| + 5M each, so it holds once
//    v <= T1 + 5M - 4 ulp, ulp = (|T1| + 5M) 2^-23;
//  - and (hi + M) + 4M >= T2 once w >= T2 - 5M + 4 ulp of |T2| + 5M.
// Each bound on c then moved inwards by far more than the double arithmetic's rounding.
void axis_range(float inserted_lo, float inserted_hi, double r, double scale, float& c_lo,
                float& c_hi) {
  const float margin = b2_aabbExtension;
  const double t1 = static_cast<float>(inserted_lo - margin);
  const double t2 = static_cast<float>(inserted_hi + margin);
  const double big_margin = 5.0 * margin;
  const double ulp1 = (std::abs(t1) + big_margin) * 0x1p-23;
  const double ulp2 = (std::abs(t2) + big_margin) * 0x1p-23;
  const double v_min = t1 + std::abs(t1) * 0x1p-21 + 2e-30;
  const double v_max = t1 + big_margin - 4.0 * ulp1;
  const double w_max = t2 - std::abs(t2) * 0x1p-21 - 2e-30;
  const double w_min = t2 - big_margin + 4.0 * ulp2;
  const double lo =
      std::max(inwards(v_min / scale + r, r, true), inwards(w_min / scale - r, r, true));
  const double hi =
      std::min(inwards(v_max / scale + r, r, false), inwards(w_max / scale - r, r, false));
  c_lo = float_at_least(lo);
  c_hi = float_at_most(hi);
}

}  // namespace

CentreRange centre_range(const b2AABB& inserted, double r, double scale) {
  CentreRange out;
  axis_range(inserted.lowerBound.x, inserted.upperBound.x, r, scale, out.x_lo, out.x_hi);
  axis_range(inserted.lowerBound.y, inserted.upperBound.y, r, scale, out.y_lo, out.y_hi);
  return out;
}

namespace {

// How many of `count` centres lie outside their ranges (the leapfrog's first test).
[[gnu::always_inline]] inline std::size_t count_out_of_range(const double* __restrict x,
                                                             const double* __restrict y,
                                                             const CentreRange* __restrict range,
                                                             std::size_t count) {
  std::size_t out = 0;
  for (std::size_t l = 0; l < count; ++l)
    out += !((x[l] >= range[l].x_lo) & (x[l] <= range[l].x_hi) & (y[l] >= range[l].y_lo) &
             (y[l] <= range[l].y_hi));
  return out;
}
using RangeFn = std::size_t (*)(const double*, const double*, const CentreRange*, std::size_t);
std::size_t range_baseline(const double* x, const double* y, const CentreRange* range,
                           std::size_t count) {
  return count_out_of_range(x, y, range, count);
}
ROLLDEM_BUILD_AVX2 std::size_t range_avx2(const double* x, const double* y,
                                          const CentreRange* range, std::size_t count) {
  return count_out_of_range(x, y, range, count);
}
ROLLDEM_BUILD_AVX512 std::size_t range_avx512(const double* x, const double* y,
                                              const CentreRange* range, std::size_t count) {
  return count_out_of_range(x, y, range, count);
}

}  // namespace

bool GrainBoxCheck::any_outside(std::size_t first, std::size_t count, const double* x,
                                const double* y, const double* r) const {
  if (first + count > grains_) return true;  // not all in the tree yet
  if (out_of_range_(x, y, ranges_ + first, count) == 0) return false;
  return outside_(x, y, r, inserted_ + first, scale_, count) > 0;
}

GrainBoxCheck BroadPhase::box_check(SimdLevel simd) const {
  GrainBoxCheck check;
  check.out_of_range_ = build_for<RangeFn>(simd, range_baseline, range_avx2, range_avx512);
  check.outside_ = build_for<CountFn>(simd, count_baseline, count_avx2, count_avx512);
  check.ranges_ = grain_range_.data();
  check.inserted_ = grain_inserted_.data();
  check.grains_ = grain_range_.size();
  check.scale_ = scale_;
  return check;
}

b2AABB BroadPhase::grain_box(const Grains& g, std::size_t i) const {
  // The sweep along each axis, m: at most kMaxSweepSkins skins, none for a non-finite velocity
  // (the run's stability check reports that). Without a sweep time it adds +-0: the plain box,
  // bit for bit.
  const double reach = kMaxSweepSkins * skin_;
  const auto sweep = [&](double v) {
    const double s = v * sweep_time_;
    return std::isnan(s) ? 0.0 : std::clamp(s, -reach, reach);
  };
  const double sx = sweep(g.vx[i]), sy = sweep(g.vy[i]), r = g.r[i];
  return scaled_box(g.x[i] - r + std::min(sx, 0.0), g.y[i] - r + std::min(sy, 0.0),
                    g.x[i] + r + std::max(sx, 0.0), g.y[i] + r + std::max(sy, 0.0), scale_);
}

b2AABB BroadPhase::wall_box(const Wall& w) const {
  return scaled_box(std::min(w.p0.x, w.p1.x), std::min(w.p0.y, w.p1.y), std::max(w.p0.x, w.p1.x),
                    std::max(w.p0.y, w.p1.y), scale_);
}

// The body code rides in the proxy's user data (no table by proxy id beside the tree).
std::int32_t BroadPhase::create_proxy(const b2AABB& box, std::uint32_t body) {
  return tree_->CreateProxy(box, reinterpret_cast<void*>(static_cast<std::uintptr_t>(body)));
}

void BroadPhase::add_proxies(const Grains& grains, const Walls& walls) {
  while (grain_proxy_.size() < grains.size()) {
    const auto i = static_cast<std::uint32_t>(grain_proxy_.size());
    grain_inserted_.push_back(grain_box(grains, i));
    grain_range_.push_back(centre_range(grain_inserted_.back(), grains.r[i], scale_));
    grain_proxy_.push_back(create_proxy(grain_inserted_.back(), i));
  }
  while (wall_proxy_.size() < walls.size()) {
    const auto k = static_cast<std::uint32_t>(wall_proxy_.size());
    wall_inserted_.push_back(wall_box(walls[k]));
    wall_proxy_.push_back(create_proxy(wall_inserted_.back(), PairKey::wall_bit | k));
  }
}

bool BroadPhase::update(const Grains& grains, const Walls& walls, int threads, SimdLevel simd) {
  return update(grains, walls, threads, pairs_, simd);
}

bool BroadPhase::update(const Grains& grains, const Walls& walls, int threads, PairList& pairs,
                        SimdLevel simd, const ThreadBalance* balance, BoxTestKnown known) {
  moved_bodies_.clear();
  edits_.clear();
  const bool grown = grain_proxy_.size() < grains.size() || wall_proxy_.size() < walls.size();
  if (grown) {
    // New bodies: query every body afresh; the list found replaces the old one.
    add_proxies(grains, walls);
    for (std::uint32_t i = 0; i < grains.size(); ++i) moved_bodies_.push_back(i);
    for (std::uint32_t k = 0; k < walls.size(); ++k) moved_bodies_.push_back(PairKey::wall_bit | k);
  }
  const b2Vec2 no_displacement(0.0f, 0.0f);
  // Most steps move no box: find the few grains that left theirs in parallel, then let Box2D
  // re-insert those (MoveProxy applies the same test again). The tree boxes are computed from
  // the inserted ones, which lie in grain order, rather than read from the tree's nodes.
  // Each thread marks and counts its grains in its own lines (BoxTestScratch); only a count
  // crosses to the caller, and a thread's flags only when it found a grain outside.
  const std::size_t n = grains.size();
  const int blocks = std::clamp(threads, 1, ThreadBalance::kMaxThreads);
  box_test_first_.resize(static_cast<std::size_t>(blocks) + 1);
  bool recut = box_test_.size() != static_cast<std::size_t>(blocks);
  for (int k = 0; k <= blocks; ++k) {
    // Written only when it moves: the workers read it, from the caller's core if written.
    const std::size_t first = first_grain_advanced(balance, blocks, k, n);
    if (box_test_first_[k] == first) continue;
    box_test_first_[k] = first;
    recut = true;
  }
  if (recut) {  // sized here, not on the workers, which must not allocate (nor throw)
    box_test_.resize(static_cast<std::size_t>(blocks));
    for (int k = 0; k < blocks; ++k) {
      // Padded with zeros to whole words of eight flags, for the scan.
      const std::size_t count = box_test_first_[k + 1] - box_test_first_[k];
      box_test_[k].flags.assign((count + 7) / 8 * 8, 0);
    }
  }
  // Flags i - begin of [begin, end): eight a word, nearly all 0. Calls found(i) for each set.
  const auto scan = [](const BoxTestScratch& t, std::size_t begin, std::size_t end,
                       const auto& found) {
    for (std::size_t word = 0; word < end - begin; word += 8) {
      std::uint64_t flags;
      std::memcpy(&flags, t.flags.data() + word, sizeof flags);
      if (flags == 0) continue;
      for (std::size_t i = word; i < word + 8; ++i)
        if (t.flags[i]) found(begin + i);
    }
  };
  // Marks and counts each thread's grains outside now, or within `ahead` seconds.
  const auto run_box_test = [&](double ahead) {
    ThreadTeam::local().run(blocks, [&](int k) {
      BoxTestScratch& mine = box_test_[k];
      const std::size_t begin = box_test_first_[k], end = box_test_first_[k + 1];
      mark_grains_outside(simd, grains, grain_inserted_, scale_, begin, end, mine.flags.data(),
                          ahead);
      if (ahead == 0.0 && known == BoxTestKnown::nothing)  // the radii may have changed
        for (std::size_t i = begin; i < end; ++i)
          grain_range_[i] = centre_range(grain_inserted_[i], grains.r[i], scale_);
      std::size_t outside = 0;
      scan(mine, begin, end, [&](std::size_t) { ++outside; });
      mine.outside = outside;
    });
  };
  if (known == BoxTestKnown::none_outside && !grown) {
    for (BoxTestScratch& t : box_test_) t.outside = 0;
    ++box_tests_skipped_;
  } else {
    run_box_test(0.0);
  }
  // When some grain has left its box, the pairs are rebuilt: with them the boxes of the
  // grains that would leave within the anticipation time (set_anticipation_time), so that the
  // next rebuilds come fewer (a flying grain leaves its box every few tens of steps, each at
  // its own step). Re-inserting a box early changes the candidates, never a touching pair.
  if (!grown && anticipation_time_ > 0.0 &&
      std::any_of(box_test_.begin(), box_test_.end(),
                  [](const BoxTestScratch& t) { return t.outside > 0; }))
    run_box_test(anticipation_time_);
  // The bodies whose boxes leave: the grains found outside, and the walls by the same test.
  // On a full rebuild every body is queried (moved_bodies_ names all), else only these.
  const std::size_t first_leaving = moved_bodies_.size();
  for (int k = 0; k < blocks; ++k) {
    if (box_test_[k].outside == 0) continue;
    scan(box_test_[k], box_test_first_[k], box_test_first_[k + 1], [&](std::size_t i) {
      moved_bodies_.push_back(static_cast<std::uint32_t>(i));
    });
  }
  for (std::size_t k = 0; k < walls.size(); ++k)
    if (!tree_box_still_valid(tree_box_of(wall_inserted_[k]), wall_box(walls[k])))
      moved_bodies_.push_back(PairKey::wall_bit | static_cast<std::uint32_t>(k));
  if (moved_bodies_.empty()) return false;
  const std::size_t grain_count = grains.size();
  const auto proxy_of = [&](std::uint32_t body) {
    return (body & PairKey::wall_bit) ? wall_proxy_[body & ~PairKey::wall_bit] : grain_proxy_[body];
  };
  const auto query = [&](std::uint32_t body, PairList& into) {
    query_body_ = body;
    query_into_ = &into;
    tree_->Query(this, tree_->GetFatAABB(proxy_of(body)));
  };
  // Their pairs before, not on a full rebuild (the whole list is replaced). The list holds
  // exactly the pairs whose fat boxes overlap (a pair between bodies that stay keeps its boxes,
  // and a leaving body's pairs are found again below), so a body's pairs before are the list's
  // pairs that name it, and a body in none (most grains thrown clear) has none to look up. Two
  // ways find the same set: the tree, queried for each body's present fat box, or one pass over
  // the list picking the pairs that name a flagged body; the one expected cheaper
  // (set_query_cost).
  before_.clear();
  bool before_sorted = true;
  if (!grown) {
    std::size_t in_pairs = 0;
    for (std::size_t m = first_leaving; m < moved_bodies_.size(); ++m)
      in_pairs += pair_count_[slot_of(moved_bodies_[m], grain_count)] > 0;
    pairs_before_lookups_ += static_cast<std::int64_t>(in_pairs);
    if (static_cast<double>(in_pairs) * query_cost_ < static_cast<double>(pairs.size())) {
      for (std::size_t m = first_leaving; m < moved_bodies_.size(); ++m)
        if (pair_count_[slot_of(moved_bodies_[m], grain_count)] > 0) query(moved_bodies_[m], before_);
      before_sorted = false;
    } else if (in_pairs > 0) {
      moved_slot_.resize(pair_count_.size());  // all 0 between updates
      for (std::size_t m = first_leaving; m < moved_bodies_.size(); ++m)
        moved_slot_[slot_of(moved_bodies_[m], grain_count)] = 1;
      for (const PairKey p : pairs)
        if (moved_slot_[p.a] | moved_slot_[slot_of(p.b, grain_count)]) before_.push_back(p);
      for (std::size_t m = first_leaving; m < moved_bodies_.size(); ++m)
        moved_slot_[slot_of(moved_bodies_[m], grain_count)] = 0;
      ++list_scans_;
    }
  }
  // Re-inserted (MoveProxy applies the box test again).
  std::int64_t reinserted = 0;
  for (std::size_t m = first_leaving; m < moved_bodies_.size(); ++m) {
    const std::uint32_t body = moved_bodies_[m];
    const bool wall = (body & PairKey::wall_bit) != 0;
    const b2AABB box = wall ? wall_box(walls[body & ~PairKey::wall_bit]) : grain_box(grains, body);
    if (!tree_->MoveProxy(proxy_of(body), box, no_displacement)) continue;
    if (wall) {
      wall_inserted_[body & ~PairKey::wall_bit] = box;
    } else {
      grain_inserted_[body] = box;
      grain_range_[body] = centre_range(box, grains.r[body], scale_);
    }
    ++reinserted;
  }
  if (grown) {
    moved_bodies_.resize(first_leaving);  // they are among all the bodies already
    reinserted = static_cast<std::int64_t>(moved_bodies_.size());
  }
  reinsertions_ += reinserted;
  // Their pairs after, from their new fat boxes.
  found_.clear();
  for (std::size_t m = grown ? 0 : first_leaving; m < moved_bodies_.size(); ++m)
    query(moved_bodies_[m], found_);
  std::sort(found_.begin(), found_.end());
  found_.erase(std::unique(found_.begin(), found_.end()), found_.end());
  if (grown) {
    // Every body queried: found_ is the new list; the pair counts (their slots renumbered)
    // counted afresh.
    edits_.plan_between(pairs, found_);
    pairs = found_;
    count_pairs(pairs, grains.size(), walls.size());
  } else {
    if (!before_sorted) {  // a pair of two moved bodies is found from each
      std::sort(before_.begin(), before_.end());
      before_.erase(std::unique(before_.begin(), before_.end()), before_.end());
    }
    lost_.clear();
    added_.clear();
    std::set_difference(before_.begin(), before_.end(), found_.begin(), found_.end(),
                        std::back_inserter(lost_));
    std::set_difference(found_.begin(), found_.end(), before_.begin(), before_.end(),
                        std::back_inserter(added_));
    edits_.plan(pairs, lost_, added_);
    edits_.move_kept(pairs);
    std::size_t j = 0;
    edits_.for_each_inserted([&](std::uint32_t c) { pairs[c] = added_[j++]; });
    for (const PairKey p : lost_) count_pair(p, -1, grain_count);
    for (const PairKey p : added_) count_pair(p, +1, grain_count);
  }
  // A full rebuild (the first one, or one where bodies were added, or most moved) finds each
  // pair twice: its buffers then have room for up to twice the pairs, 16 bytes a pair kept for
  // nothing. Give them back, and likewise the list of moved bodies when it named every body
  // (4 bytes a grain); other rebuilds, the usual ones, keep their buffers and allocate nothing.
  for (PairList* v : {&before_, &found_, &lost_, &added_})
    if (v->capacity() > pairs.size() + pairs.size() / 2 + 1024) PairList().swap(*v);
  if (grown && moved_bodies_.capacity() > 1024) std::vector<std::uint32_t>().swap(moved_bodies_);
  return true;
}

void BroadPhase::count_pairs(const PairList& pairs, std::size_t grain_count,
                             std::size_t wall_count) {
  pair_count_.assign(grain_count + wall_count, 0);
  for (const PairKey& p : pairs) count_pair(p, +1, grain_count);
}

void BroadPhase::count_pair(PairKey p, int change, std::size_t grain_count) {
  pair_count_[p.a] += static_cast<std::uint32_t>(change);  // modulo 2^32: -1 takes one off
  pair_count_[slot_of(p.b, grain_count)] += static_cast<std::uint32_t>(change);
}

BroadPhaseState BroadPhase::state() const {
  return {grain_inserted_, wall_inserted_, pairs_, reinsertions_};
}

void BroadPhase::restore(const BroadPhaseState& state, std::size_t grain_count,
                         std::size_t wall_count) {
  if (state.grain_boxes.size() != grain_count || state.wall_boxes.size() != wall_count)
    throw std::invalid_argument("broad phase state for " +
                                std::to_string(state.grain_boxes.size()) + " grains and " +
                                std::to_string(state.wall_boxes.size()) + " walls, not " +
                                std::to_string(grain_count) + " and " +
                                std::to_string(wall_count));
  for (const PairKey& p : state.pairs)
    if (p.a >= grain_count || (p.is_wall() ? p.wall_index() >= wall_count : p.b >= grain_count ||
                                                                                 p.b <= p.a))
      throw std::invalid_argument("broad phase state names a pair of bodies that do not exist");
  if (!std::is_sorted(state.pairs.begin(), state.pairs.end()))
    throw std::invalid_argument("broad phase state's pairs are not sorted");
  tree_ = std::make_unique<b2DynamicTree>();
  grain_proxy_.clear();
  wall_proxy_.clear();
  grain_inserted_.clear();
  wall_inserted_.clear();
  for (std::uint32_t i = 0; i < grain_count; ++i)
    grain_proxy_.push_back(create_proxy(state.grain_boxes[i], i));
  for (std::uint32_t k = 0; k < wall_count; ++k)
    wall_proxy_.push_back(create_proxy(state.wall_boxes[k], PairKey::wall_bit | k));
  grain_inserted_ = state.grain_boxes;
  wall_inserted_ = state.wall_boxes;
  // No radii here: ranges that hold no centre, until the next update's box test computes them.
  const float inf = std::numeric_limits<float>::infinity();
  grain_range_.assign(grain_count, CentreRange{inf, -inf, inf, -inf});
  pairs_ = state.pairs;
  count_pairs(pairs_, grain_count, wall_count);
  edits_.clear();
  reinsertions_ = state.reinsertions;
}

bool BroadPhase::QueryCallback(std::int32_t proxy_id) {
  const auto other =
      static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(tree_->GetUserData(proxy_id)));
  if (other == query_body_) return true;
  const bool self_wall = (query_body_ & PairKey::wall_bit) != 0;
  const bool other_wall = (other & PairKey::wall_bit) != 0;
  if (self_wall && other_wall) return true;
  PairKey key;
  if (self_wall) key = {other, query_body_};
  else if (other_wall) key = {query_body_, other};
  else key = {std::min(other, query_body_), std::max(other, query_body_)};
  query_into_->push_back(key);
  return true;
}

}  // namespace rolldem
