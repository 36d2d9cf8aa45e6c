// Contact geometry and increments (MODEL.md section 2, eqs. 5-19, 33): symmetry under A <-> B,
// objectivity (rigid motions give no increments), and the textbook motions.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "contact_kinematics.h"

using namespace rolldem;

namespace {

struct RandomPair {
  DiskMotion a, b;
};

// Two disks in contact (overlap up to 1% of the radius sum) with arbitrary motion of the step.
RandomPair random_pair(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  RandomPair p;
  p.a.r = 0.005 * (1.5 + unit(rng));
  p.b.r = 0.005 * (1.5 + unit(rng));
  const double angle = 3.2 * unit(rng);
  const double d = (p.a.r + p.b.r) * (1.0 - 0.005 * (1.0 + unit(rng)));
  p.b.centre = {0.3 * unit(rng), 0.3 * unit(rng)};
  p.a.centre = p.b.centre + d * Vec2{std::cos(angle), std::sin(angle)};
  p.a.displacement = {1e-6 * unit(rng), 1e-6 * unit(rng)};
  p.b.displacement = {1e-6 * unit(rng), 1e-6 * unit(rng)};
  p.a.dtheta = 1e-3 * unit(rng);
  p.b.dtheta = 1e-3 * unit(rng);
  return p;
}

}  // namespace

TEST(DiskDiskFrame, GeometryAndRightHandedFrame) {
  const DiskMotion a{{0.0, 0.0099}, {}, 0.0, 0.005};
  const DiskMotion b{{0.0, 0.0}, {}, 0.0, 0.005};
  const ContactFrame f = disk_disk_frame(a, b);
  EXPECT_DOUBLE_EQ(f.n.x, 0.0);
  EXPECT_DOUBLE_EQ(f.n.y, 1.0);  // from B to A
  EXPECT_DOUBLE_EQ(f.x.x, 1.0);  // x = n x e_z = (n_y, -n_x)
  EXPECT_DOUBLE_EQ(f.x.y, 0.0);
  EXPECT_DOUBLE_EQ(cross(f.x, f.n), 1.0);  // (x, n, e_z) right-handed
  EXPECT_NEAR(f.inc.u_n, 1e-4, 1e-18);
  EXPECT_DOUBLE_EQ(f.inc.radius_sum, 0.01);
  EXPECT_DOUBLE_EQ(f.lever_b, 0.005);
}

TEST(DiskDiskFrame, SwapOfAAndB) {
  std::mt19937_64 rng(1);
  for (int trial = 0; trial < 1000; ++trial) {
    const RandomPair p = random_pair(rng);
    const ContactFrame ab = disk_disk_frame(p.a, p.b);
    const ContactFrame ba = disk_disk_frame(p.b, p.a);
    const double scale = 1e-14 * (std::abs(ab.inc.du_s) + std::abs(ab.inc.du_r) + 1e-9);
    EXPECT_NEAR(ba.inc.du_s, ab.inc.du_s, scale) << "du_s unchanged";
    EXPECT_NEAR(ba.inc.du_r, -ab.inc.du_r, scale) << "du_r flips";
    EXPECT_DOUBLE_EQ(ba.inc.dtheta_r, -ab.inc.dtheta_r) << "dtheta_r flips";
    EXPECT_DOUBLE_EQ(ba.n.x, -ab.n.x);
    EXPECT_DOUBLE_EQ(ba.n.y, -ab.n.y);
    EXPECT_DOUBLE_EQ(ba.x.x, -ab.x.x);
    EXPECT_DOUBLE_EQ(ba.x.y, -ab.x.y);
    EXPECT_DOUBLE_EQ(ba.inc.u_n, ab.inc.u_n);
    EXPECT_DOUBLE_EQ(ba.inc.radius_sum, ab.inc.radius_sum);
    EXPECT_DOUBLE_EQ(ba.lever_b, p.a.r);
  }
}

