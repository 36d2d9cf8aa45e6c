// The R.G. assembly generator (MODEL.md section 7; scenes/random_packing.h): count, radii,
// containment, no overlap, solid fraction, reproducibility, contact network, plate layers.
// Every property is checked here by brute force over all pairs, not with the generator's own
// statistics (which are compared with it).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "random_packing.h"

using namespace rolldem;

namespace {

// The default R.G. packing, built once for the whole file (about 2 s in Release).
const RandomPacking& rg() {
  static const RandomPacking packing = make_random_packing(RandomPackingDef{});
  return packing;
}

// A smaller assembly of the same grains: 400 grains in 27 x 20 cm (solid fraction 0.815,
// below what its walls let it jam at: compacted sideways, step 5b).
RandomPackingDef small_def(std::uint64_t seed) {
  RandomPackingDef def;
  def.count = 400;
  def.width = 0.27;
  def.height = 0.20;
  def.seed = seed;
  return def;
}

struct BruteForce {
  double min_gap = 1e9;       // m
  std::size_t near_pairs = 0; // gap < near
};
BruteForce brute_force(const RandomPacking& p, double near) {
  BruteForce out;
  const std::size_t n = p.radii.size();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const double dx = p.centres[j].x - p.centres[i].x, dy = p.centres[j].y - p.centres[i].y;
      const double gap = std::sqrt(dx * dx + dy * dy) - p.radii[i] - p.radii[j];
      out.min_gap = std::min(out.min_gap, gap);
      if (gap < near) ++out.near_pairs;
    }
  return out;
}

double mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

void count_and_radii_from_the_set_in_equal_shares() {
  const RandomPackingDef def;
  const RandomPacking& p = rg();
  ASSERT_EQ(p.centres.size(), 3679u);
  ASSERT_EQ(p.radii.size(), 3679u);
  std::map<double, int> used;
  for (double r : p.radii) ++used[r];
  ASSERT_EQ(used.size(), 3u);
  for (double r : def.radii) {
    ASSERT_TRUE(used.count(r)) << r;
    // Balanced draw: 3679 = 3 x 1226 + 1.
    EXPECT_GE(used[r], 1226);
    EXPECT_LE(used[r], 1227);
  }
  // The draw order is shuffled: no long runs of one radius.
  int longest = 1, run = 1;
  for (std::size_t i = 1; i < p.radii.size(); ++i) {
    run = p.radii[i] == p.radii[i - 1] ? run + 1 : 1;
    longest = std::max(longest, run);
  }
  EXPECT_LT(longest, 15);
}

void inside_the_rectangle() {
  const RandomPacking& p = rg();
  EXPECT_EQ(p.width, 0.80);
  EXPECT_EQ(p.height, 0.60);
  for (std::size_t i = 0; i < p.radii.size(); ++i) {
    const Vec2 c = p.centres[i];
    const double r = p.radii[i];
    ASSERT_GE(c.x - r, 0.0) << i;
    ASSERT_LE(c.x + r, p.width) << i;
    ASSERT_GE(c.y - r, 0.0) << i;
    ASSERT_LE(c.y + r, p.height) << i;
  }
  EXPECT_GE(p.min_wall_gap, 0.0);
  // R.G. fills the width: grains come within 10 um of the left and right sides too (they were
  // in contact at the jamming size s_J, a few 0.1% above the true one).
  EXPECT_EQ(p.span, p.width);
  double left = 1.0, right = 1.0;
  for (std::size_t i = 0; i < p.radii.size(); ++i) {
    left = std::min(left, p.centres[i].x - p.radii[i]);
    right = std::min(right, p.width - p.centres[i].x - p.radii[i]);
  }
  EXPECT_LT(left, 1e-5);
  EXPECT_LT(right, 1e-5);
}

void no_overlaps_between_any_two_grains() {
  const RandomPacking& p = rg();
  const BruteForce all = brute_force(p, 0.0);
  EXPECT_GE(all.min_gap, 0.0);  // not even a numerical overlap
  EXPECT_NEAR(all.min_gap, p.min_gap, 1e-15);
  // ... while the packing is tight: the closest pair is within 10 um (0.1% of a diameter).
  EXPECT_LT(all.min_gap, 1e-5);
}

void solid_fraction_is_what_the_count_implies() {
  const RandomPackingDef def;
  const RandomPacking& p = rg();
  double area = 0.0;
  for (double r : p.radii) area += std::numbers::pi * r * r;
  const double fraction = area / (def.width * def.height);
  double mean_area = 0.0;
  for (double r : def.radii) mean_area += std::numbers::pi * r * r / 3.0;
  const double implied = def.count * mean_area / (def.width * def.height);  // 0.84377
  EXPECT_NEAR(implied, 0.8438, 1e-4);
  EXPECT_NEAR(fraction, implied, 0.01);
  EXPECT_NEAR(fraction, implied, 2e-4);  // balanced draw: one grain's worth at most
  EXPECT_DOUBLE_EQ(p.solid_fraction, fraction);
  // Jammed just above the true radii: a dense packing, not a loose one shrunk.
  EXPECT_GE(p.jamming_scale, 1.0);
  EXPECT_LT(p.jamming_scale, 1.003);
}

