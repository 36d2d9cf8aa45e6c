// Small 2D vector in double precision: the only vector type of the physics state.
#pragma once

#include <cmath>

namespace rolldem {

struct Vec2 {
  double x = 0.0;
  double y = 0.0;
};

constexpr Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
constexpr Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
constexpr Vec2 operator-(Vec2 a) { return {-a.x, -a.y}; }
constexpr Vec2 operator*(double s, Vec2 a) { return {s * a.x, s * a.y}; }
constexpr double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
// z-component of a x b.
constexpr double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
// e_z x a: a rotated by +90 degrees.
constexpr Vec2 perp(Vec2 a) { return {-a.y, a.x}; }
// The paper's local tangent x = n x e_z = (n_y, -n_x) (MODEL.md section 2).
constexpr Vec2 contact_tangent(Vec2 n) { return {n.y, -n.x}; }
inline double norm(Vec2 a) { return std::sqrt(dot(a, a)); }

}  // namespace rolldem
