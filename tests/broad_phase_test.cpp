// The Box2D broad phase used as a Verlet list: against brute force O(N^2) on moving random
// configurations, no touching pair (grain-grain or grain-wall) is ever missing, and the
// candidate list is sorted and unique.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <stdexcept>
#include <random>
#include <set>
#include <vector>

#include <type_traits>
#include <utility>

#include <unistd.h>

#include <box2d/b2_collision.h>
#include <box2d/b2_common.h>

#include "broad_phase.h"
#include "simulation.h"
#include "walls.h"

using namespace rolldem;

namespace {

// Pairs that touch now (overlap >= 0, boundary included), in the broad phase's key order.
PairList touching_pairs(const Grains& g, const Walls& walls) {
  PairList out;
  for (std::uint32_t i = 0; i < g.size(); ++i) {
    for (std::uint32_t j = i + 1; j < g.size(); ++j) {
      const double dx = g.x[i] - g.x[j], dy = g.y[i] - g.y[j], reach = g.r[i] + g.r[j];
      if (dx * dx + dy * dy <= reach * reach) out.push_back({i, j});
    }
    for (std::uint32_t k = 0; k < walls.size(); ++k)
      if (closest_point(walls[k], {g.x[i], g.y[i]}).distance <= g.r[i])
        out.push_back({i, PairKey::wall_bit | k});
  }
  std::sort(out.begin(), out.end());
  return out;
}

struct Box {
  double x0, y0, x1, y1;
};
Box box_of(const Grains& g, const Walls& walls, std::uint32_t body) {
  if (body & PairKey::wall_bit) {
    const Wall& w = walls[body & ~PairKey::wall_bit];
    return {std::min(w.p0.x, w.p1.x), std::min(w.p0.y, w.p1.y), std::max(w.p0.x, w.p1.x),
            std::max(w.p0.y, w.p1.y)};
  }
  return {g.x[body] - g.r[body], g.y[body] - g.r[body], g.x[body] + g.r[body], g.y[body] + g.r[body]};
}
double box_gap(const Box& a, const Box& b) {
  return std::max({a.x0 - b.x1, b.x0 - a.x1, a.y0 - b.y1, b.y0 - a.y1});
}

struct CheckStats {
  std::size_t touching = 0, candidates = 0;
};

// Every touching pair is a candidate; candidates are sorted, unique, valid, and near. A fat box
// is a tight box of some earlier step grown by the skin and still holding today's tight box
// (Box2D re-inserts it when it is more than 4 skins too big), so it reaches beyond today's tight
// box by at most 2 skins for a grain (a box of fixed size) and 5 for a wall (a turning segment's
// box changes size); a grain's box swept ahead (BroadPhase::set_sweep_time) changes size too: 5
// skins then, `grain_reach`. `slack` covers the float rounding of the boxes.
CheckStats check_candidates(const BroadPhase& bp, const Grains& g, const Walls& walls,
                            double slack, const std::string& where, double grain_reach = 2.0) {
  const PairList& pairs = bp.pairs();
  for (std::size_t c = 1; c < pairs.size(); ++c)
    EXPECT_TRUE(pairs[c - 1] < pairs[c]) << where << ": candidates not sorted and unique at " << c;
  for (const PairKey& p : pairs) {
    EXPECT_LT(p.a, g.size()) << where;
    if (p.is_wall()) {
      EXPECT_LT(p.wall_index(), walls.size()) << where;
    } else {
      EXPECT_LT(p.a, p.b) << where;
      EXPECT_LT(p.b, g.size()) << where;
    }
    const double reach = (grain_reach + (p.is_wall() ? 5.0 : grain_reach)) * bp.skin();
    EXPECT_LE(box_gap(box_of(g, walls, p.a), box_of(g, walls, p.b)), reach + slack)
        << where << ": far candidate " << p.a << "," << (p.b & ~PairKey::wall_bit)
        << (p.is_wall() ? " (wall)" : "");
  }
  const PairList touching = touching_pairs(g, walls);
  int reported = 0;
  for (const PairKey& t : touching) {
    if (!std::binary_search(pairs.begin(), pairs.end(), t) && reported++ < 5)
      ADD_FAILURE() << where << ": touching pair " << t.a << "," << (t.b & ~PairKey::wall_bit)
                    << (t.is_wall() ? " (wall)" : "") << " missing from the candidates";
  }
  return {touching.size(), pairs.size()};
}

// The list holds exactly the pairs whose tree boxes (tree_box_of the inserted boxes) overlap,
// which the broad phase relies on to find a moving body's pairs by querying its box.
void expect_pairs_are_the_overlapping_tree_boxes(const BroadPhase& bp, const std::string& where) {
  const BroadPhaseState s = bp.state();
  PairList overlapping;
  for (std::uint32_t i = 0; i < s.grain_boxes.size(); ++i) {
    const b2AABB box = tree_box_of(s.grain_boxes[i]);
    for (std::uint32_t j = i + 1; j < s.grain_boxes.size(); ++j)
      if (b2TestOverlap(box, tree_box_of(s.grain_boxes[j]))) overlapping.push_back({i, j});
    for (std::uint32_t k = 0; k < s.wall_boxes.size(); ++k)
      if (b2TestOverlap(box, tree_box_of(s.wall_boxes[k])))
        overlapping.push_back({i, PairKey::wall_bit | k});
  }
  std::sort(overlapping.begin(), overlapping.end());
  EXPECT_EQ(s.pairs, overlapping) << where;
}

// `edits` turn the list `before` into `after`: the kept pairs moved in place, the removed ones
// not in `after`, the inserted ones not in `before`.
void expect_edits_turn(const PairEdits& edits, const PairList& before, const PairList& after,
                       const std::string& where) {
  ASSERT_EQ(edits.old_size(), before.size()) << where;
  ASSERT_EQ(edits.new_size(), after.size()) << where;
  PairList edited = before;
  edits.move_kept(edited);
  edits.for_each_inserted([&](std::uint32_t c) {
    EXPECT_FALSE(std::binary_search(before.begin(), before.end(), after[c])) << where;
    edited[c] = after[c];
  });
  PairEdits::for_each_position(edits.removed(), [&](std::uint32_t c) {
    EXPECT_FALSE(std::binary_search(after.begin(), after.end(), before[c])) << where;
  });
  EXPECT_EQ(edited, after) << where;
}

MassProperties unit_mass() { return {1.0, 1.0}; }

// A box of segment walls, a few more segments inside, and grains with a spread of radii
// moving at random, some fast (many skins per step), reflected at the box.
// sweep_time, anticipation_time: BroadPhase::set_sweep_time and set_anticipation_time, in steps
// (the step is dt = 1; the grains' velocities, in m per step, are kept in Grains for them).
void run_random_motion(std::uint64_t seed, double skin, int steps, double sweep_time = 0.0,
                       double anticipation_time = 0.0) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double side = 0.15;
  Grains g;
  Walls walls;
  auto segment = [&](Vec2 p0, Vec2 p1, Vec2 v, double omega) {
    Wall w;
    w.p0 = p0;
    w.p1 = p1;
    w.velocity = v;
    w.omega = omega;
    w.pivot = 0.5 * (p0 + p1);
    walls.push_back(w);
  };
  segment({0, 0}, {side, 0}, {}, 0.0);
  segment({side, 0}, {side, side}, {}, 0.0);
  segment({side, side}, {0, side}, {}, 0.0);
  segment({0, side}, {0, 0}, {}, 0.0);
  // Moving segments inside (velocities in m per step: the step is dt = 1).
  segment({0.03, 0.04}, {0.07, 0.09}, {0.3 * skin, -0.2 * skin}, 0.004);
  segment({0.10, 0.02}, {0.10, 0.06}, {-2.0 * skin, 0.0}, 0.0);
  segment({0.05, 0.12}, {0.12, 0.11}, {0.0, 0.7 * skin}, -0.01);

