#include "legd/impedance_qp/ground.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace legd::impedance_qp {

GroundFrame::GroundFrame(const GroundSettings& s) noexcept : s_(s) {
  const Vec3 n = s_.normal.normalized();
  const Vec3 axis = Vec3::UnitZ().cross(n);
  level_ = axis.norm() == 0.0;
  if (level_) return;
  theta_ = std::atan2(axis.norm(), n.z());
  const Vec3 u = axis.normalized();
  R_ = Eigen::AngleAxisd(theta_, u).toRotationMatrix();
  R_torso_ = Eigen::AngleAxisd(s_.torso_alignment * theta_, u).toRotationMatrix();
  A_.col(0) = R_.col(0);
  A_.col(1) = R_.col(1);
  z_shear_ = Vec3::UnitZ() / n.z() - R_.col(2);
  set_blend(1.0, 0.0);
}

void GroundFrame::set_blend(double b, double b_rate) noexcept {
  if (level_) return;
  shift_ = b * s_.com_shift;
  A_.col(2) = R_.col(2) + shift_ * z_shear_;
  A_inv_ = A_.inverse();
  A_dot_.setZero();
  A_dot_.col(2) = b_rate * s_.com_shift * z_shear_;
}

double GroundFrame::blend_over_origin(const Vec3& p_W) const noexcept {
  if (level_ || s_.com_shift <= 0.0) return 1.0;
  // R^T (p - o) = (x + z u k_x, y + z u k_y, z (1 + u k_z)) with k = R^T z_shear, u = b com_shift:
  // x, y = q_xy - q_z w k_xy with w = u / (1 + u k_z); least squares for x, y = 0 in w.
  const Vec3 q = R_.transpose() * (p_W - o_);
  const Vec3 k = R_.transpose() * z_shear_;
  const double kk = k.x() * k.x() + k.y() * k.y();
  if (kk <= 0.0 || std::abs(q.z()) < 1e-6) return 1.0;
  const double w = (q.x() * k.x() + q.y() * k.y()) / (q.z() * kk);
  const double den = 1.0 - w * k.z();
  if (den <= 1e-6) return 1.0;
  return std::clamp(w / den / s_.com_shift, 0.0, 1.0);
}

double GroundFrame::yaw_of(const Mat3& R_WB) const noexcept {
  const Mat3 R_GB = R_.transpose() * R_WB;
  return std::atan2(R_GB(1, 0), R_GB(0, 0));
}

locomotion::GaitMeasurement GroundFrame::to_ground(const locomotion::GaitMeasurement& m,
                                                   const Vec3& p_WB) const noexcept {
  locomotion::GaitMeasurement g = m;
  for (std::size_t i = 0; i < static_cast<std::size_t>(kFeet); ++i) {
    g.feet[i] = point_to_ground(m.feet[i]);
    g.feet_vel[i] = velocity_to_ground(m.feet_vel[i], g.feet[i]);
  }
  g.com = point_to_ground(m.com);
  g.com_vel = velocity_to_ground(m.com_vel, g.com);
  g.base_z = point_to_ground(p_WB).z();
  return g;
}

Targets GroundFrame::targets(const locomotion::GaitTargets& g, const Vec3& p_com, const Vec3& p_WB,
                             bool com_task) const noexcept {
  // The walk's g.com mixes the COM (x, y) with the base (height); d is the base's offset
  // from the COM in G, taken as constant over the tick.
  const Vec3 d = vector_to_ground(p_WB - p_com);
  const Vec3 com_W = point_to_world(Vec3(g.com.x(), g.com.y(), g.com.z() - d.z()));
  const Vec3 base_W = point_to_world(Vec3(g.com.x() + d.x(), g.com.y() + d.y(), g.com.z()));
  locomotion::GaitTargets w = g;
  w.com = Vec3(com_W.x(), com_W.y(), base_W.z());
  w.com_vel = velocity_to_world(g.com_vel, g.com);
  w.com_acc = vector_to_world(g.com_acc);
  for (std::size_t i = 0; i < static_cast<std::size_t>(kFeet); ++i) {
    w.foot[i] = point_to_world(g.foot[i]);
    w.foot_vel[i] = velocity_to_world(g.foot_vel[i], g.foot[i]);
    w.foot_acc[i] = vector_to_world(g.foot_acc[i]);
  }
  // make_targets places the base (com_task off) at the COM target less this offset.
  Targets t = make_targets(w, p_com - p_WB, com_task);
  t.R_WB = torso_rotation(g.yaw);
  t.w_WB = torso_rate(g.yaw_rate);
  return t;
}

}  // namespace legd::impedance_qp