TEST(DiskDiskFrame, RigidRotationOfThePairGivesNoIncrements) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int trial = 0; trial < 1000; ++trial) {
    RandomPair p = random_pair(rng);
    const Vec2 pivot{unit(rng), unit(rng)};  // up to ~1 m from the pair
    const double dtheta = 1e-2 * unit(rng);
    // Both centres turn about the pivot (first order in the step), both grains turn with them.
    p.a.displacement = dtheta * perp(p.a.centre - pivot);
    p.b.displacement = dtheta * perp(p.b.centre - pivot);
    p.a.dtheta = p.b.dtheta = dtheta;
    const ContactFrame f = disk_disk_frame(p.a, p.b);
    // Round-off: the displacements carry |dtheta| * (distance to the pivot) * eps, amplified by
    // r / d ~ 1 in dtheta_o.
    const double tol = 1e-13 * std::abs(dtheta) * (1.0 + norm(p.a.centre - pivot)) * 0.01 + 1e-300;
    EXPECT_NEAR(f.inc.du_s, 0.0, tol) << "trial " << trial;
    EXPECT_NEAR(f.inc.du_r, 0.0, tol) << "trial " << trial;
    EXPECT_EQ(f.inc.dtheta_r, 0.0);
    // A rotation does not change the overlap either (it is computed from the end positions).
    EXPECT_NEAR(f.inc.u_n, p.a.r + p.b.r - norm(p.a.centre - p.b.centre), 1e-18);
  }
}

TEST(DiskDiskFrame, RigidTranslationGivesNoIncrements) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int trial = 0; trial < 1000; ++trial) {
    RandomPair p = random_pair(rng);
    p.a.displacement = p.b.displacement = {1e-4 * unit(rng), 1e-4 * unit(rng)};
    p.a.dtheta = p.b.dtheta = 0.0;
    const ContactFrame f = disk_disk_frame(p.a, p.b);
    EXPECT_EQ(f.inc.du_s, 0.0);
    EXPECT_EQ(f.inc.du_r, 0.0);
    EXPECT_EQ(f.inc.dtheta_r, 0.0);
  }
}

TEST(DiskDiskFrame, PureRollingOfAOnAFixedB) {
  // A rolls without slip around B (touching): its centre turns by dphi about B's centre and its
  // contact point does not move, so dtheta_A = dphi (r_A + r_B) / r_A.
  for (double angle : {0.0, 0.7, 2.5, -1.9}) {
    for (double r_a : {0.005, 0.003}) {
      const double r_b = 0.004, dphi = 1e-4;
      const Vec2 n{std::cos(angle), std::sin(angle)};
      DiskMotion b{{0.1, -0.2}, {}, 0.0, r_b};
      DiskMotion a{b.centre + (r_a + r_b) * n, {}, 0.0, r_a};
      a.displacement = dphi * perp(a.centre - b.centre);
      a.dtheta = dphi * (r_a + r_b) / r_a;
      // Premise: A's contact point (centre - r_a n) does not move, to first order.
      const Vec2 contact_motion = a.displacement + a.dtheta * perp(-r_a * n);
      ASSERT_NEAR(norm(contact_motion), 0.0, 1e-18);
      const ContactFrame f = disk_disk_frame(a, b);
      EXPECT_NEAR(f.inc.du_s, 0.0, 1e-18) << "no slip";
      // dtheta_o = dphi: da = r_A (dtheta_A - dphi) = r_B dphi, db = -r_B dphi.
      EXPECT_NEAR(f.inc.du_r, 2.0 * r_b * dphi, 1e-18);
      EXPECT_DOUBLE_EQ(f.inc.dtheta_r, dphi * (r_a + r_b) / r_a);
    }
  }
}

TEST(DiskDiskFrame, SlidingIsTheTangentialSlipOfTheContactPoints) {
  const double r_a = 0.005, r_b = 0.003, t = 2e-7;
  for (double angle : {0.0, 1.1, -2.4}) {
    const Vec2 n{std::cos(angle), std::sin(angle)};
    const Vec2 x = contact_tangent(n);
    const DiskMotion b{{0.0, 0.0}, {}, 0.0, r_b};
    // A translates along x by t (touching): its contact point slips by t along x.
    const DiskMotion a{(r_a + r_b) * n, t * x, 0.0, r_a};
    const ContactFrame f = disk_disk_frame(a, b);
    EXPECT_NEAR(f.inc.du_s, t, 1e-12 * t);
    // A spinning in place: its contact point moves by r_A dtheta along x.
    const double dtheta = 1e-4;
    const ContactFrame spin_a = disk_disk_frame({(r_a + r_b) * n, {}, dtheta, r_a}, b);
    EXPECT_NEAR(spin_a.inc.du_s, r_a * dtheta, 1e-18);
    EXPECT_NEAR(spin_a.inc.du_r, r_a * dtheta, 1e-18);
    EXPECT_DOUBLE_EQ(spin_a.inc.dtheta_r, dtheta);
    // ... and B spinning: its contact point moves by -r_B dtheta along x (A's frame).
    const ContactFrame spin_b = disk_disk_frame({(r_a + r_b) * n, {}, 0.0, r_a}, {{}, {}, dtheta, r_b});
    EXPECT_NEAR(spin_b.inc.du_s, r_b * dtheta, 1e-18);
    EXPECT_NEAR(spin_b.inc.du_r, -r_b * dtheta, 1e-18);
    EXPECT_DOUBLE_EQ(spin_b.inc.dtheta_r, -dtheta);
    // A pure approach along n gives no tangential increments.
    const ContactFrame approach = disk_disk_frame({(r_a + r_b) * n, -1e-7 * n, 0.0, r_a}, b);
    EXPECT_NEAR(approach.inc.du_s, 0.0, 1e-20);
    EXPECT_NEAR(approach.inc.du_r, 0.0, 1e-20);
  }
}