  std::vector<double> vx, vy;
  auto add_grains = [&](int count) {
    for (int k = 0; k < count; ++k) {
      const double r = 0.001 + 0.004 * unit(rng);
      g.add({r + (side - 2 * r) * unit(rng), r + (side - 2 * r) * unit(rng)}, r, unit_mass());
      const bool fast = unit(rng) < 0.1;
      const double speed = skin * (fast ? 2.0 + 28.0 * unit(rng) : 0.5 * unit(rng));
      const double angle = 2 * M_PI * unit(rng);
      vx.push_back(speed * std::cos(angle));
      vy.push_back(speed * std::sin(angle));
    }
  };
  add_grains(300);

  const auto set_times = [&](BroadPhase& b) {
    b.set_sweep_time(sweep_time);
    b.set_anticipation_time(anticipation_time);
  };
  // bp takes the moved bodies' pairs before from its list, always; external, below, from its
  // tree, always; the restored copy chooses as a scene's does: all must agree.
  BroadPhase bp(skin);
  set_times(bp);
  bp.set_query_cost(std::numeric_limits<double>::infinity());
  // One more, on a pair list kept outside it (as Simulation keeps it in its contact store),
  // its box test on three threads cut unevenly.
  BroadPhase external(skin);
  set_times(external);
  external.set_query_cost(0.0);
  PairList external_pairs;
  ThreadBalance uneven(3);
  uneven.set_shares({1.0, 4.0, 2.0});
  // From two thirds on, a copy restored from bp's state (as a checkpoint does) must give the
  // same answers, although its tree is built in another order.
  std::unique_ptr<BroadPhase> restored;
  std::size_t touching = 0, rebuilds = 0;
  for (int step = 0; step < steps; ++step) {
    if (step == steps / 3) add_grains(30);  // bodies added mid-run
    if (step == 2 * steps / 3) {
      restored = std::make_unique<BroadPhase>(skin);
      set_times(*restored);
      restored->restore(bp.state(), g.size(), walls.size());
    }
    const bool rebuilt = bp.update(g, walls);
    rebuilds += rebuilt;
    const PairList before = external_pairs;
    ASSERT_EQ(external.update(g, walls, 3, external_pairs, SimdLevel::best, &uneven), rebuilt)
        << "step " << step;
    ASSERT_EQ(external_pairs, bp.pairs()) << "step " << step;
    if (rebuilt) {
      expect_edits_turn(external.edits(), before, external_pairs, "step " + std::to_string(step));
      expect_edits_turn(bp.edits(), before, bp.pairs(), "step " + std::to_string(step));
    } else {
      ASSERT_EQ(external_pairs, before) << "step " << step;
    }
    expect_pairs_are_the_overlapping_tree_boxes(bp, "step " + std::to_string(step));
    ASSERT_TRUE(external.pairs().empty());
    if (restored) {
      ASSERT_EQ(restored->update(g, walls), rebuilt) << "step " << step;
      ASSERT_EQ(restored->pairs(), bp.pairs()) << "step " << step;
      ASSERT_EQ(restored->reinsertions(), bp.reinsertions()) << "step " << step;
    }
    const CheckStats s = check_candidates(
        bp, g, walls, 8 * 0x1p-22 * side,
        "seed " + std::to_string(seed) + " step " + std::to_string(step),
        sweep_time > 0.0 ? 5.0 : 2.0);
    touching += s.touching;
    if (testing::Test::HasFailure()) return;
    for (std::size_t i = 0; i < g.size(); ++i) {
      if (unit(rng) < 0.02) {  // occasional change of direction
        const double speed = std::hypot(vx[i], vy[i]), angle = 2 * M_PI * unit(rng);
        vx[i] = speed * std::cos(angle);
        vy[i] = speed * std::sin(angle);
      }
      g.x[i] += vx[i];
      g.y[i] += vy[i];
      if (g.x[i] < g.r[i] || g.x[i] > side - g.r[i]) vx[i] = -vx[i];
      if (g.y[i] < g.r[i] || g.y[i] > side - g.r[i]) vy[i] = -vy[i];
      g.vx[i] = vx[i];
      g.vy[i] = vy[i];
    }
    for (std::size_t k = 4; k < walls.size(); ++k) {
      advance_wall(walls[k], 1.0);
      if (step % 60 == 59) {
        walls[k].velocity = -1.0 * walls[k].velocity;
        walls[k].omega = -walls[k].omega;
      }
    }
  }
  // The run was a real test: many contacts met, the list rebuilt often, by both lookups.
  EXPECT_GT(touching, static_cast<std::size_t>(steps) * 50);
  EXPECT_GT(rebuilds, static_cast<std::size_t>(steps) / 2);
  EXPECT_GT(bp.list_scans(), static_cast<std::int64_t>(rebuilds) / 2);
  EXPECT_EQ(external.list_scans(), 0);
  EXPECT_GT(external.pairs_before_lookups(), static_cast<std::int64_t>(rebuilds));
}

}  // namespace

