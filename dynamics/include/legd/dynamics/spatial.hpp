#pragma once
// Spatial algebra used by legd::dynamics. Real-time safe: header-only, fixed-size Eigen.
//
// Conventions (see docs/dynamics.md):
//   * A motion vector (twist, spatial acceleration) is m = [v; w]: linear part first, then
//     angular. Its linear part is the velocity of the point that coincides with the origin
//     of the frame it is expressed in (Featherstone's spatial velocity), not of a body point.
//   * A force vector (wrench) is f = [f; n]: force first, then moment about the origin.
//   * Inside the algorithms every spatial quantity is expressed in the world frame W at the
//     world origin ("absolute coordinates"); sums over the tree then need no transforms.

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

namespace legd::dynamics {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Matrix6Xd = Eigen::Matrix<double, 6, Eigen::Dynamic>;
using Matrix3Xd = Eigen::Matrix<double, 3, Eigen::Dynamic>;

/// [w]x, the cross-product matrix: skew(w) * x == w.cross(x).
inline Eigen::Matrix3d skew(const Eigen::Vector3d& w) {
  Eigen::Matrix3d s;
  s << 0.0, -w.z(), w.y(), w.z(), 0.0, -w.x(), -w.y(), w.x(), 0.0;
  return s;
}

/// Motion cross product m1 x m2 = [w1 x v2 + v1 x w2; w1 x w2] (Featherstone's crm).
inline Vector6d cross_motion(const Vector6d& m1, const Vector6d& m2) {
  const Eigen::Vector3d v1 = m1.head<3>(), w1 = m1.tail<3>();
  const Eigen::Vector3d v2 = m2.head<3>(), w2 = m2.tail<3>();
  Vector6d r;
  r.head<3>() = w1.cross(v2) + v1.cross(w2);
  r.tail<3>() = w1.cross(w2);
  return r;
}

/// Force cross product m x* f = [w x f; w x n + v x f] (Featherstone's crf).
inline Vector6d cross_force(const Vector6d& m, const Vector6d& f) {
  const Eigen::Vector3d v = m.head<3>(), w = m.tail<3>();
  const Eigen::Vector3d lin = f.head<3>(), ang = f.tail<3>();
  Vector6d r;
  r.head<3>() = w.cross(lin);
  r.tail<3>() = w.cross(ang) + v.cross(lin);
  return r;
}

/// Spatial inertia about the origin of the frame it is expressed in, stored by its ten
/// parameters: mass m [kg], first moment h = m c [kg m] (c the centre of mass), and the
/// rotational inertia I_o about the origin [kg m^2] (symmetric). As a 6x6 matrix acting on
/// [v; w]:  [ m 1   -[h]x ]
///          [ [h]x   I_o  ].
struct SpatialInertia {
  double m = 0.0;
  Eigen::Vector3d h = Eigen::Vector3d::Zero();
  Eigen::Matrix3d I = Eigen::Matrix3d::Zero();

  /// Momentum of a body with this inertia moving with twist t: [m v - h x w; h x v + I w].
  Vector6d operator*(const Vector6d& t) const {
    const Eigen::Vector3d v = t.head<3>(), w = t.tail<3>();
    Vector6d r;
    r.head<3>() = m * v - h.cross(w);
    r.tail<3>() = h.cross(v) + I * w;
    return r;
  }

  SpatialInertia& operator+=(const SpatialInertia& o) {
    m += o.m;
    h += o.h;
    I += o.I;
    return *this;
  }

  /// The 6x6 matrix form.
  Matrix6d matrix() const {
    Matrix6d M;
    const Eigen::Matrix3d H = skew(h);
    M.topLeftCorner<3, 3>() = m * Eigen::Matrix3d::Identity();
    M.topRightCorner<3, 3>() = -H;
    M.bottomLeftCorner<3, 3>() = H;
    M.bottomRightCorner<3, 3>() = I;
    return M;
  }

  /// The inertia of a body (mass, centre of mass c_B and rotational inertia I_C about the
  /// centre of mass, both in body frame B) placed at pose (R_WB, p_WB), about the world origin.
  static SpatialInertia from_body(double mass, const Eigen::Vector3d& c_B,
                                  const Eigen::Matrix3d& I_C, const Eigen::Matrix3d& R_WB,
                                  const Eigen::Vector3d& p_WB) {
    SpatialInertia s;
    const Eigen::Vector3d c_W = p_WB + R_WB * c_B;
    s.m = mass;
    s.h = mass * c_W;
    // Steiner: I_o = R I_C R' + m ([c]x)' [c]x = R I_C R' + m (|c|^2 1 - c c').
    s.I.noalias() = R_WB * I_C * R_WB.transpose();
    s.I += mass * (c_W.squaredNorm() * Eigen::Matrix3d::Identity() - c_W * c_W.transpose());
    return s;
  }
};

/// The 6x6 motion transform taking body coordinates (at the body origin) to world
/// coordinates at the world origin, for a body at (R_WB, p_WB): [R, [p]x R; 0, R].
inline Matrix6d motion_transform(const Eigen::Matrix3d& R_WB, const Eigen::Vector3d& p_WB) {
  Matrix6d X;
  X.topLeftCorner<3, 3>() = R_WB;
  X.topRightCorner<3, 3>().noalias() = skew(p_WB) * R_WB;
  X.bottomLeftCorner<3, 3>().setZero();
  X.bottomRightCorner<3, 3>() = R_WB;
  return X;
}

}  // namespace legd::dynamics
