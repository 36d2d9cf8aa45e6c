// Candidate pairs from Box2D's dynamic AABB tree, used as a Verlet list with a skin.
//
// Box2D is float32 and only ever sees scaled copies of bounding boxes: positions, forces and
// integration stay in double (MODEL.md; docs/design.md says why). Box2D fattens every box by
// b2_aabbExtension = 0.1 length units; coordinates are scaled by 0.1/skin so that margin is
// `skin` metres. A box is re-inserted only when a body's tight box leaves its fat box, and
// boxes are rounded outwards to float, so every pair of bodies that touch has overlapping fat
// boxes: a contact is never missed (tests/broad_phase_test.cpp checks against brute force).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include <box2d/b2_common.h>
#include <box2d/b2_dynamic_tree.h>

#include "grains.h"
#include "pair_edits.h"
#include "pair_key.h"
#include "simd_level.h"
#include "thread_balance.h"
#include "walls.h"

namespace rolldem {

// Box2D's own test in b2DynamicTree::MoveProxy (2.4.1, no displacement hint) of whether a proxy
// whose tree box is `tree_box` and whose tight box is now `tight` stays where it is: the tree box
// still contains the tight box, and is not larger than the tight box fattened five times over.
// Evaluated with the same float operations, so the answer is Box2D's; the comparisons of
// b2AABB::Contains joined with & rather than && (no branch, so that a loop of them vectorizes).
inline bool tree_box_still_valid(const b2AABB& tree_box, const b2AABB& tight) {
  const b2Vec2 margin(b2_aabbExtension, b2_aabbExtension);
  b2AABB huge;
  huge.lowerBound = (tight.lowerBound - margin) - 4.0f * margin;
  huge.upperBound = (tight.upperBound + margin) + 4.0f * margin;
  const auto contains = [](const b2AABB& outer, const b2AABB& inner) {
    return (outer.lowerBound.x <= inner.lowerBound.x) & (outer.lowerBound.y <= inner.lowerBound.y) &
           (inner.upperBound.x <= outer.upperBound.x) & (inner.upperBound.y <= outer.upperBound.y);
  };
  return contains(tree_box, tight) & contains(huge, tree_box);
}

// The tree box Box2D 2.4.1 keeps for a proxy (re)inserted with the box `inserted` and no
// displacement hint: `inserted` grown by b2_aabbExtension on each side, in float, the operations
// of b2DynamicTree::CreateProxy and MoveProxy (tests/broad_phase_test.cpp holds it to the tree).
inline b2AABB tree_box_of(const b2AABB& inserted) {
  const b2Vec2 margin(b2_aabbExtension, b2_aabbExtension);
  b2AABB box;
  box.lowerBound = inserted.lowerBound - margin;
  box.upperBound = inserted.upperBound + margin;
  return box;
}

// The centres (m) at which a grain of radius r (m) whose box was (re)inserted as `inserted` (Box2D
// units, `scale` per metre) passes the box test, conservatively: at any centre in [x_lo, x_hi] x
// [y_lo, y_hi] tree_box_still_valid(tree_box_of(inserted), its box) holds; outside, the test
// itself decides. Derived from the test's float operations with their rounding bounded
// (broad_phase.cpp), every bound rounded inwards to float; the range is empty (x_lo > x_hi)
// where none is sure. The leapfrog's box test (GrainBoxCheck::any_outside) compares centres with it
// instead of building the boxes: 4 comparisons a grain instead of ~40 operations.
struct CentreRange {
  float x_lo, x_hi, y_lo, y_hi;  // m
};
CentreRange centre_range(const b2AABB& inserted, double r, double scale);

// For the grains [begin, end): outside[i - begin] = 1 where grain i's box (BroadPhase's, in Box2D
// units `scale` per metre) has left its tree box, tree_box_of(inserted[i]), by
// tree_box_still_valid, or, with `ahead` > 0 (s), would have left it at x + v ahead; else 0
// (the velocities are read only then). One loop in the build `level` (simd_level.h); every
// build gives the same answers.
void mark_grains_outside(SimdLevel level, const Grains& g, const std::vector<b2AABB>& inserted,
                         double scale, std::size_t begin, std::size_t end, std::uint8_t* outside,
                         double ahead = 0.0);

// What the broad phase's future answers depend on, for a checkpoint. Box2D stores a body's
// fat box as the box it was last (re)inserted with, grown by b2_aabbExtension in float, so
// inserting the same boxes into a fresh tree gives the same fat boxes bit for bit; a query's
// answer, sorted, depends only on those fat boxes. The tree's shape is not needed.
struct BroadPhaseState {
  std::vector<b2AABB> grain_boxes, wall_boxes;  // as last inserted, Box2D units
  PairList pairs;                               // the candidate pairs, sorted
  std::int64_t reinsertions = 0;
};

// The box test of the grains at positions they are about to take, for the leapfrog: its build and
// the broad phase's arrays taken once a step (BroadPhase::box_check), so that each thread calls
// it on its grains without resolving the build or reading the broad phase again.
class GrainBoxCheck {
 public:
  // Grains [first, first + count) at centres (x[l], y[l]) with radii r[l] (m; l = i - first):
  // whether any of their boxes has left its tree box, as update's own test would find (true too
  // for a grain not yet in the tree): by their centre ranges, and where a centre lies outside
  // its range, by the test itself. The leapfrog asks this of the positions it has just written,
  // while they are in its registers and caches, so that the next update need not read every
  // grain again. Safe to call from several threads on different grains.
  bool any_outside(std::size_t first, std::size_t count, const double* x, const double* y,
                   const double* r) const;