TEST(BroadPhase, RandomMotionNeverMissesATouchingPair) {
  run_random_motion(1, 1e-3, 400);
  run_random_motion(2, 2e-4, 300);
}

// With the boxes swept along the velocities (which the grains keep, or reverse at the walls, or
// turn at random): the candidates are still a superset of the touching pairs.
TEST(BroadPhase, SweptBoxesNeverMissATouchingPair) {
  run_random_motion(3, 1e-3, 400, 64.0);
  run_random_motion(4, 2e-4, 300, 1e4);  // every fast grain's sweep at its cap
}

// Boxes re-inserted ahead of their leaving, with a rebuild that another grain set off: the
// candidates are still the overlapping tree boxes and a superset of the touching pairs.
TEST(BroadPhase, AnticipatedReinsertionsNeverMissATouchingPair) {
  run_random_motion(5, 1e-3, 400, 0.0, 16.0);
  run_random_motion(6, 2e-4, 300, 64.0, 16.0);
}

// Grains in straight flight, far apart, each leaving its box at its own steps: looking 16 steps
// ahead, one rebuild re-inserts the boxes of all those about to leave, so the rebuilds come
// several times fewer (150 against 929, counted), for more re-insertions (a box ends up to 16
// of its ~38 steps early: 2557 against 1912).
TEST(BroadPhase, FlyingGrainsShareRebuildsWhenAnticipated) {
  const double skin = 1e-3;  // m; the step is dt = 1
  struct Counts {
    int rebuilds = 0;
    std::int64_t reinsertions = 0;
  };
  const auto run = [&](double anticipation_time) {
    Grains g;
    for (int k = 0; k < 24; ++k) {  // 1 m apart, at 0.03 to 0.08 skins a step, every heading
      g.add({1.0 * (k % 6), 1.0 * (k / 6)}, 0.002, unit_mass());
      const double speed = skin * (0.03 + 0.05 * k / 23.0), angle = 0.7 + 0.26 * k;
      g.vx[k] = speed * std::cos(angle);
      g.vy[k] = speed * std::sin(angle);
    }
    BroadPhase bp(skin);
    bp.set_sweep_time(16.0);
    bp.set_anticipation_time(anticipation_time);
    bp.update(g, {});
    const std::int64_t first = bp.reinsertions();
    Counts c;
    for (int step = 0; step < 3000; ++step) {
      for (std::size_t i = 0; i < g.size(); ++i) {
        g.x[i] += g.vx[i];
        g.y[i] += g.vy[i];
      }
      c.rebuilds += bp.update(g, {});
      EXPECT_TRUE(bp.pairs().empty()) << "step " << step;  // never near each other
    }
    c.reinsertions = bp.reinsertions() - first;
    return c;
  };
  const Counts plain = run(0.0), anticipated = run(16.0);
  // Each grain leaves its box every ~38 steps (1912 re-insertions on 929 steps, counted).
  EXPECT_GT(plain.rebuilds, 800);
  EXPECT_LT(4 * anticipated.rebuilds, plain.rebuilds)
      << anticipated.rebuilds << " against " << plain.rebuilds;
  EXPECT_GE(anticipated.reinsertions, plain.reinsertions);
  EXPECT_LT(anticipated.reinsertions, 1.5 * static_cast<double>(plain.reinsertions))
      << anticipated.reinsertions << " against " << plain.reinsertions;
}

