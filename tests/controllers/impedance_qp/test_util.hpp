#pragma once
// Shared by the impedance_qp tests: the ANYmal model of config/robot/anymal_b.urdf, the
// nominal stance and random states.
#include <Eigen/Geometry>
#include <array>
#include <random>

#include "legd/dynamics/urdf.hpp"
#include "legd/impedance_qp/controller.hpp"
#include "legd/testing/paths.hpp"

namespace legd::impedance_qp::test {

using Vec19 = Eigen::Matrix<double, 19, 1>;

inline dynamics::Model anymal() {
  return dynamics::model_from_urdf_file(legd::testing::source_path("config/robot/anymal_b.urdf").string());
}

/// The nominal stance (front HFE +0.4, KFE -0.8; hind HFE -0.4, KFE +0.8) in joint order.
inline constexpr std::array<double, kNj> kStance = {0.0, 0.4, -0.8, 0.0, 0.4, -0.8,
                                                     0.0, -0.4, 0.8, 0.0, -0.4, 0.8};

/// Level base at (0, 0, height), joints at the stance.
inline Vec19 stance_q(double height) {
  Vec19 q = Vec19::Zero();
  q[2] = height;
  q[3] = 1.0;
  for (int i = 0; i < kNj; ++i) q[7 + i] = kStance[static_cast<std::size_t>(i)];
  return q;
}

/// A random pose near the stance: base tilted up to ~0.3 rad, joints +-0.3 rad around the
/// stance, and random velocities (base 0.5 m/s, 0.5 rad/s; joints 2 rad/s).
inline void random_state(std::mt19937_64& rng, Vec19& q, Vec18& v) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  q = stance_q(0.5 + 0.05 * u(rng));
  q[0] = 0.3 * u(rng);
  q[1] = 0.3 * u(rng);
  const Eigen::Vector3d axis(u(rng), u(rng), u(rng));
  const Eigen::Quaterniond quat(Eigen::AngleAxisd(0.3 * u(rng), axis.normalized()));
  q.segment<4>(3) << quat.w(), quat.x(), quat.y(), quat.z();
  for (int i = 0; i < kNj; ++i) q[7 + i] += 0.3 * u(rng);
  for (int i = 0; i < 6; ++i) v[i] = 0.5 * u(rng);
  for (int i = 6; i < kNv; ++i) v[i] = 2.0 * u(rng);
}

/// Stance masks used by the tests: four feet, each triangle, a diagonal pair.
inline constexpr std::array<StanceMask, 6> kMasks = {0xF, 0xE, 0xD, 0xB, 0x7, 0x9};

/// Solves the constrained dynamics M qdd + h = B tau + Jc' lambda, Jc qdd + Jcdot v = 0
/// (the KKT system) for qdd and lambda.
inline void constrained_dynamics(const Mat18& M, const Vec18& h, const MatK18& Jc, const VecK& drift,
                                 const Vec18& Btau, Vec18& qdd, Eigen::VectorXd& lambda) {
  const int k = static_cast<int>(Jc.rows());
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(kNv + k, kNv + k);
  K.topLeftCorner(kNv, kNv) = M;
  K.topRightCorner(kNv, k) = -Jc.transpose();
  K.bottomLeftCorner(k, kNv) = Jc;
  Eigen::VectorXd rhs(kNv + k);
  rhs.head(kNv) = Btau - h;
  rhs.tail(k) = -drift;
  const Eigen::VectorXd x = K.fullPivLu().solve(rhs);
  qdd = x.head(kNv);
  lambda = x.tail(k);
}

}  // namespace legd::impedance_qp::test