 private:
  friend class BroadPhase;
  // How many of `count` centres lie outside their ranges; how many boxes outside their tree
  // boxes (broad_phase.cpp's builds).
  std::size_t (*out_of_range_)(const double*, const double*, const CentreRange*, std::size_t);
  std::size_t (*outside_)(const double*, const double*, const double*, const b2AABB*, double,
                          std::size_t);
  const CentreRange* ranges_;
  const b2AABB* inserted_;
  std::size_t grains_;  // in the tree
  double scale_;        // Box2D units per metre
};

class BroadPhase {
 public:
  explicit BroadPhase(double skin = 1e-3);  // skin, m (> 0)
  // Move-only: b2DynamicTree owns its nodes through a raw pointer and has no copy.
  BroadPhase(const BroadPhase&) = delete;
  BroadPhase& operator=(const BroadPhase&) = delete;
  BroadPhase(BroadPhase&&) noexcept = default;
  BroadPhase& operator=(BroadPhase&&) noexcept = default;

  // Brings the tree up to date with the bodies; returns true when some box was re-inserted,
  // in which case the candidate pairs are brought up to date, sorted, and edits() says how
  // they changed (empty when they did not). The test of which grains left their boxes
  // (mark_grains_outside, in the build `simd`) runs on `threads` threads (1 to 64,
  // thread_team.h), each on the grains that integrate_step advanced on it with `balance`
  // (first_grain_advanced); the re-insertions and queries that follow are serial, so the
  // result does not depend on the count.
  bool update(const Grains& grains, const Walls& walls, int threads = 1,
              SimdLevel simd = SimdLevel::best);
  const PairList& pairs() const { return pairs_; }

  // The same, on a pair list kept by the caller (the contact store's keys, so that the pairs
  // are stored once): `pairs` holds the candidates this broad phase last gave, and is edited in
  // place into the new ones; edits() then turns any array kept in its order (the histories)
  // likewise, until the next update. Once used so, pairs() is not kept up to date: hand it
  // over first with take_pairs(). `known`: what the caller knows of the grains since the
  // last update (BoxTestKnown).
  enum class BoxTestKnown : std::uint8_t {
    nothing,       // they may have been moved or resized by hand: test them all, their centre
                   // ranges from their radii as they are now
    some_outside,  // any_outside said so of some at their present positions, radii unchanged:
                   // test them all
    none_outside,  // any_outside said none was, of every grain at its present position, radii
                   // unchanged: the box test is not run again
  };
  bool update(const Grains& grains, const Walls& walls, int threads, PairList& pairs,
              SimdLevel simd = SimdLevel::best, const ThreadBalance* balance = nullptr,
              BoxTestKnown known = BoxTestKnown::nothing);
  // The leapfrog's box test (GrainBoxCheck) in the build `simd`, valid until the next update or
  // restore.
  GrainBoxCheck box_check(SimdLevel simd) const;
  // Updates told none_outside, so far (diagnostics, not checkpointed).
  std::int64_t box_tests_skipped() const { return box_tests_skipped_; }
  const PairEdits& edits() const { return edits_; }
  // Moves the pair list out (after restore(), to an owner that passes it to update()).
  PairList take_pairs() { return std::move(pairs_); }

  BroadPhaseState state() const;
  // A fresh tree holding `state`'s boxes; throws std::invalid_argument if its sizes do not
  // match the bodies or a pair names a body that does not exist.
  void restore(const BroadPhaseState& state, std::size_t grain_count, std::size_t wall_count);

