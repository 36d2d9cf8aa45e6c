// Contact geometry and the relative-motion increments of one step (MODEL.md section 2).
#pragma once

#include "contact_law.h"
#include "vec2.h"

namespace rolldem {

// A grain as the kinematics sees it: where it is at the end of the step and how it moved
// over the step (leapfrog: displacement = v^{n-1/2} dt).
struct DiskMotion {
  Vec2 centre;          // m
  Vec2 displacement;    // over the step, m
  double dtheta = 0.0;  // rotation over the step, rad (counter-clockwise positive)
  double r = 0.0;       // radius, m
};

struct ContactFrame {
  Vec2 n;                  // unit normal, from B towards A
  Vec2 x;                  // tangent n x e_z
  ContactIncrements inc;
  double lever_b = 0.0;    // distance from B's reference point to the contact point, m
};

// Grain A against grain B. n = (c_A - c_B)/d; the normal turns over the step by
// dtheta_o = n x (dc_A - dc_B) / d = -((dc_A - dc_B).x)/d (first order in the step, exact for
// a rigid rotation of the pair, which therefore gives du_s = du_r = dtheta_r = 0). Then
//   da = r_A (dtheta_A - dtheta_o), db = r_B (dtheta_B - dtheta_o)   (eq. 14)
//   du_s = da + db, du_r = da - db, dtheta_r = dtheta_A - dtheta_B   (eqs. 15, 16, 19)
inline ContactFrame disk_disk_frame(const DiskMotion& a, const DiskMotion& b);

// disk_disk_frame in two parts, operation for operation the same: what depends on the centres
// and radii alone (n, x, u_n, radius_sum, lever_b and 1/d), which a frozen geometry computes once
// (the stability estimate's linearised network), and the increments of a motion from it.
struct DiskDiskGeometry {
  ContactFrame frame;  // the increments du_s, du_r, dtheta_r left zero
  double inv_d = 0.0;  // 1 / |c_A - c_B|, 1/m
};
inline DiskDiskGeometry disk_disk_geometry(Vec2 centre_a, Vec2 centre_b, double r_a, double r_b);
inline ContactFrame disk_disk_increments(const DiskDiskGeometry& g, const DiskMotion& a,
                                         const DiskMotion& b);

// A flat wall as seen at the contact point: its outward unit normal (towards A), and the
// displacement and rotation over the step of the wall's material point under A.
struct WallMotion {
  Vec2 normal;               // unit, pointing to the side where A is
  Vec2 contact_point;        // closest point of the wall to A's centre, m
  // Displacement over the step of the wall's material point (its rigid extension) that sits at
  // A's centre: measured against it, A's translation is zero when A moves rigidly with the wall.
  Vec2 point_displacement;   // m
  double dtheta = 0.0;       // rotation of the wall over the step, rad
};

// Grain A against a wall, read as a fixed image grain of radius r_A in the wall's frame
// (the same reading as MODEL.md's r_A + r_B = 2 r_A for the exponential law). With t the
// tangential displacement of A's centre relative to the wall's material point at A's centre
// (so t = 0 when A is carried rigidly by a turning wall):
//   da = r_A (dtheta_A - dtheta_w) + t/2, db = t/2
// so du_s = r_A (dtheta_A - dtheta_w) + t is the slip of A's contact point on the wall and
// du_r = r_A (dtheta_A - dtheta_w) its rolling, as against an equal disk.
// u_n = r_A - (distance from A's centre to the wall).
inline ContactFrame disk_wall_frame(const DiskMotion& a, const WallMotion& w);

// ---- inline bodies (the force pass calls these per contact per step) ----

inline DiskDiskGeometry disk_disk_geometry(Vec2 centre_a, Vec2 centre_b, double r_a,
                                           double r_b) {
  DiskDiskGeometry g;
  ContactFrame& f = g.frame;
  const Vec2 branch = centre_a - centre_b;
  const double d = norm(branch);
  g.inv_d = 1.0 / d;
  f.n = g.inv_d * branch;
  f.x = contact_tangent(f.n);
  f.inc.u_n = r_a + r_b - d;
  f.inc.radius_sum = r_a + r_b;
  f.lever_b = r_b;
  return g;
}

inline ContactFrame disk_disk_increments(const DiskDiskGeometry& g, const DiskMotion& a,
                                         const DiskMotion& b) {
  ContactFrame f = g.frame;
  const Vec2 relative_displacement = a.displacement - b.displacement;
  const double dtheta_o = cross(f.n, relative_displacement) * g.inv_d;
  const double da = a.r * (a.dtheta - dtheta_o);
  const double db = b.r * (b.dtheta - dtheta_o);
  f.inc.du_s = da + db;
  f.inc.du_r = da - db;
  f.inc.dtheta_r = a.dtheta - b.dtheta;
  return f;
}

inline ContactFrame disk_disk_frame(const DiskMotion& a, const DiskMotion& b) {
  return disk_disk_increments(disk_disk_geometry(a.centre, b.centre, a.r, b.r), a, b);
}

inline ContactFrame disk_wall_frame(const DiskMotion& a, const WallMotion& w) {
  ContactFrame f;
  f.n = w.normal;
  f.x = contact_tangent(f.n);
  const double distance = dot(a.centre - w.contact_point, f.n);
  const double t = dot(a.displacement - w.point_displacement, f.x);
  const double da = a.r * (a.dtheta - w.dtheta) + 0.5 * t;
  const double db = 0.5 * t;
  f.inc.u_n = a.r - distance;
  f.inc.du_s = da + db;
  f.inc.du_r = da - db;
  f.inc.dtheta_r = a.dtheta - w.dtheta;
  f.inc.radius_sum = 2.0 * a.r;
  f.lever_b = 0.0;
  return f;
}

}  // namespace rolldem