// ---------------------------------------------------------------- against a wall

namespace {
struct WallCase {
  DiskMotion a;
  WallMotion w;
  Vec2 pivot;
};
// A grain over a flat wall with normal at `angle`, overlapping it by `overlap`.
WallCase wall_case(double angle, double overlap, Vec2 pivot) {
  WallCase c;
  c.pivot = pivot;
  c.w.normal = {std::cos(angle), std::sin(angle)};
  c.w.contact_point = Vec2{0.2, -0.1} + 0.03 * contact_tangent(c.w.normal);
  c.a.r = 0.005;
  c.a.centre = c.w.contact_point + (c.a.r - overlap) * c.w.normal;
  return c;
}
}  // namespace

TEST(DiskWallFrame, GeometryAgainstAnImageGrain) {
  const WallCase c = wall_case(0.3, 2e-6, {});
  const ContactFrame f = disk_wall_frame(c.a, c.w);
  EXPECT_DOUBLE_EQ(f.n.x, c.w.normal.x);
  EXPECT_DOUBLE_EQ(f.n.y, c.w.normal.y);
  EXPECT_DOUBLE_EQ(f.x.x, c.w.normal.y);
  EXPECT_DOUBLE_EQ(f.x.y, -c.w.normal.x);
  EXPECT_NEAR(f.inc.u_n, 2e-6, 1e-16);
  EXPECT_DOUBLE_EQ(f.inc.radius_sum, 2.0 * c.a.r);
}

TEST(DiskWallFrame, RigidTranslationWithTheWallGivesNoIncrements) {
  WallCase c = wall_case(1.0, 1e-6, {});
  c.a.displacement = c.w.point_displacement = {3e-5, -7e-6};
  const ContactFrame f = disk_wall_frame(c.a, c.w);
  EXPECT_EQ(f.inc.du_s, 0.0);
  EXPECT_EQ(f.inc.du_r, 0.0);
  EXPECT_EQ(f.inc.dtheta_r, 0.0);
}

TEST(DiskWallFrame, RigidRotationWithTheWallGivesNoIncrements) {
  // Wall and grain turn together by dtheta about the wall's pivot (as the footing of the slope
  // scenes does about its point A), plus a common translation. WallMotion's point_displacement
  // is that of the wall's material point (its rigid extension) at A's centre. Nothing slips:
  // du_s = du_r = dtheta_r = 0.
  for (double angle : {M_PI / 2, 0.4, -2.0}) {
    for (double overlap : {0.0, 1e-6}) {
      for (double dtheta : {1e-4, -3e-3}) {
        WallCase c = wall_case(angle, overlap, {0.25, 0.05});
        const Vec2 shift{2e-6, -1e-6};
        c.a.displacement = shift + dtheta * perp(c.a.centre - c.pivot);
        c.a.dtheta = dtheta;
        c.w.point_displacement = shift + dtheta * perp(c.a.centre - c.pivot);
        c.w.dtheta = dtheta;
        const ContactFrame f = disk_wall_frame(c.a, c.w);
        EXPECT_NEAR(f.inc.du_s, 0.0, 1e-18)
            << "angle " << angle << " overlap " << overlap << " dtheta " << dtheta
            << ": du_s = " << f.inc.du_s << " = " << f.inc.du_s / (dtheta * c.a.r) << " r_A dtheta";
        EXPECT_NEAR(f.inc.du_r, 0.0, 1e-18);
        EXPECT_EQ(f.inc.dtheta_r, 0.0);
      }
    }
  }
}