// A grain in straight flight: swept 3 skins ahead, its box is re-inserted once every ~4 skins of
// travel (the huge-box test ends each box there), against once a skin or so unswept.
TEST(BroadPhase, SweptBoxOfAFlyingGrainIsReinsertedFourTimesLessOften) {
  const double skin = 1e-3, speed = 0.05 * skin;  // m per step (dt = 1)
  const auto reinsertions = [&](double sweep_time) {
    Grains g;
    g.add({0.0, 0.0}, 0.005, unit_mass());
    g.vx[0] = speed;
    g.vy[0] = 0.5 * speed;
    BroadPhase bp(skin);
    bp.set_sweep_time(sweep_time);
    bp.update(g, {});
    const std::int64_t first = bp.reinsertions();
    for (int step = 0; step < 8000; ++step) {  // 400 skins along x
      g.x[0] += g.vx[0];
      g.y[0] += g.vy[0];
      bp.update(g, {});
    }
    return static_cast<double>(bp.reinsertions() - first);
  };
  const double plain = reinsertions(0.0), swept = reinsertions(1e5);
  EXPECT_GT(plain, 300.0);  // a skin of travel and a little more each, on x
  EXPECT_GT(plain / swept, 3.5) << plain << " against " << swept;
  EXPECT_LT(plain / swept, 4.5) << plain << " against " << swept;
}

TEST(BroadPhase, RestoreRefusesAStateForOtherBodies) {
  Grains g;
  g.add({0.0, 0.0}, 0.005, unit_mass());
  g.add({0.0095, 0.0}, 0.005, unit_mass());
  BroadPhase bp(1e-3);
  bp.update(g, {});
  BroadPhase other(1e-3);
  EXPECT_THROW(other.restore(bp.state(), 3, 0), std::invalid_argument);
  BroadPhaseState bad = bp.state();
  bad.pairs.push_back({1, 5});
  EXPECT_THROW(other.restore(bad, 2, 0), std::invalid_argument);
  other.restore(bp.state(), 2, 0);
  EXPECT_EQ(other.pairs(), bp.pairs());
}

TEST(BroadPhase, NoUpdateWhenNothingMoves) {
  Grains g;
  Walls walls(1);
  walls[0].p0 = {-1, 0};
  walls[0].p1 = {1, 0};
  g.add({0.0, 0.004}, 0.005, unit_mass());
  g.add({0.0095, 0.004}, 0.005, unit_mass());
  g.add({0.5, 0.5}, 0.005, unit_mass());
  BroadPhase bp(1e-3);
  EXPECT_TRUE(bp.update(g, walls));
  const PairList expected{{0, 1}, {0, PairKey::wall_bit}, {1, PairKey::wall_bit}};
  EXPECT_EQ(bp.pairs(), expected);
  EXPECT_FALSE(bp.update(g, walls));
  g.x[1] += 0.5e-3;  // within the skin: no re-insertion
  EXPECT_FALSE(bp.update(g, walls));
  EXPECT_EQ(bp.pairs(), expected);
  g.x[2] = 0.011;  // jumps next to grain 1
  g.y[2] = 0.012;
  EXPECT_TRUE(bp.update(g, walls));
  EXPECT_TRUE(std::binary_search(bp.pairs().begin(), bp.pairs().end(), PairKey{1, 2}));
}

