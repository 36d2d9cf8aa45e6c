// Grain state and mass models (MODEL.md section 1).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "grains.h"

using namespace rolldem;

TEST(MassModels, SphereAndDisk) {
  const double r = 0.005, rho = 2000.0;
  const MassProperties s = mass_properties(MassModel::sphere, rho, r, 1.0);
  EXPECT_DOUBLE_EQ(s.m, 4.0 / 3.0 * std::numbers::pi * r * r * r * rho);
  EXPECT_DOUBLE_EQ(s.I, 0.4 * s.m * r * r);
  // The paper's dt, 1.441856e-5 s for k_n = 5e6 N/m, is sqrt(m/k_n) with the sphere mass to 0.4%.
  EXPECT_NEAR(std::sqrt(s.m / 5e6), 1.441856e-5, 0.004 * 1.441856e-5);
  const MassProperties d = mass_properties(MassModel::disk, rho, r, 0.02);
  EXPECT_DOUBLE_EQ(d.m, rho * std::numbers::pi * r * r * 0.02);
  EXPECT_DOUBLE_EQ(d.I, 0.5 * d.m * r * r);
}

TEST(Grains, AddStartsAtRestAndClearLoadsKeepsAppliedLoads) {
  Grains g;
  const std::size_t i = g.add({0.1, 0.2}, 0.005, {1e-3, 1e-8});
  EXPECT_EQ(i, 0u);
  EXPECT_EQ(g.size(), 1u);
  EXPECT_EQ(g.vx[0], 0.0);
  EXPECT_EQ(g.omega[0], 0.0);
  EXPECT_EQ(g.held[0], hold_none);
  g.fx[0] = 1.0;
  g.moment[0] = 2.0;
  EXPECT_FALSE(g.has_external_loads()) << "none until one is set";
  g.set_external_load(0, {3.0, 0.0}, 0.0);
  g.clear_loads();
  EXPECT_EQ(g.fx[0], 0.0);
  EXPECT_EQ(g.moment[0], 0.0);
  EXPECT_EQ(g.fx_ext[0], 3.0);
  g.add({0.2, 0.2}, 0.005, {1e-3, 1e-8});  // a grain added later gets a zero one
  ASSERT_EQ(g.fx_ext.size(), 2u);
  EXPECT_EQ(g.fx_ext[1], 0.0);
  EXPECT_EQ(g.moment_ext.size(), 2u);
}
