// Nominal strains per grain, eqs. 39-48 (MODEL.md section 6): for grain A over its reference
// neighbours B, lambda = d / d_0 and, in the pair's reference frame, f = R(a2 - a1) diag(lambda, 1);
// F = T^T f T, D = F - I, g_AB = sqrt(2/3 D_ij D_ij). The effective strain g_A is the mean of
// g_AB over B, the volumetric strain the mean of lambda - 1. The measure includes the pair's
// rigid rotation (it is not objective), as the paper defines it.
#pragma once

#include <cstdint>
#include <vector>

#include "grains.h"

namespace rolldem {

// Neighbour pairs of the reference configuration (the start of loading).
struct StrainReference {
  std::vector<std::uint32_t> a, b;
  std::vector<double> d0;      // reference centre distance, m
  std::vector<double> angle0;  // reference branch angle of b -> a, rad
};

// Every pair closer than (r_a + r_b)(1 + tolerance), from a candidate list of pairs.
template <typename PairRange>
StrainReference strain_reference(const Grains& g, const PairRange& pairs, double tolerance);

struct GrainStrains {
  std::vector<double> effective;   // g_A, -
  std::vector<double> volumetric;  // g_v,A, -
};

GrainStrains nominal_strains(const Grains& g, const StrainReference& ref);

// The pair strain of eqs. 44-46 for a branch stretched by lambda and turned by dangle from its
// reference angle angle0: sqrt(2/3 D:D).
double pair_effective_strain(double lambda, double angle0, double dangle);

}  // namespace rolldem

#include <cmath>

template <typename PairRange>
rolldem::StrainReference rolldem::strain_reference(const Grains& g, const PairRange& pairs,
                                                   double tolerance) {
  StrainReference ref;
  for (const auto& key : pairs) {
    if (key.is_wall()) continue;
    const double dx = g.x[key.a] - g.x[key.b], dy = g.y[key.a] - g.y[key.b];
    const double d = std::hypot(dx, dy);
    if (d > (g.r[key.a] + g.r[key.b]) * (1.0 + tolerance)) continue;
    ref.a.push_back(key.a);
    ref.b.push_back(key.b);
    ref.d0.push_back(d);
    ref.angle0.push_back(std::atan2(dy, dx));
  }
  return ref;
}
