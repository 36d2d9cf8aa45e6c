// Rigid walls: closest points and prescribed motion.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "walls.h"

using namespace rolldem;

TEST(Walls, ClosestPointOnTheSegmentAndItsEnds) {
  Wall w;
  w.p0 = {0.0, 0.0};
  w.p1 = {1.0, 0.0};
  WallPoint p = closest_point(w, {0.3, 0.004});
  EXPECT_DOUBLE_EQ(p.point.x, 0.3);
  EXPECT_DOUBLE_EQ(p.point.y, 0.0);
  EXPECT_DOUBLE_EQ(p.distance, 0.004);
  EXPECT_DOUBLE_EQ(p.normal.y, 1.0);
  p = closest_point(w, {0.3, -0.004});  // the other side: the normal points to the grain
  EXPECT_DOUBLE_EQ(p.normal.y, -1.0);
  p = closest_point(w, {1.003, 0.004});  // beyond an end: the end point, radial normal
  EXPECT_DOUBLE_EQ(p.point.x, 1.0);
  EXPECT_NEAR(p.distance, 0.005, 1e-15);
  EXPECT_NEAR(p.normal.x, 0.6, 1e-12);
  EXPECT_NEAR(p.normal.y, 0.8, 1e-12);
  p = closest_point(w, {0.5, 0.0});  // on the line: the left normal of p0 -> p1
  EXPECT_DOUBLE_EQ(p.normal.y, 1.0);
  EXPECT_EQ(p.distance, 0.0);
}

TEST(Walls, AdvanceTurnsAboutThePivotAndTranslates) {
  Wall w;
  w.p0 = {1.0, 0.0};
  w.p1 = {2.0, 0.0};
  w.pivot = {0.0, 0.0};
  w.omega = std::numbers::pi / 2;  // a quarter turn in 1 s
  w.velocity = {0.0, 0.5};
  advance_wall(w, 1.0);
  EXPECT_NEAR(w.p0.x, 0.0, 1e-15);
  EXPECT_NEAR(w.p0.y, 1.5, 1e-15);
  EXPECT_NEAR(w.p1.x, 0.0, 1e-15);
  EXPECT_NEAR(w.p1.y, 2.5, 1e-15);
  EXPECT_NEAR(w.pivot.y, 0.5, 1e-15);
  EXPECT_DOUBLE_EQ(w.theta, std::numbers::pi / 2);
  // wall_point_displacement is the first-order motion of a material point over a small step.
  Wall v;
  v.p0 = {0.0, 0.0};
  v.p1 = {1.0, 0.0};
  v.pivot = {0.2, 0.1};
  v.omega = 0.7;
  v.velocity = {0.01, -0.02};
  const double dt = 1e-6;
  const Vec2 predicted = wall_point_displacement(v, v.p1, dt);
  const Vec2 before = v.p1;
  advance_wall(v, dt);
  // They differ by the rotation's second-order term (omega dt)^2 |p - pivot| / 2.
  const double second_order = 0.5 * std::pow(v.omega * dt, 2) * norm(before - v.pivot + dt * v.velocity);
  EXPECT_NEAR(v.p1.x - before.x, predicted.x, 1.01 * second_order);
  EXPECT_NEAR(v.p1.y - before.y, predicted.y, 1.01 * second_order);
  EXPECT_GT(norm(predicted), 1e5 * second_order);
}