// A body's pairs before its re-insertion are looked up only while it is in some pair: a grain
// alone never, one that leaves its only pair no more once it has left it.
TEST(BroadPhase, OnlyABodyInSomePairIsLookedUpForItsPairsBefore) {
  Grains g;
  g.add({0.0, 0.0}, 0.005, unit_mass());
  g.add({0.0099, 0.0}, 0.005, unit_mass());  // touching grain 0
  g.add({1.0, 1.0}, 0.005, unit_mass());     // alone
  BroadPhase bp(1e-3);
  ASSERT_TRUE(bp.update(g, {}));
  EXPECT_EQ(bp.pairs(), PairList({{0, 1}}));
  EXPECT_EQ(bp.pairs_before_lookups(), 0);  // a full rebuild asks none
  for (int step = 0; step < 20; ++step) {  // 2 skins a step: a re-insertion every step
    g.x[2] += 2e-3;
    ASSERT_TRUE(bp.update(g, {}));
  }
  EXPECT_EQ(bp.pairs_before_lookups(), 0) << "a grain in no pair";
  const std::int64_t moved_before = bp.reinsertions();
  for (int step = 0; step < 20; ++step) {  // grain 1 leaves grain 0 within two steps
    g.x[1] += 2e-3;
    ASSERT_TRUE(bp.update(g, {}));
  }
  EXPECT_TRUE(bp.pairs().empty());
  EXPECT_EQ(bp.reinsertions() - moved_before, 20);
  EXPECT_GE(bp.pairs_before_lookups(), 1);
  EXPECT_LE(bp.pairs_before_lookups(), 2) << "queried after it left its pair";
}

// The moved bodies' pairs before come from the tree while few bodies move in a long list, from
// one pass over the list while many do (BroadPhase::kQueryCostInListPairs), and either way the
// list stays the pairs whose tree boxes overlap.
TEST(BroadPhase, PairsBeforeFromTheTreeForFewMovedBodiesFromTheListForMany) {
  const double r = 0.005;
  Grains g;
  for (int row = 0; row < 30; ++row)
    for (int column = 0; column < 30; ++column)
      g.add({2 * r * column, 2 * r * row}, r, unit_mass());  // touching their neighbours
  BroadPhase bp(1e-3);
  ASSERT_TRUE(bp.update(g, {}));
  const std::size_t pairs = bp.pairs().size();
  ASSERT_GT(pairs, BroadPhase::kQueryCostInListPairs);       // one body: the tree
  ASSERT_LE(pairs, 30 * BroadPhase::kQueryCostInListPairs);  // thirty: the list
  // One grain moved two skins: 1 x 512 list pairs < the list, so the tree.
  g.x[435] += 2e-3;
  ASSERT_TRUE(bp.update(g, {}));
  EXPECT_EQ(bp.pairs_before_lookups(), 1);
  EXPECT_EQ(bp.list_scans(), 0);
  expect_pairs_are_the_overlapping_tree_boxes(bp, "one grain moved");
  // Every grain of one row moved (30 x 512 list pairs >= the list): one pass over it.
  for (int column = 0; column < 30; ++column) g.y[10 * 30 + column] += 2e-3;
  ASSERT_TRUE(bp.update(g, {}));
  EXPECT_EQ(bp.pairs_before_lookups(), 31);
  EXPECT_EQ(bp.list_scans(), 1);
  expect_pairs_are_the_overlapping_tree_boxes(bp, "a row moved");
}

TEST(BroadPhase, FarFromTheOriginWithASmallSkin) {
  // At 50 m with a 1 micrometre skin Box2D works at 0.1/skin = 1e5 units per metre, i.e. at
  // 5e6 units where a float's spacing is 0.5 units = 5 micrometres: five skins. Its 0.1-unit
  // fattening is lost in the rounding, and the overlaps (a few micrometres and less) are below
  // the float spacing: only the rounding of the boxes decides. Grains in a chain along x, on a
  // wall, jiggling by sub-spacing amounts each step.
  const double skin = 1e-6, scale = b2_aabbExtension / skin;
  for (Vec2 origin : {Vec2{50.0, 50.0}, Vec2{-50.0, 50.0}, Vec2{37.0, -50.0}}) {
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    Grains g;
    Walls walls(1);
    // A wall just under the chain, touched by some grains.
    walls[0].p0 = origin + Vec2{-0.01, -0.001};
    walls[0].p1 = origin + Vec2{0.2, -0.001};
    std::vector<double> vx, vy;
    double x = 0.0;
    for (int k = 0; k < 60; ++k) {
      const double r = 0.001 * (1.0 + 0.2 * unit(rng));
      if (k > 0) x += g.r.back() + r + 3e-6 * unit(rng);
      g.add(origin + Vec2{x, r - 0.001 + 3e-6 * unit(rng)}, r, unit_mass());
      vx.push_back(2e-7 * unit(rng));
      vy.push_back(2e-7 * unit(rng));
    }
    BroadPhase bp(skin);
    std::size_t touching = 0, below_float_resolution = 0;
    // Float spacing at these coordinates, in metres; Box2D's fattening (one skin) is below it.
    const float scaled = static_cast<float>(std::abs(origin.x) * scale);
    const double float_spacing = (std::nextafter(scaled, 2 * scaled) - scaled) / scale;
    ASSERT_GT(float_spacing, 2.0 * skin);
    for (int step = 0; step < 600; ++step) {
      bp.update(g, walls);
      const CheckStats s = check_candidates(bp, g, walls, 8 * 0x1p-22 * 51.0,
                                            "origin " + std::to_string(origin.x) + "," +
                                                std::to_string(origin.y) + " step " + std::to_string(step));
      touching += s.touching;
      if (testing::Test::HasFailure()) return;
      // Witness: many touching pairs overlap by less than one float spacing at these
      // coordinates, i.e. below what Box2D's float boxes can resolve.
      for (const PairKey& t : touching_pairs(g, walls)) {
        if (t.is_wall()) continue;
        const double overlap = g.r[t.a] + g.r[t.b] - std::hypot(g.x[t.a] - g.x[t.b], g.y[t.a] - g.y[t.b]);
        if (overlap < float_spacing) ++below_float_resolution;
      }
      for (std::size_t i = 0; i < g.size(); ++i) {
        if (unit(rng) > 0.9) vx[i] = -vx[i];
        g.x[i] += vx[i];
        g.y[i] += vy[i];
        if (std::abs(g.y[i] - (origin.y + g.r[i] - 0.001)) > 4e-6) vy[i] = -vy[i];
      }
    }
    EXPECT_GT(touching, 600u * 10u);
    EXPECT_GT(below_float_resolution, 600u) << "the configuration does not go below float resolution";
  }
}


