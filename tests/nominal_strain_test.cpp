// Nominal strains per grain, eqs. 39-48 (MODEL.md section 6), against closed forms.
#include "nominal_strain.h"

#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>
#include <numbers>
#include <vector>

#include "pair_key.h"

using namespace rolldem;

namespace {

// g_AB = sqrt(2/3 D:D) for f = R(dangle) diag(lambda, 1) in the pair's frame, written out: with
// c = cos(dangle), s = sin(dangle), D = [[lambda c - 1, -s], [lambda s, c - 1]]. D:D does not
// change when the frame turns (F = T^T f T, T a rotation), so the reference angle drops out.
double pair_strain_closed_form(double lambda, double dangle) {
  const double c = std::cos(dangle), s = std::sin(dangle);
  const double dd = (lambda * c - 1.0) * (lambda * c - 1.0) + s * s + lambda * lambda * s * s +
                    (c - 1.0) * (c - 1.0);
  return std::sqrt(2.0 / 3.0 * dd);
}

// The means of the pair strain and of lambda - 1 over branches at phi = k pi / 3 for each k of
// `sixths`, stretched by 1 + eps along x: a branch at phi becomes ((1 + eps) cos phi, sin phi),
// so lambda is its length over 1 and dangle its angle less phi.
struct Means {
  double effective = 0.0, volumetric = 0.0;
};
Means stretched_means(double eps, std::initializer_list<double> sixths) {
  Means m;
  for (const double k : sixths) {
    const double phi = k * std::numbers::pi / 3.0;
    const double bx = (1.0 + eps) * std::cos(phi), by = std::sin(phi);
    const double lambda = std::hypot(bx, by);
    m.effective += pair_strain_closed_form(lambda, std::atan2(by, bx) - phi) / sixths.size();
    m.volumetric += (lambda - 1.0) / sixths.size();
  }
  return m;
}

// A grain at the origin and six neighbours around it, 2r apart at 0, 60, ..., 300 degrees
// (a hexagonal cell), radius r.
Grains hexagonal_cell(double r) {
  Grains g;
  g.add({0.0, 0.0}, r, {1.0, 1.0});
  for (int k = 0; k < 6; ++k) {
    const double phi = k * std::numbers::pi / 3.0;
    g.add({2.0 * r * std::cos(phi), 2.0 * r * std::sin(phi)}, r, {1.0, 1.0});
  }
  return g;
}

// Every pair of the cell's grains, as a broad phase would list candidates (a < b).
std::vector<PairKey> all_pairs(const Grains& g) {
  std::vector<PairKey> pairs;
  for (std::uint32_t a = 0; a < g.size(); ++a)
    for (std::uint32_t b = a + 1; b < g.size(); ++b) pairs.push_back({a, b});
  return pairs;
}

}  // namespace

TEST(PairEffectiveStrain, StretchAloneIsTheStretchAtAnyReferenceAngle) {
  // diag(lambda, 1) - I = diag(lambda - 1, 0): g = sqrt(2/3) |lambda - 1|.
  for (const double angle0 : {0.0, 0.4, 1.9, -2.7, std::numbers::pi})
    for (const double lambda : {0.9, 0.999, 1.0, 1.02, 1.5}) {
      EXPECT_NEAR(pair_effective_strain(lambda, angle0, 0.0),
                  std::sqrt(2.0 / 3.0) * std::abs(lambda - 1.0), 1e-15)
          << "lambda " << lambda << ", angle0 " << angle0;
    }
}

TEST(PairEffectiveStrain, RotationAloneCountsAsStrain) {
  // R(theta) - I: D:D = 4 (1 - cos theta), so g = sqrt(8/3 (1 - cos theta)); the measure is not
  // objective (MODEL.md section 6), and this is the rotation's share.
  for (const double theta : {1e-3, 0.1, 0.5, -0.8, 3.0})
    EXPECT_NEAR(pair_effective_strain(1.0, 0.7, theta),
                std::sqrt(8.0 / 3.0 * (1.0 - std::cos(theta))), 1e-14)
        << "theta " << theta;
}

TEST(PairEffectiveStrain, StretchAndRotationAsWrittenOut) {
  for (const double angle0 : {0.0, 1.1, -2.2})
    for (const double lambda : {0.95, 1.07})
      for (const double dangle : {-0.3, 0.02, 0.6})
        EXPECT_NEAR(pair_effective_strain(lambda, angle0, dangle),
                    pair_strain_closed_form(lambda, dangle), 1e-14)
            << "lambda " << lambda << ", angle0 " << angle0 << ", dangle " << dangle;
}