  double skin() const { return skin_; }
  double scale() const { return scale_; }  // Box2D length units per metre (b2_aabbExtension / skin)
  // A grain moving at v is (re)inserted with its box swept along v over `seconds` (s, >= 0),
  // at most kMaxSweepSkins skins ahead on each axis, so that a fast grain stays inside its fat
  // box for up to 4 skins of travel instead of 1 and is re-inserted up to 4 times less often
  // (more would not help: Box2D re-inserts a box whose tree box reaches over 4 skins beyond
  // it). 0, the default: the plain box. Either way every pair that touches has overlapping fat
  // boxes; only the candidates beyond them differ.
  static constexpr double kMaxSweepSkins = 3.0;
  void set_sweep_time(double seconds) { sweep_time_ = seconds; }
  // When a rebuild is due (some grain's box has left its tree box), the boxes of the grains
  // whose boxes would leave within `seconds` at their present velocities (s, >= 0) are
  // re-inserted with it, so that grains in flight share rebuilds rather than each setting off
  // its own. 0, the default: only the boxes that have left. The pairs that touch are the
  // same either way.
  void set_anticipation_time(double seconds) { anticipation_time_ = seconds; }
  std::int64_t reinsertions() const { return reinsertions_; }  // boxes moved so far
  // Of the bodies whose boxes moved, those whose pairs before were looked up (bodies in some
  // pair; a full rebuild looks up none), so far; and of the updates that looked some up, those
  // that took them from a pass over the pair list rather than from the tree (many bodies
  // moved). Not checkpointed: diagnostics.
  std::int64_t pairs_before_lookups() const { return pairs_before_lookups_; }
  std::int64_t list_scans() const { return list_scans_; }
  // What one tree query for a body's pairs costs, in pairs of the list passed over: the pass
  // is taken when it is expected cheaper, i.e. when (bodies to look up) x this >= the list's
  // size. The default is near what the main job's rebuilds measured (a query 0.79 us, a pair
  // passed over 1.34 ns: 590 pairs; docs/benchmarks.md, session 15). 0 always asks the tree,
  // infinity always passes over the list. Either way the same pairs.
  static constexpr double kQueryCostInListPairs = 512.0;
  void set_query_cost(double list_pairs) { query_cost_ = list_pairs; }

  // Called back by b2DynamicTree::Query.
  bool QueryCallback(std::int32_t proxy_id);

 private:
  b2AABB grain_box(const Grains& g, std::size_t i) const;
  b2AABB wall_box(const Wall& w) const;
  std::int32_t create_proxy(const b2AABB& box, std::uint32_t body);
  void add_proxies(const Grains& grains, const Walls& walls);
  // pair_count_ counted afresh from `pairs`.
  void count_pairs(const PairList& pairs, std::size_t grain_count, std::size_t wall_count);
  // Both bodies of `p` in one pair more (change +1) or less (-1).
  void count_pair(PairKey p, int change, std::size_t grain_count);

  double skin_;
  double scale_;  // Box2D length units per metre
  double sweep_time_ = 0.0;  // s
  double anticipation_time_ = 0.0;  // s
  double query_cost_ = kQueryCostInListPairs;  // list pairs (set_query_cost)
  std::unique_ptr<b2DynamicTree> tree_;
  std::vector<std::int32_t> grain_proxy_, wall_proxy_;
  std::vector<b2AABB> grain_inserted_, wall_inserted_;  // box of the last (re)insertion
  // Per grain: centre_range of its inserted box and its radius when last computed: at each
  // (re)insertion and at each update told BoxTestKnown::nothing (the radius may have changed).
  std::vector<CentreRange> grain_range_;
  // Per body slot (slot_of in broad_phase.cpp): how many candidate pairs it is in. A body in
  // none, as most re-inserted grains are (thrown clear of the panel), has no pairs to look up.
  std::vector<std::uint32_t> pair_count_;
  // Per body slot: 1 while an update picks the moved bodies' pairs from the list, else 0.
  std::vector<std::uint8_t> moved_slot_;
  // The box test's threads' results, each written by its thread only, in lines of its own:
  // flags i - begin of its grains [begin, end) (its box left its tree box), padded with zeros
  // to whole words of eight, and how many are set.
  struct alignas(64) BoxTestScratch {
    std::vector<std::uint8_t> flags;
    std::size_t outside = 0;
  };
  std::vector<BoxTestScratch> box_test_;
  std::vector<std::size_t> box_test_first_;    // thread k's grains from box_test_first_[k]
  std::vector<std::uint32_t> moved_bodies_;
  PairList pairs_;
  // An update's pairs of the moved bodies: before (`before_`) and after (`found_`) their
  // re-insertion; of these, the ones that went and the ones that came.
  PairList before_, found_, lost_, added_;
  PairEdits edits_;
  std::uint32_t query_body_ = 0;
  PairList* query_into_ = nullptr;  // where QueryCallback writes (set a query)
  std::int64_t reinsertions_ = 0;
  std::int64_t pairs_before_lookups_ = 0;
  std::int64_t list_scans_ = 0;
  std::int64_t box_tests_skipped_ = 0;
};

}  // namespace rolldem