TEST(BroadPhase, MovableButNotCopyable) {
  // b2DynamicTree owns its node array through a raw pointer and declares no copy: a copy that
  // shared it would corrupt the original. BroadPhase (and Simulation, which holds one) is
  // therefore move-only, and a moved-to broad phase keeps finding every touching pair.
  static_assert(!std::is_copy_constructible_v<BroadPhase>);
  static_assert(!std::is_copy_assignable_v<BroadPhase>);
  static_assert(!std::is_copy_constructible_v<Simulation>);
  static_assert(std::is_move_constructible_v<BroadPhase>);
  static_assert(std::is_move_constructible_v<Simulation>);
  Grains g;
  Walls walls;
  for (int k = 0; k < 20; ++k) g.add({0.0095 * k, 0.0}, 0.005, unit_mass());
  BroadPhase original(1e-3);
  original.update(g, walls);
  BroadPhase moved(std::move(original));
  // Every box moves: the row shifts and folds into a zigzag whose neighbours still touch.
  for (std::size_t k = 0; k < g.size(); ++k) {
    g.x[k] = 0.3 + 0.0085 * k;
    g.y[k] = 0.004 * (k % 2);
  }
  moved.update(g, walls);
  const PairList touching = touching_pairs(g, walls);
  ASSERT_FALSE(touching.empty());
  for (const PairKey& t : touching)
    EXPECT_TRUE(std::binary_search(moved.pairs().begin(), moved.pairs().end(), t))
        << t.a << "-" << t.b;
}

// The parallel pre-test of BroadPhase::update must give Box2D's own answer: on random moves of
// a box, small and large, and across edge cases where a box sits on its tree box's boundary,
// tree_box_still_valid agrees with b2DynamicTree::MoveProxy every time, and the tree box it is
// given, tree_box_of the box last inserted, is the tree's own, bit for bit.
TEST(BroadPhase, PreTestAgreesWithMoveProxy) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  b2DynamicTree tree;
  const auto box_at = [](float x, float y, float half) {
    b2AABB b;
    b.lowerBound.Set(x - half, y - half);
    b.upperBound.Set(x + half, y + half);
    return b;
  };
  b2AABB inserted = box_at(0.0f, 0.0f, 0.05f);
  const std::int32_t id = tree.CreateProxy(inserted, nullptr);
  const auto same_bits = [](const b2AABB& a, const b2AABB& b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
  };
  ASSERT_TRUE(same_bits(tree_box_of(inserted), tree.GetFatAABB(id)));
  float x = 0.0f, y = 0.0f, half = 0.05f;
  int moved = 0, stayed = 0;
  for (int trial = 0; trial < 200000; ++trial) {
    // Moves from a tiny fraction of the margin up to its size, and radius changes that make the
    // tree box "huge" for the new one.
    const float scale = std::pow(10.0f, -4.0f + 4.0f * std::abs(unit(rng)));
    x += scale * b2_aabbExtension * unit(rng);
    y += scale * b2_aabbExtension * unit(rng);
    if (trial % 97 == 0) half = 0.05f * (1.0f + std::abs(unit(rng)));
    b2AABB tight = box_at(x, y, half);
    if (trial % 13 == 0) tight.lowerBound.x = tree.GetFatAABB(id).lowerBound.x;  // on the edge
    const bool predicted_stay = tree_box_still_valid(tree_box_of(inserted), tight);
    const bool box2d_moved = tree.MoveProxy(id, tight, b2Vec2(0.0f, 0.0f));
    ASSERT_EQ(predicted_stay, !box2d_moved) << "trial " << trial;
    if (box2d_moved) inserted = tight;
    ASSERT_TRUE(same_bits(tree_box_of(inserted), tree.GetFatAABB(id))) << "trial " << trial;
    (box2d_moved ? moved : stayed) += 1;
  }
  EXPECT_GT(moved, 1000);
  EXPECT_GT(stayed, 1000);
}