// Near contacts (gap < 1% of the mean radius, 58 um here). A frictionless jammed packing is
// isostatic: 2 x 2 = 4 contacts per grain that carries load, fewer counting the rattlers (free
// grains, 3.4-4.9% here); the generator gives 3.78-3.86 over 30 seeds. 3.6 allows twice the
// rattlers; a packing that is not jammed at its true size is far below it (the small box
// without step 5b, 1% below its jamming size: 0; stretched back sideways by 1.5%: 1.4).
void dense_contact_network() {
  const RandomPacking& p = rg();
  const double near = 0.01 * mean(p.radii);
  const BruteForce all = brute_force(p, near);
  const double z = 2.0 * static_cast<double>(all.near_pairs) / static_cast<double>(p.radii.size());
  EXPECT_EQ(all.near_pairs, p.near_pairs);
  EXPECT_DOUBLE_EQ(z, p.coordination);
  EXPECT_GT(z, 3.6);
  EXPECT_LT(z, 4.5);
  EXPECT_LT(p.rattlers, p.radii.size() / 12);  // under 8% with fewer than 2 near contacts
}

// The plates touch (within 1 um) a layer of grains along the whole width: at least 45 grains
// on each (a full layer of these grains holds 55-70), none of the gaps between them wider than
// 4 cm (about 3.5 mean diameters), and the layer spans the width end to end.
void layers_on_both_plates() {
  const RandomPacking& p = rg();
  for (int side = 0; side < 2; ++side) {
    std::vector<std::pair<double, double>> layer;  // (x, r)
    for (std::size_t i = 0; i < p.radii.size(); ++i) {
      const double gap = side == 0 ? p.centres[i].y - p.radii[i]
                                   : p.height - p.centres[i].y - p.radii[i];
      if (gap <= 1e-6) layer.push_back({p.centres[i].x, p.radii[i]});
    }
    EXPECT_EQ(layer.size(), (side == 0 ? p.bottom : p.top).size());
    EXPECT_GE(layer.size(), 45u) << side;
    std::sort(layer.begin(), layer.end());
    double widest = 0.0, covered = 0.0;
    for (std::size_t k = 0; k < layer.size(); ++k) {
      covered += 2.0 * layer[k].second;
      if (k > 0)
        widest = std::max(widest, (layer[k].first - layer[k].second) -
                                      (layer[k - 1].first + layer[k - 1].second));
    }
    EXPECT_LT(widest, 0.04) << side;
    EXPECT_GT(covered / p.width, 0.6) << side;
    EXPECT_LT(layer.front().first - layer.front().second, 0.04) << side;
    EXPECT_GT(layer.back().first + layer.back().second, p.width - 0.04) << side;
  }
}

}  // namespace

// Everything about the one R.G. packing in a single test (the packing takes about 2 s, and
// ctest runs every test in a process of its own).
TEST(RandomPacking, RGAssembly) {
  {
    SCOPED_TRACE("count_and_radii_from_the_set_in_equal_shares");
    count_and_radii_from_the_set_in_equal_shares();
  }
  {
    SCOPED_TRACE("inside_the_rectangle");
    inside_the_rectangle();
  }
  {
    SCOPED_TRACE("no_overlaps_between_any_two_grains");
    no_overlaps_between_any_two_grains();
  }
  {
    SCOPED_TRACE("solid_fraction_is_what_the_count_implies");
    solid_fraction_is_what_the_count_implies();
  }
  {
    SCOPED_TRACE("dense_contact_network");
    dense_contact_network();
  }
  {
    SCOPED_TRACE("layers_on_both_plates");
    layers_on_both_plates();
  }
}

TEST(RandomPacking, IndependentDrawsUseEachRadiusAboutAThird) {
  RandomPackingDef def = small_def(3);
  def.balanced = false;
  const RandomPacking p = make_random_packing(def);
  ASSERT_EQ(p.radii.size(), 400u);
  std::map<double, int> used;
  for (double r : p.radii) ++used[r];
  ASSERT_EQ(used.size(), 3u);
  // Binomial(400, 1/3): standard deviation 9.4; 4.3 sigma.
  for (const auto& [r, count] : used) EXPECT_NEAR(count, 133.3, 40) << r;
  EXPECT_GE(brute_force(p, 0.0).min_gap, 0.0);
}

