#include "walls.h"

#include <algorithm>
#include <cmath>

namespace rolldem {

WallPoint closest_point(const Wall& w, Vec2 centre) {
  const Vec2 axis = w.p1 - w.p0;
  const double length_sq = dot(axis, axis);
  const double s = length_sq > 0.0 ? std::clamp(dot(centre - w.p0, axis) / length_sq, 0.0, 1.0)
                                   : 0.0;
  WallPoint out;
  out.point = w.p0 + s * axis;
  const Vec2 offset = centre - out.point;
  out.distance = norm(offset);
  if (out.distance > 0.0) {
    out.normal = (1.0 / out.distance) * offset;
  } else {
    // Centre on the wall line: take the left normal of p0 -> p1.
    out.normal = (1.0 / std::sqrt(length_sq)) * perp(axis);
  }
  return out;
}

Vec2 wall_point_displacement(const Wall& w, Vec2 p, double dt) {
  return dt * (w.velocity + w.omega * perp(p - w.pivot));
}

namespace {
Vec2 rotate_about(Vec2 p, Vec2 pivot, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  const Vec2 d = p - pivot;
  return pivot + Vec2{c * d.x - s * d.y, s * d.x + c * d.y};
}
}  // namespace

void advance_wall(Wall& w, double dt) {
  const double angle = w.omega * dt;
  if (angle != 0.0) {
    w.p0 = rotate_about(w.p0, w.pivot, angle);
    w.p1 = rotate_about(w.p1, w.pivot, angle);
    w.theta += angle;
  }
  const Vec2 shift = dt * w.velocity;
  w.p0 = w.p0 + shift;
  w.p1 = w.p1 + shift;
  w.pivot = w.pivot + shift;
}

}  // namespace rolldem
