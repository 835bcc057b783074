// GroundFrame (ground.hpp): the walk's frame on a configured plane.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "legd/impedance_qp/ground.hpp"

namespace legd::impedance_qp {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

GroundSettings slope(double deg, double shift) {
  GroundSettings s;
  s.normal = Eigen::AngleAxisd(-deg * kDeg, Vec3::UnitY()) * Vec3::UnitZ();  // rises towards +x
  s.com_shift = shift;
  return s;
}

TEST(Ground, LevelNormalIsTheIdentityAndUnused) {
  GroundFrame g{GroundSettings{}};
  EXPECT_TRUE(g.level());
  EXPECT_FALSE(GroundFrame(slope(1.0, 1.0)).level());
}

TEST(Ground, HeightIsAlongTheNormalAndXyTheGravityProjectionAtFullShift) {
  GroundFrame g(slope(30.0, 1.0));
  g.set_origin(Vec3(0.3, -0.2, 0.1));
  EXPECT_NEAR(g.inclination(), 30.0 * kDeg, 1e-12);
  const Vec3 n = g.settings().normal.normalized();
  const Vec3 p(0.5, 0.1, 0.7);
  const Vec3 pg = g.point_to_ground(p);
  EXPECT_NEAR(pg.z(), n.dot(p - g.origin()), 1e-12) << "z: distance to the plane along n";
  EXPECT_LT((g.point_to_world(pg) - p).norm(), 1e-12);
  // The point below p along gravity on the plane has the same G xy and z = 0.
  const double down = n.dot(p - g.origin()) / n.z();
  const Vec3 foot = g.point_to_ground(p - down * Vec3::UnitZ());
  EXPECT_NEAR(foot.z(), 0.0, 1e-12);
  EXPECT_NEAR(foot.x(), pg.x(), 1e-12);
  EXPECT_NEAR(foot.y(), pg.y(), 1e-12);
  // Shift 0: G is the plane's rotation; xy the normal projection (uphill of the vertical one).
  GroundFrame r(slope(30.0, 0.0));
  r.set_origin(g.origin());
  const Vec3 pr = r.point_to_ground(p);
  EXPECT_NEAR(pr.z(), pg.z(), 1e-12);
  EXPECT_NEAR(pr.x() - pg.x(), pg.z() * std::tan(30.0 * kDeg), 1e-12) << "h tan(theta) uphill";
}

TEST(Ground, BlendOverOriginPutsThePointOverTheOriginAndVelocitiesFollowTheBlend) {
  GroundFrame g(slope(30.0, 0.7));
  g.set_origin(Vec3::Zero());
  // A point 0.45 m off the plane, 0.1 m uphill of the origin along the plane's normal
  // projection: 0.1 / (0.45 tan 30) of the full shift puts it over the origin.
  const Vec3 n = g.settings().normal.normalized();
  const Vec3 uphill = Eigen::AngleAxisd(-30.0 * kDeg, Vec3::UnitY()) * Vec3::UnitX();
  const Vec3 p = 0.1 * uphill + 0.45 * n;
  const double b = g.blend_over_origin(p);
  EXPECT_NEAR(b, 0.1 / (0.45 * std::tan(30.0 * kDeg)) / 0.7, 1e-9);
  g.set_blend(b, 0.0);
  EXPECT_NEAR(g.point_to_ground(p).head<2>().norm(), 0.0, 1e-9);
  // p_W = o + A(b(t)) p_G: a fixed G point moves in W at velocity_to_world(0, p_G).
  const Vec3 pg(0.2, -0.1, 0.4);
  const double rate = 0.8, dt = 1e-6;
  g.set_blend(0.5, rate);
  const Vec3 v = g.velocity_to_world(Vec3::Zero(), pg);
  const Vec3 w0 = g.point_to_world(pg);
  g.set_blend(0.5 + rate * dt, rate);
  EXPECT_LT(((g.point_to_world(pg) - w0) / dt - v).norm(), 1e-6);
  EXPECT_LT(g.velocity_to_ground(v, pg).norm(), 1e-9) << "and back: at rest in G";
}

TEST(Ground, MeasurementsGoIntoTheGroundFrame) {
  GroundFrame g(slope(30.0, 0.7));
  g.set_origin(Vec3(0.1, 0.0, 0.05));
  locomotion::GaitMeasurement m;
  m.com = Vec3(0.2, 0.05, 0.6);
  m.com_vel = Vec3(0.1, 0.0, 0.05);
  for (int f = 0; f < kFeet; ++f) m.feet[static_cast<std::size_t>(f)] = Vec3(0.1 * f, 0.2, 0.3);
  const Vec3 p_WB(0.25, 0.0, 0.65);
  const locomotion::GaitMeasurement r = g.to_ground(m, p_WB);
  EXPECT_LT((r.com - g.point_to_ground(m.com)).norm(), 1e-12);
  EXPECT_LT((r.com_vel - g.vector_to_ground(m.com_vel)).norm(), 1e-12);
  EXPECT_LT((r.feet[2] - g.point_to_ground(m.feet[2])).norm(), 1e-12);
  EXPECT_NEAR(r.base_z, g.point_to_ground(p_WB).z(), 1e-12) << "the base's height above the plane";
}

TEST(Ground, TargetsMapTheWalkBackWithTheTorsoOnTheSlope) {
  GroundSettings s = slope(20.0, 1.0);
  s.torso_alignment = 0.5;
  GroundFrame g(s);
  g.set_origin(Vec3(0.0, 0.0, 0.2));
  locomotion::GaitTargets w;
  w.com = Vec3(0.1, 0.02, 0.4);  // COM x, y and the base's height in G
  w.com_vel = Vec3(0.1, 0.0, 0.0);
  w.yaw = 0.3;
  w.yaw_rate = 0.1;
  for (int f = 0; f < kFeet; ++f) w.foot[static_cast<std::size_t>(f)] = Vec3(0.4 * (f < 2 ? 1 : -1), 0.25, 0.05);
  const Vec3 p_WB = g.point_to_world(Vec3(0.1, 0.02, 0.4));
  const Vec3 p_com = p_WB;  // no offset: the COM target is the base target
  const Targets t = g.targets(w, p_com, p_WB, true);
  EXPECT_LT((t.p_WB - g.point_to_world(w.com)).norm(), 1e-12);
  EXPECT_LT((t.v_WB - g.vector_to_world(w.com_vel)).norm(), 1e-12);
  EXPECT_LT((t.foot[0] - g.point_to_world(w.foot[0])).norm(), 1e-12);
  const Mat3 R = (Eigen::AngleAxisd(-10.0 * kDeg, Vec3::UnitY()) * Eigen::AngleAxisd(0.3, Vec3::UnitZ())).toRotationMatrix();
  EXPECT_LT((t.R_WB - R).norm(), 1e-12) << "half the slope, then the heading";
  EXPECT_LT((t.w_WB - 0.1 * R.col(2)).norm(), 1e-12);
  EXPECT_NEAR(g.yaw_of(Mat3(Eigen::AngleAxisd(-20.0 * kDeg, Vec3::UnitY()) * Eigen::AngleAxisd(0.3, Vec3::UnitZ()))), 0.3,
              1e-12);
}

}  // namespace
}  // namespace legd::impedance_qp
