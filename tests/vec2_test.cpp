// Vec2 (vec2.h): the sign conventions the contact frames rest on (MODEL.md section 2): the
// tangent x = n x e_z, perp = e_z x a, cross as the z-component of a x b.
#include "vec2.h"

#include <gtest/gtest.h>

using namespace rolldem;

TEST(Vec2, TheTangentIsNCrossEzAndPerpTurnsByPlusNinetyDegrees) {
  const Vec2 n{0.6, 0.8};
  const Vec2 t = contact_tangent(n);
  EXPECT_EQ(t.x, 0.8);
  EXPECT_EQ(t.y, -0.6);
  // n x e_z = (n_y, -n_x): (n, t, e_z) is left-handed, t = -perp(n).
  EXPECT_EQ(cross(n, t), -1.0);
  const Vec2 p = perp(Vec2{1.0, 0.0});
  EXPECT_EQ(p.x, 0.0);
  EXPECT_EQ(p.y, 1.0);                                    // e_x turned +90 degrees is e_y
  EXPECT_EQ(cross(Vec2{1.0, 0.0}, Vec2{0.0, 1.0}), 1.0);  // e_x x e_y = +e_z
  EXPECT_EQ(cross(Vec2{0.0, 1.0}, Vec2{1.0, 0.0}), -1.0);
}

TEST(Vec2, Arithmetic) {
  const Vec2 a{1.0, -2.0}, b{3.0, 5.0};
  EXPECT_EQ((a + b).x, 4.0);
  EXPECT_EQ((a + b).y, 3.0);
  EXPECT_EQ((a - b).x, -2.0);
  EXPECT_EQ((a - b).y, -7.0);
  EXPECT_EQ((-a).x, -1.0);
  EXPECT_EQ((-a).y, 2.0);
  EXPECT_EQ((2.0 * a).y, -4.0);
  EXPECT_EQ(dot(a, b), -7.0);
  EXPECT_EQ(norm(Vec2{3.0, 4.0}), 5.0);
}