// The box test's builds (mark_grains_outside) give the same answers, on grains that have moved
// from their inserted boxes by up to twice the margin, and on ranges that are not whole vectors
// (that the answers are Box2D's: PreTestAgreesWithMoveProxy, and the tests of update above).
TEST(BroadPhase, BoxTestSameOnEveryBuild) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double scale = 100.0;  // Box2D units per metre (a 1 cm skin)
  Grains g;
  std::vector<b2AABB> inserted;
  for (int i = 0; i < 1001; ++i) {
    const double r = 0.005 * (1.0 + 0.5 * unit(rng));
    const double x = 0.3 * unit(rng), y = 0.3 * unit(rng);
    g.add({x, y}, r, mass_properties(MassModel::sphere, 2000.0, r, 1.0));
    // Inserted about where the grain is now, off by up to twice Box2D's margin.
    const double off = 2.0 * b2_aabbExtension / scale;
    b2AABB box;
    box.lowerBound.Set(static_cast<float>((x - r + off * unit(rng)) * scale),
                       static_cast<float>((y - r + off * unit(rng)) * scale));
    box.upperBound.Set(static_cast<float>((x + r + off * unit(rng)) * scale),
                       static_cast<float>((y + r + off * unit(rng)) * scale));
    inserted.push_back(box);
  }
  std::vector<std::uint8_t> want(g.size(), 7);
  mark_grains_outside(SimdLevel::baseline, g, inserted, scale, 0, g.size(), want.data());
  const auto outside = static_cast<std::size_t>(std::count(want.begin(), want.end(), 1));
  EXPECT_GT(outside, 100u);
  EXPECT_LT(outside, g.size() - 100) << "both answers occur";
  for (SimdLevel level : {SimdLevel::avx2, SimdLevel::avx512}) {
    if (!simd_level_supported(level)) continue;
    std::vector<std::uint8_t> got(g.size(), 7);
    // In three ranges, the first and last not multiples of a vector.
    for (const auto& [begin, end] : {std::pair<std::size_t, std::size_t>{0, 13}, {13, 990},
                                     {990, g.size()}})
      mark_grains_outside(level, g, inserted, scale, begin, end, got.data() + begin);
    EXPECT_EQ(got, want) << simd_level_name(level);
  }
  // Looking ahead: marked where the box has left now or would have at x + v ahead, the
  // velocities up to a margin a step (ahead = 1 s), on every build.
  for (std::size_t i = 0; i < g.size(); ++i) {
    g.vx[i] = b2_aabbExtension / scale * unit(rng);
    g.vy[i] = b2_aabbExtension / scale * unit(rng);
  }
  Grains moved = g;
  for (std::size_t i = 0; i < g.size(); ++i) {
    moved.x[i] += g.vx[i] * 1.0;
    moved.y[i] += g.vy[i] * 1.0;
  }
  std::vector<std::uint8_t> then(g.size(), 7), want_ahead(g.size(), 7);
  mark_grains_outside(SimdLevel::baseline, moved, inserted, scale, 0, g.size(), then.data());
  for (std::size_t i = 0; i < g.size(); ++i) want_ahead[i] = want[i] | then[i];
  EXPECT_GT(std::count(want_ahead.begin(), want_ahead.end(), 1), outside + 50)
      << "looking ahead marks more";
  for (SimdLevel level : {SimdLevel::baseline, SimdLevel::avx2, SimdLevel::avx512}) {
    if (!simd_level_supported(level)) continue;
    std::vector<std::uint8_t> got(g.size(), 7);
    for (const auto& [begin, end] : {std::pair<std::size_t, std::size_t>{0, 13}, {13, 990},
                                     {990, g.size()}})
      mark_grains_outside(level, g, inserted, scale, begin, end, got.data() + begin, 1.0);
    EXPECT_EQ(got, want_ahead) << simd_level_name(level);
  }
}

