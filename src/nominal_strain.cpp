#include "nominal_strain.h"

#include <Eigen/Dense>

namespace rolldem {

namespace {
Eigen::Matrix2d rotation(double angle) {
  Eigen::Matrix2d r;
  r << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
  return r;
}
}  // namespace

double pair_effective_strain(double lambda, double angle0, double dangle) {
  // T rotates global axes into the pair's reference frame (x along the reference branch).
  const Eigen::Matrix2d T = rotation(-angle0);
  const Eigen::Matrix2d f = rotation(dangle) * Eigen::Vector2d(lambda, 1.0).asDiagonal();
  const Eigen::Matrix2d F = T.transpose() * f * T;
  const Eigen::Matrix2d D = F - Eigen::Matrix2d::Identity();
  return std::sqrt(2.0 / 3.0 * D.squaredNorm());
}

GrainStrains nominal_strains(const Grains& g, const StrainReference& ref) {
  const std::size_t n = g.size();
  GrainStrains out;
  out.effective.assign(n, 0.0);
  out.volumetric.assign(n, 0.0);
  std::vector<int> neighbours(n, 0);
  for (std::size_t k = 0; k < ref.a.size(); ++k) {
    const std::uint32_t a = ref.a[k], b = ref.b[k];
    const double dx = g.x[a] - g.x[b], dy = g.y[a] - g.y[b];
    const double lambda = std::hypot(dx, dy) / ref.d0[k];
    const double angle = std::atan2(dy, dx);
    const double dangle = std::remainder(angle - ref.angle0[k], 2.0 * M_PI);
    // The same pair strain for A and B: turning the frame by pi leaves diag(lambda, 1) as it is.
    const double strain = pair_effective_strain(lambda, ref.angle0[k], dangle);
    for (std::uint32_t i : {a, b}) {
      out.effective[i] += strain;
      out.volumetric[i] += lambda - 1.0;
      ++neighbours[i];
    }
  }
  for (std::size_t i = 0; i < n; ++i)
    if (neighbours[i] > 0) {
      out.effective[i] /= neighbours[i];
      out.volumetric[i] /= neighbours[i];
    }
  return out;
}

}  // namespace rolldem