TEST(RandomPacking, ReproducibleFromItsSeed) {
  const RandomPacking again = make_random_packing(RandomPackingDef{});
  ASSERT_EQ(again.centres.size(), rg().centres.size());
  for (std::size_t i = 0; i < again.centres.size(); ++i) {
    ASSERT_EQ(again.centres[i].x, rg().centres[i].x) << i;  // bit for bit
    ASSERT_EQ(again.centres[i].y, rg().centres[i].y) << i;
    ASSERT_EQ(again.radii[i], rg().radii[i]) << i;
  }
  // Another seed: another draw and other positions.
  const RandomPacking a = make_random_packing(small_def(1));
  const RandomPacking b = make_random_packing(small_def(2));
  std::size_t same_radius = 0, same_place = 0;
  for (std::size_t i = 0; i < a.radii.size(); ++i) {
    same_radius += a.radii[i] == b.radii[i];
    same_place += std::hypot(a.centres[i].x - b.centres[i].x, a.centres[i].y - b.centres[i].y) < 1e-3;
  }
  EXPECT_LT(same_radius, 200u);  // about a third agree by chance
  EXPECT_LT(same_place, 10u);
}

TEST(RandomPacking, AddsTheGrainsToASimulation) {
  RandomPackingDef def = small_def(5);
  Simulation sim;
  const RandomPacking p = add_random_packing(sim, def);
  ASSERT_EQ(sim.grains.size(), 400u);
  for (std::size_t i = 0; i < p.radii.size(); ++i) {
    EXPECT_EQ(sim.grains.x[i], p.centres[i].x);
    EXPECT_EQ(sim.grains.y[i], p.centres[i].y);
    EXPECT_EQ(sim.grains.r[i], p.radii[i]);
    const MassProperties m = mass_properties(MassModel::sphere, 2000.0, p.radii[i], 1.0);
    EXPECT_DOUBLE_EQ(sim.grains.m[i], m.m);
    EXPECT_DOUBLE_EQ(sim.grains.I[i], m.I);
    EXPECT_EQ(sim.grains.vx[i], 0.0);
    EXPECT_EQ(sim.grains.held[i], hold_none);
  }
  // The smaller box packs as well: no overlap, a dense network, compacted sideways into a
  // centred block (free strips at the sides) rather than loose everywhere.
  const BruteForce all = brute_force(p, 0.01 * mean(p.radii));
  EXPECT_GE(all.min_gap, 0.0);
  EXPECT_GT(2.0 * static_cast<double>(all.near_pairs) / 400.0, 3.5);
  EXPECT_GT(p.jamming_scale, 1.002);
  EXPECT_LT(p.span, def.width);
  EXPECT_GT(p.span, 0.95 * def.width);
  double left = 1.0, right = 1.0;
  for (std::size_t i = 0; i < p.radii.size(); ++i) {
    left = std::min(left, p.centres[i].x - p.radii[i]);
    right = std::min(right, def.width - p.centres[i].x - p.radii[i]);
  }
  EXPECT_NEAR(left, 0.5 * (def.width - p.span), 1e-6);
  EXPECT_NEAR(right, 0.5 * (def.width - p.span), 1e-6);
  EXPECT_FALSE(p.bottom.empty());
  EXPECT_FALSE(p.top.empty());
  // The disk mass model, appended after what is there.
  def.mass_model = MassModel::disk;
  def.thickness = 0.02;
  EXPECT_EQ(add_random_packing(sim, p, def), 400u);
  ASSERT_EQ(sim.grains.size(), 800u);
  EXPECT_DOUBLE_EQ(sim.grains.m[400], mass_properties(MassModel::disk, 2000.0, p.radii[0], 0.02).m);
}

TEST(RandomPacking, RejectsImpossibleDefinitions) {
  RandomPackingDef def;
  def.count = 0;
  EXPECT_THROW(make_random_packing(def), std::invalid_argument);
  def = RandomPackingDef{};
  def.radii = {};
  EXPECT_THROW(make_random_packing(def), std::invalid_argument);
  def = RandomPackingDef{};
  def.radii = {0.005, -0.001};
  EXPECT_THROW(make_random_packing(def), std::invalid_argument);
  def = RandomPackingDef{};
  def.height = 0.01;  // narrower than a grain
  EXPECT_THROW(make_random_packing(def), std::invalid_argument);
  def = RandomPackingDef{};
  def.width = 0.40;  // beyond the hexagonal limit even with the smallest radius
  EXPECT_THROW(make_random_packing(def), std::invalid_argument);
  // Without the annealing (a quench alone) R.G. jams below its true size: it does not fit.
  def = RandomPackingDef{};
  def.anneal_steps = 200;
  def.max_rounds = 1;
  EXPECT_THROW(make_random_packing(def), std::runtime_error);
}