// centre_range (the leapfrog's box test, GrainBoxCheck::any_outside): every centre inside a grain's
// range passes the box test itself, and the range reaches within 0.1% of a skin of where the
// test stops passing, for boxes inserted plain and swept, near the origin and 50 m from it.
TEST(BroadPhase, CentreRangeHoldsOnlyCentresTheBoxTestPasses) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (const double skin : {1e-3, 2e-5})
    for (const double origin : {0.0, 50.0})
      for (const bool swept : {false, true}) {
        SCOPED_TRACE("skin " + std::to_string(skin) + ", origin " + std::to_string(origin) +
                     (swept ? ", swept" : ", plain"));
        Grains g;
        for (int i = 0; i < 40; ++i) {
          const double r = 0.005 * (1.0 + 0.9 * unit(rng));
          g.add({origin + 0.1 * unit(rng), -origin + 0.1 * unit(rng)}, r, unit_mass());
          g.vx[i] = 100.0 * unit(rng), g.vy[i] = 100.0 * unit(rng);
        }
        BroadPhase bp(skin);
        if (swept) bp.set_sweep_time(2.0 * skin / 100.0);  // up to 2 skins ahead
        bp.update(g, {});
        const std::vector<b2AABB> inserted = bp.state().grain_boxes;
        Grains probe;  // centres about each grain's range, its radius
        std::vector<b2AABB> probe_boxes;
        std::vector<bool> in_range;
        for (std::size_t i = 0; i < g.size(); ++i) {
          const CentreRange range = centre_range(inserted[i], g.r[i], bp.scale());
          ASSERT_LE(range.x_lo, g.x[i]);
          ASSERT_GE(range.x_hi, g.x[i]);
          ASSERT_LE(range.y_lo, g.y[i]);
          ASSERT_GE(range.y_hi, g.y[i]);
          if (!swept) {
            // The box may move a skin either way, less what float rounding takes from it at
            // these coordinates (round_down / round_up move it out by 2^-22 of itself; the
            // range keeps twice that): the range is nearly all of it.
            const double short_of =
                1e-3 * skin + 4.0 * 0x1p-22 * (std::abs(g.x[i]) + std::abs(g.y[i]) + g.r[i]);
            EXPECT_GE(range.x_hi - g.x[i], skin - short_of);
            EXPECT_GE(g.x[i] - range.x_lo, skin - short_of);
            EXPECT_GE(range.y_hi - g.y[i], skin - short_of);
            EXPECT_GE(g.y[i] - range.y_lo, skin - short_of);
          }
          const auto add = [&](double x, double y) {
            probe.add({x, y}, g.r[i], unit_mass());
            probe_boxes.push_back(inserted[i]);
            in_range.push_back(x >= range.x_lo && x <= range.x_hi && y >= range.y_lo &&
                               y <= range.y_hi);
          };
          // The range's corners exactly, just beyond them, and centres about it.
          for (const double x : {double(range.x_lo), double(range.x_hi)})
            for (const double y : {double(range.y_lo), double(range.y_hi)}) {
              add(x, y);
              add(std::nextafter(x, x + (x - g.x[i])), y);
            }
          for (int k = 0; k < 100; ++k) {
            const double fx = 0.5 + 0.55 * unit(rng), fy = 0.5 + 0.55 * unit(rng);
            add(range.x_lo + fx * (range.x_hi - range.x_lo),
                range.y_lo + fy * (range.y_hi - range.y_lo));
          }
        }
        std::vector<std::uint8_t> outside(probe.size(), 7);
        mark_grains_outside(SimdLevel::baseline, probe, probe_boxes, bp.scale(), 0, probe.size(),
                            outside.data());
        std::size_t inside_checked = 0, beyond = 0, beyond_outside = 0;
        for (std::size_t k = 0; k < probe.size(); ++k) {
          if (in_range[k]) {
            ++inside_checked;
            ASSERT_EQ(outside[k], 0) << "probe " << k << " in its range fails the box test";
          } else {
            ++beyond;
            beyond_outside += outside[k];
          }
        }
        EXPECT_GT(inside_checked, 40u * 80);
        EXPECT_GT(beyond, 40u * 5);
        // Where float rounding leaves the test a tenth of the skin or more (a 2e-5 m skin 50 m
        // from the origin), the range is far narrower than what passes; elsewhere, beyond a
        // plain box's range the test fails.
        if (!swept && 4.0 * 0x1p-22 * (2.0 * origin + 0.3) < 0.1 * skin) {
          EXPECT_GT(beyond_outside, beyond / 2) << "beyond a plain box's range the test fails";
        }
      }
}

// any_outside (the leapfrog's box test) answers as the box test does: for a grain moved within
// its box and out of it, and, once an update has tested all the grains again, with the radius
// they have then (a grain grown by hand between steps, its box still inside its tree box).
TEST(BroadPhase, AnyOutsideAnswersAsTheBoxTestWithTheRadiusOfTheLastTest) {
  const double skin = 1e-3;
  Grains g;
  g.add({0.02, 0.03}, 0.005, unit_mass());
  g.add({0.05, 0.03}, 0.005, unit_mass());
  BroadPhase bp(skin);
  bp.update(g, {});
  const auto outside = [&](double dx, std::size_t count = 2) {
    const double x[2] = {g.x[0] + dx, g.x[1]}, y[2] = {g.y[0], g.y[1]}, r[2] = {g.r[0], g.r[1]};
    return bp.box_check(SimdLevel::best).any_outside(0, count, x, y, r);
  };
  EXPECT_FALSE(outside(0.0));
  EXPECT_FALSE(outside(0.9 * skin));
  EXPECT_FALSE(outside(-0.9 * skin));
  EXPECT_TRUE(outside(1.1 * skin));
  EXPECT_TRUE(outside(-1.1 * skin));
  const double x3[3] = {0.02, 0.05, 0.08}, y3[3] = {0.03, 0.03, 0.03},
               r3[3] = {0.005, 0.005, 0.005};
  EXPECT_TRUE(bp.box_check(SimdLevel::best).any_outside(0, 3, x3, y3, r3))
      << "a grain not in the tree";
  g.r[0] += 0.9 * skin;  // its box still inside its tree box: no re-insertion
  EXPECT_FALSE(bp.update(g, {}));
  EXPECT_FALSE(outside(0.05 * skin));
  EXPECT_TRUE(outside(0.5 * skin)) << "the grown grain's box leaves after half a skin";
}
