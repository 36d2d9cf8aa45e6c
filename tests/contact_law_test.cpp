#include <gtest/gtest.h>

#include "contact_law.h"

using namespace rolldem;

TEST(NormalForce, LinearSpringPlusDashpot) {
  const NormalResult r = normal_force(NormalLaw::linear, 1e6, 2.0, 1e-5, 0.5e-5, 0.01, 1e-6);
  EXPECT_DOUBLE_EQ(r.f_n, 1e6 * 1e-5 + 2.0 * 0.5e-5 / 1e-6);
}
