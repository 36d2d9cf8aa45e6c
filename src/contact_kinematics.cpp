#include "contact_kinematics.h"

namespace rolldem {

ContactFrame disk_disk_frame(const DiskMotion& a, const DiskMotion& b) {
  ContactFrame f;
  const Vec2 branch = a.centre - b.centre;
  const double d = norm(branch);
  f.n = (1.0 / d) * branch;
  f.x = contact_tangent(f.n);
  const Vec2 relative_displacement = a.displacement - b.displacement;
  const double dtheta_o = cross(f.n, relative_displacement) / d;
  const double da = a.r * (a.dtheta - dtheta_o);
  const double db = b.r * (b.dtheta - dtheta_o);
  f.inc.u_n = a.r + b.r - d;
  f.inc.du_s = da + db;
  f.inc.du_r = da - db;
  f.inc.dtheta_r = a.dtheta - b.dtheta;
  f.inc.radius_sum = a.r + b.r;
  f.lever_b = b.r;
  return f;
}

ContactFrame disk_wall_frame(const DiskMotion& a, const WallMotion& w) {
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
