#pragma once
// The walk's ground frame on a configured plane (a slope; docs/controller.md, "Slopes").
//
// The static walk (legd::locomotion::StaticWalk) plans on flat ground: feet, COM and ZMP in
// the xy plane, heights along z, gravity along -z. On a plane with normal n (given by
// configuration, as in the paper: no perception) the plugin runs it unchanged in a ground
// frame G whose xy plane is the ground plane and whose z coordinate is the height along n:
//
//   p_W = o + A p_G,   A = [R e_x, R e_y, a_z],   a_z = (1 - s) R e_z + s e_z / (e_z . n)
//
// R is the smallest rotation taking e_z to n, o a point of the plane (the mean foot at
// activation) and s = com_shift. With s = 1, a_z is vertical: a point's G xy are those of
// its gravity projection onto the plane, so the walk's support margins and ZMP are the
// ones gravity acts on (the COM stands h tan(theta) uphill of its normal projection). With
// s = 0 the map is the rotation R (xy: the normal projection). Either way a point's G z is
// its distance to the plane along n (n . a_z = 1). Measurements go into G (points with o,
// velocities with A^-1), the walk's targets come back with A; the torso's orientation target
// is R_a Rz(yaw), R_a the rotation about the same axis by torso_alignment times the slope.
//
// A level plane (n = e_z) is the identity: the plugin does not use the frame at all then,
// so flat-ground behaviour is unchanged bit for bit. Everything here is real-time safe.

#include "legd/impedance_qp/controller.hpp"
#include "legd/impedance_qp/types.hpp"
#include "legd/locomotion/static_walk.hpp"

namespace legd::impedance_qp {

struct GroundSettings {
  Vec3 normal = Vec3::UnitZ();  ///< ground plane normal, world (unit, z > 0): contact.normal
  double torso_alignment = 1.0;  ///< of the slope the torso's orientation target follows, [0, 1]
  double com_shift = 1.0;        ///< G's z axis: 0 along n, 1 vertical (the gravity projection), [0, 1]
  /// [s] After activation the shift is blended in from 0 over this time (minimum jerk), so
  /// that a robot standing with its torso over its feet moves its COM to the gravity line
  /// slowly instead of in one step of the walk's stand plan, [0, 20]
  double shift_time = 1.0;
};

class GroundFrame {
 public:
  explicit GroundFrame(const GroundSettings& s = {}) noexcept;

  /// The plane is level (n = e_z): the frame is the identity and is not used.
  bool level() const noexcept { return level_; }
  const GroundSettings& settings() const noexcept { return s_; }
  /// The slope's inclination theta [rad] (angle of n to e_z).
  double inclination() const noexcept { return theta_; }

  void set_origin(const Vec3& o_W) noexcept { o_ = o_W; }
  /// The shift in force (blend b in [0, 1] of com_shift) and its rate [1/s]: A changes with
  /// it, and velocities take its rate into account (p_W = o + A(t) p_G).
  void set_blend(double b, double b_rate) noexcept;
  double shift() const noexcept { return shift_; }
  /// The blend in [0, 1] at which the point p_W (the COM) lies over the origin in G (xy
  /// nearest 0): where a blend-in starts from a standing robot.
  double blend_over_origin(const Vec3& p_W) const noexcept;
  const Vec3& origin() const noexcept { return o_; }

  Vec3 point_to_ground(const Vec3& p_W) const noexcept { return A_inv_ * (p_W - o_); }
  Vec3 vector_to_ground(const Vec3& v_W) const noexcept { return A_inv_ * v_W; }
  Vec3 point_to_world(const Vec3& p_G) const noexcept { return o_ + A_ * p_G; }
  Vec3 vector_to_world(const Vec3& v_G) const noexcept { return A_ * v_G; }
  /// Velocities of points (p_W = o + A(t) p_G): v_G = A^-1 (v_W - A' p_G), v_W = A v_G + A' p_G.
  Vec3 velocity_to_ground(const Vec3& v_W, const Vec3& p_G) const noexcept { return A_inv_ * (v_W - A_dot_ * p_G); }
  Vec3 velocity_to_world(const Vec3& v_G, const Vec3& p_G) const noexcept { return A_ * v_G + A_dot_ * p_G; }

  /// The heading (yaw about n) of a base orientation: that of R^T R_WB.
  double yaw_of(const Mat3& R_WB) const noexcept;
  /// The torso's orientation target for a heading, and its angular velocity (world).
  Mat3 torso_rotation(double yaw) const noexcept { return R_torso_ * Mat3(Eigen::AngleAxisd(yaw, Vec3::UnitZ())); }
  Vec3 torso_rate(double yaw_rate) const noexcept { return R_torso_.col(2) * yaw_rate; }

  /// The walk's measurement (world) expressed in G; p_WB: the base origin (world), whose G
  /// height becomes base_z.
  locomotion::GaitMeasurement to_ground(const locomotion::GaitMeasurement& m, const Vec3& p_WB) const noexcept;

  /// The controller's targets for the walk's targets g (in G). g.com is (COM x, COM y, base
  /// height) in G; the base's offset from the COM is this tick's (p_WB, p_com measured, world).
  Targets targets(const locomotion::GaitTargets& g, const Vec3& p_com, const Vec3& p_WB,
                  bool com_task) const noexcept;

 private:
  GroundSettings s_;
  bool level_ = true;
  double theta_ = 0.0;
  Mat3 A_ = Mat3::Identity(), A_inv_ = Mat3::Identity(), A_dot_ = Mat3::Zero();
  Vec3 z_shear_ = Vec3::Zero();  // d a_z / d shift: e_z / (e_z . n) - R e_z
  double shift_ = 1.0;
  Mat3 R_ = Mat3::Identity(), R_torso_ = Mat3::Identity();
  Vec3 o_ = Vec3::Zero();
};

}  // namespace legd::impedance_qp
