#include "broad_phase.h"

#include <box2d/b2_common.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <iterator>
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

// One loop over the grains' arrays that the compiler vectorizes (mark_grains_outside): x, y, r
// of GrainFields (grain_records.h), and vx, vy only for kAhead, where a grain is marked too when
// its box would have left at x + v ahead (ahead in s).
template <bool kAhead>
[[gnu::always_inline]] inline void mark_outside(const GrainFields& a, double ahead,
                                                const b2AABB* __restrict inserted, double scale,
                                                std::uint8_t* __restrict outside,
                                                std::size_t begin, std::size_t end) {
  const double* __restrict x = a.x;
  const double* __restrict y = a.y;
  const double* __restrict r = a.r;
  const double* __restrict vx = a.vx;
  const double* __restrict vy = a.vy;
  for (std::size_t i = begin; i < end; ++i) {
    const b2AABB tree_box = tree_box_of(inserted[i]);
    bool out = !tree_box_still_valid(tree_box, grain_box_of(x[i], y[i], r[i], scale));
    if constexpr (kAhead)
      out |= !tree_box_still_valid(
          tree_box, grain_box_of(x[i] + vx[i] * ahead, y[i] + vy[i] * ahead, r[i], scale));
    outside[i - begin] = out;
  }
}

// One build of it per instruction set and kAhead; the bodies are the same source.
using MarkFn = void (*)(const GrainFields&, double, const b2AABB*, double, std::uint8_t*,
                        std::size_t, std::size_t);
template <bool kAhead>
void mark_baseline(const GrainFields& a, double ahead, const b2AABB* inserted, double scale,
                   std::uint8_t* outside, std::size_t begin, std::size_t end) {
  mark_outside<kAhead>(a, ahead, inserted, scale, outside, begin, end);
}
template <bool kAhead>
ROLLDEM_BUILD_AVX2 void mark_avx2(const GrainFields& a, double ahead, const b2AABB* inserted,
                                   double scale, std::uint8_t* outside, std::size_t begin,
                                   std::size_t end) {
  mark_outside<kAhead>(a, ahead, inserted, scale, outside, begin, end);
}
template <bool kAhead>
ROLLDEM_BUILD_AVX512 void mark_avx512(const GrainFields& a, double ahead, const b2AABB* inserted,
                                       double scale, std::uint8_t* outside, std::size_t begin,
                                       std::size_t end) {
  mark_outside<kAhead>(a, ahead, inserted, scale, outside, begin, end);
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
  const GrainFields arrays = grain_fields(g);
  mark(arrays, ahead, inserted.data(), scale, outside, begin, end);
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
                        SimdLevel simd, const ThreadBalance* balance, double* grain_records) {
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
  // Marks and counts each thread's grains outside now, or within `ahead` seconds; writes their
  // records too when given `records`.
  const auto run_box_test = [&](double ahead, double* records) {
    ThreadTeam::local().run(blocks, [&](int k) {
      BoxTestScratch& mine = box_test_[k];
      const std::size_t begin = box_test_first_[k], end = box_test_first_[k + 1];
      mark_grains_outside(simd, grains, grain_inserted_, scale_, begin, end, mine.flags.data(),
                          ahead);
      if (records) write_grain_records(simd, grain_fields(grains), begin, end, records);
      std::size_t outside = 0;
      scan(mine, begin, end, [&](std::size_t) { ++outside; });
      mine.outside = outside;
    });
  };
  run_box_test(0.0, grain_records);
  // When some grain has left its box, the pairs are rebuilt: with them the boxes of the
  // grains that would leave within the anticipation time (set_anticipation_time), so that the
  // next rebuilds come fewer (a flying grain leaves its box every few tens of steps, each at
  // its own step). Re-inserting a box early changes the candidates, never a touching pair.
  if (!grown && anticipation_time_ > 0.0 &&
      std::any_of(box_test_.begin(), box_test_.end(),
                  [](const BoxTestScratch& t) { return t.outside > 0; }))
    run_box_test(anticipation_time_, nullptr);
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
    (wall ? wall_inserted_[body & ~PairKey::wall_bit] : grain_inserted_[body]) = box;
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
