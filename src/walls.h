// Rigid walls: straight segments with prescribed motion (the panel's plates, the slope's
// bottom, the pair lab's floor). Grains touch a wall with the same contact law as a grain.
#pragma once

#include <vector>

#include "vec2.h"

namespace rolldem {

struct Wall {
  Vec2 p0, p1;              // end points at the current step, m
  Vec2 velocity;            // prescribed translation velocity, m/s
  double omega = 0.0;       // prescribed angular velocity about `pivot`, rad/s
  Vec2 pivot;               // point the rotation is about (moves with the wall), m
  double theta = 0.0;       // accumulated rotation, rad
  // Loads the grains put on the wall in the last step (the reaction it carries).
  Vec2 force;               // N
  double moment = 0.0;      // about the pivot, N m
};

// Where on the wall a grain centre is nearest, and what that point does over a step.
struct WallPoint {
  Vec2 point;     // closest point of the segment, m
  Vec2 normal;    // unit, from the point towards the centre
  double distance = 0.0;  // m
};
WallPoint closest_point(const Wall& w, Vec2 centre);

// Displacement over a step of dt of the wall's material point at p (rotation taken to first
// order: e_z x (p - pivot) omega dt).
Vec2 wall_point_displacement(const Wall& w, Vec2 p, double dt);

// Moves the wall by one step of its prescribed motion.
void advance_wall(Wall& w, double dt);

using Walls = std::vector<Wall>;

}  // namespace rolldem