TEST(StrainReference, KeepsTouchingGrainPairsAndSkipsWalls) {
  const double r = 0.005;
  Grains g;
  g.add({0.0, 0.0}, r, {1.0, 1.0});
  g.add({0.0, 2.0 * r * 1.005}, r, {1.0, 1.0});  // a gap of 0.5% of r_a + r_b
  g.add({2.0 * r * 1.02, 0.0}, r, {1.0, 1.0});   // 2%: beyond a 1% tolerance
  g.add({-2.0 * r * 0.99, 0.0}, r, {1.0, 1.0});  // overlapping
  const std::vector<PairKey> pairs = {{0, 1}, {0, 2}, {0, 3}, PairKey{0, PairKey::wall_bit | 0}};
  const StrainReference ref = strain_reference(g, pairs, 0.01);
  ASSERT_EQ(ref.a.size(), 2u);
  EXPECT_EQ(ref.a[0], 0u);
  EXPECT_EQ(ref.b[0], 1u);
  EXPECT_EQ(ref.b[1], 3u);
  EXPECT_DOUBLE_EQ(ref.d0[0], 2.0 * r * 1.005);
  EXPECT_DOUBLE_EQ(ref.d0[1], 2.0 * r * 0.99);
  // The branch angle is that of b -> a: a lies below b (-pi/2) and to the right of the third.
  EXPECT_DOUBLE_EQ(ref.angle0[0], -std::numbers::pi / 2.0);
  EXPECT_DOUBLE_EQ(ref.angle0[1], 0.0);
}

TEST(NominalStrains, RigidTranslationLeavesNone) {
  Grains g = hexagonal_cell(0.005);
  const StrainReference ref = strain_reference(g, all_pairs(g), 1e-6);
  ASSERT_EQ(ref.a.size(), 12u) << "six spokes and six rim pairs";
  for (std::size_t i = 0; i < g.size(); ++i) {
    g.x[i] += 0.3;
    g.y[i] -= 0.1;
  }
  const GrainStrains s = nominal_strains(g, ref);
  for (std::size_t i = 0; i < g.size(); ++i) {
    EXPECT_NEAR(s.effective[i], 0.0, 1e-12) << i;
    EXPECT_NEAR(s.volumetric[i], 0.0, 1e-12) << i;
  }
}

TEST(NominalStrains, UniformStretchIsTheMeanOverTheNeighbours) {
  // The cell stretched by 1 + eps along x; the centre's branches lie at 0, 60, ..., 300 degrees.
  const double r = 0.005, eps = 0.03;
  Grains g = hexagonal_cell(r);
  const StrainReference ref = strain_reference(g, all_pairs(g), 1e-6);
  for (std::size_t i = 0; i < g.size(); ++i) g.x[i] *= 1.0 + eps;
  const GrainStrains s = nominal_strains(g, ref);
  const Means centre = stretched_means(eps, {0.0, 1.0, 2.0, 3.0, 4.0, 5.0});
  EXPECT_NEAR(s.effective[0], centre.effective, 1e-12);
  EXPECT_NEAR(s.volumetric[0], centre.volumetric, 1e-12);
  EXPECT_GT(s.volumetric[0], 0.0);
  // A rim grain has three neighbours, the centre and the two rim grains beside it. For the one
  // on the x axis (grain 1) the branches lie at 180 degrees (from the centre) and at -60 and +60
  // (from the rim grains at 60 and 300 degrees); a branch and its reverse stretch and turn alike.
  const Means rim = stretched_means(eps, {3.0, -1.0, 1.0});
  EXPECT_NEAR(s.effective[1], rim.effective, 1e-12);
  EXPECT_NEAR(s.volumetric[1], rim.volumetric, 1e-12);
}

TEST(NominalStrains, RigidRotationGivesTheRotationsShareEverywhere) {
  const double r = 0.005, theta = 0.05;
  Grains g = hexagonal_cell(r);
  const StrainReference ref = strain_reference(g, all_pairs(g), 1e-6);
  const double c = std::cos(theta), s = std::sin(theta);
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double x = g.x[i], y = g.y[i];
    g.x[i] = c * x - s * y;
    g.y[i] = s * x + c * y;
  }
  const GrainStrains strains = nominal_strains(g, ref);
  const double expected = std::sqrt(8.0 / 3.0 * (1.0 - std::cos(theta)));
  for (std::size_t i = 0; i < g.size(); ++i) {
    EXPECT_NEAR(strains.effective[i], expected, 1e-12) << i;
    EXPECT_NEAR(strains.volumetric[i], 0.0, 1e-14) << i;
  }
}

TEST(NominalStrains, AGrainWithoutNeighboursHasNone) {
  Grains g = hexagonal_cell(0.005);
  g.add({1.0, 1.0}, 0.005, {1.0, 1.0});  // far from the cell
  const StrainReference ref = strain_reference(g, all_pairs(g), 1e-6);
  for (std::size_t i = 0; i < g.size(); ++i) g.x[i] *= 1.1;
  const GrainStrains s = nominal_strains(g, ref);
  ASSERT_EQ(s.effective.size(), g.size());
  EXPECT_EQ(s.effective.back(), 0.0);
  EXPECT_EQ(s.volumetric.back(), 0.0);
  EXPECT_GT(s.effective[0], 0.0);
}
