// Box2D's own solver (2.4.1: rigid contacts, sequential impulses, float32) on the two-body
// cases it can represent, as the engine a user might pick instead of rolldem: the same grain
// (r = 5 mm, the sphere's mass; Box2D's circle has the disk's inertia m r^2 / 2, which its closed
// forms use) against a static edge y = 0, started on the edge's 1 cm skin (b2_polygonRadius).
// Rows as tools/study/two_body.h's, engine:
//   box2d            the defaults (restitutionThreshold 1 m/s, sleeping allowed)
//   box2d-threshold-0  restitutionThreshold = 0 (every impact bounces): impacts only
//   box2d-angular-damping  rolling with the usual stand-in for rolling resistance: angular
//                    damping c (1/s) set so that the exponential decay v0 e^{-kt},
//                    k = c I / (I + m r^2), travels the closed-form stop distance v0 / k.
#pragma once

#include <vector>

#include "two_body.h"

namespace rolldem {

// All Box2D rows at one time step dt (s), with 8 velocity and 3 position iterations.
std::vector<TwoBodyRow> run_box2d_two_body(double dt);

}  // namespace rolldem