TEST(DiskWallFrame, SlipOfTheContactPointOnATurningWall) {
  // A grain that stays still while the wall turns under it: its contact point c - r n slips by
  // minus the motion of the wall's material point there (the wall's point at A's centre moves
  // by dtheta e_z x (c - pivot)); it rolls by -r dtheta relative to the wall.
  WallCase c = wall_case(0.7, 0.0, {0.1, 0.3});
  const double dtheta = 2e-4;
  c.w.dtheta = dtheta;
  c.w.point_displacement = dtheta * perp(c.a.centre - c.pivot);
  const Vec2 x = contact_tangent(c.w.normal);
  const Vec2 contact = c.a.centre - c.a.r * c.w.normal;
  const double slip = -dot(dtheta * perp(contact - c.pivot), x);  // A's point minus the wall's
  const ContactFrame f = disk_wall_frame(c.a, c.w);
  EXPECT_NEAR(f.inc.du_s, slip, 1e-15 * std::abs(slip) + 1e-20);
  EXPECT_NEAR(f.inc.du_r, -c.a.r * dtheta, 1e-18);
  EXPECT_DOUBLE_EQ(f.inc.dtheta_r, -dtheta);
}

TEST(DiskWallFrame, PureRollingOnAFixedWall) {
  for (double angle : {M_PI / 2, 0.4, -2.0}) {
    WallCase c = wall_case(angle, 0.0, {});
    const double dtheta = 2e-4;
    // Rolling without slip: the centre advances by -r dtheta along x.
    c.a.displacement = -c.a.r * dtheta * contact_tangent(c.w.normal);
    c.a.dtheta = dtheta;
    const ContactFrame f = disk_wall_frame(c.a, c.w);
    EXPECT_NEAR(f.inc.du_s, 0.0, 1e-18) << "no slip";
    EXPECT_NEAR(f.inc.du_r, c.a.r * dtheta, 1e-18);
    EXPECT_DOUBLE_EQ(f.inc.dtheta_r, dtheta);
  }
}

TEST(DiskWallFrame, SlidingAndSpinningOnAFixedWall) {
  WallCase c = wall_case(0.9, 1e-6, {});
  const Vec2 x = contact_tangent(c.w.normal);
  c.a.displacement = 3e-7 * x;
  ContactFrame f = disk_wall_frame(c.a, c.w);
  EXPECT_NEAR(f.inc.du_s, 3e-7, 1e-20);
  EXPECT_NEAR(f.inc.du_r, 0.0, 1e-20);
  // The wall sliding under a still grain: the opposite slip.
  c.a.displacement = {};
  c.w.point_displacement = 3e-7 * x;
  f = disk_wall_frame(c.a, c.w);
  EXPECT_NEAR(f.inc.du_s, -3e-7, 1e-20);
  // A grain spinning in place over a fixed wall: slip and rolling r dtheta, as against a disk.
  c.w.point_displacement = {};
  c.a.dtheta = 1e-4;
  f = disk_wall_frame(c.a, c.w);
  EXPECT_NEAR(f.inc.du_s, c.a.r * 1e-4, 1e-18);
  EXPECT_NEAR(f.inc.du_r, c.a.r * 1e-4, 1e-18);
  EXPECT_DOUBLE_EQ(f.inc.dtheta_r, 1e-4);
  // Normal approach: no tangential increments.
  c.a.dtheta = 0.0;
  c.a.displacement = -1e-7 * c.w.normal;
  f = disk_wall_frame(c.a, c.w);
  EXPECT_NEAR(f.inc.du_s, 0.0, 1e-20);
  EXPECT_NEAR(f.inc.du_r, 0.0, 1e-20);
}

TEST(DiskWallFrame, AgreesWithAFixedImageGrain) {
  // Against a fixed wall, the wall reads as a fixed equal grain mirrored behind it: same
  // du_s, du_r, dtheta_r as disk_disk_frame against that grain (touching, so no lever effect).
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    WallCase c = wall_case(3.0 * unit(rng), 0.0, {});
    c.a.displacement = {1e-7 * unit(rng), 1e-7 * unit(rng)};
    c.a.dtheta = 1e-4 * unit(rng);
    const DiskMotion image{c.w.contact_point - c.a.r * c.w.normal, {}, 0.0, c.a.r};
    const ContactFrame wall = disk_wall_frame(c.a, c.w);
    const ContactFrame disk = disk_disk_frame(c.a, image);
    // d = 2 r_A: dtheta_o = -t / (2 r_A), so da = r_A dtheta_A + t/2 and db = t/2 exactly.
    const double tol = 1e-12 * (std::abs(wall.inc.du_s) + std::abs(wall.inc.du_r)) + 1e-20;
    EXPECT_NEAR(wall.inc.du_s, disk.inc.du_s, tol);
    EXPECT_NEAR(wall.inc.du_r, disk.inc.du_r, tol);
    EXPECT_DOUBLE_EQ(wall.inc.dtheta_r, disk.inc.dtheta_r);
  }
}
