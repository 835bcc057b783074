#pragma once
// Shared by the estimator tests: the robot model and a leg inverse kinematics (test code:
// allocates freely).

#include <array>
#include <cmath>
#include <string>

#include <Eigen/Core>
#include <Eigen/LU>

#include "legd/dynamics/configuration.hpp"
#include "legd/dynamics/jacobians.hpp"
#include "legd/dynamics/kinematics.hpp"
#include "legd/dynamics/urdf.hpp"
#include "legd/estimator/leg_kinematics.hpp"
#include "legd/testing/paths.hpp"

namespace legd::estimator::test {

inline dynamics::Model anymal() {
  return dynamics::model_from_urdf_file(legd::testing::source_path("config/robot/anymal_b.urdf").string());
}

/// legd's nominal stance (the simulator's): HAA 0, front HFE +0.4 KFE -0.8, hind -0.4 +0.8.
inline Vector12d nominal_q() {
  Vector12d q;
  q << 0.0, 0.4, -0.8, 0.0, 0.4, -0.8, 0.0, -0.4, 0.8, 0.0, -0.4, 0.8;
  return q;
}

/// Foot positions in B and the leg Jacobians d p_BF / d q_leg, base at the identity pose.
class LegIk {
 public:
  explicit LegIk(const dynamics::Model& model) : model_(model), data_(model_), J_(6, model_.nv) {
    const LegKinematicsNames names;
    for (std::size_t j = 0; j < kNumJoints; ++j) {
      q_index_[j] = model_.joint_q_index(names.joints[j]);
      v_index_[j] = model_.joint_v_index(names.joints[j]);
    }
    for (std::size_t f = 0; f < kNumLegs; ++f) frame_[f] = model_.frame_id(names.feet[f]);
    q_ = dynamics::neutral(model_);
  }

  Eigen::Vector3d p_BF(const Vector12d& q, std::size_t foot) {
    set(q);
    dynamics::forward_kinematics(model_, data_, q_);
    return data_.p_WF[static_cast<std::size_t>(frame_[foot])];
  }

  Eigen::Matrix3d J_leg(const Vector12d& q, std::size_t foot) {
    set(q);
    dynamics::forward_kinematics(model_, data_, q_);
    dynamics::frame_jacobian(model_, data_, frame_[foot], dynamics::ReferenceFrame::kWorldAligned, J_);
    Eigen::Matrix3d J;
    for (int k = 0; k < 3; ++k) J.col(k) = J_.block<3, 1>(0, v_index_[3 * foot + static_cast<std::size_t>(k)]);
    return J;
  }

  /// Newton on each leg from `q` (in place) until |p_BF - target| < 1e-12; returns the
  /// largest remaining error [m].
  double solve(Vector12d& q, const std::array<Eigen::Vector3d, kNumLegs>& target) {
    double worst = 0.0;
    for (std::size_t f = 0; f < kNumLegs; ++f) {
      double err = 0.0;
      for (int it = 0; it < 30; ++it) {
        const Eigen::Vector3d e = target[f] - p_BF(q, f);
        err = e.norm();
        if (err < 1e-12) break;
        q.segment<3>(3 * static_cast<Eigen::Index>(f)) += J_leg(q, f).partialPivLu().solve(e);
      }
      worst = std::max(worst, err);
    }
    return worst;
  }

 private:
  void set(const Vector12d& q) {
    for (std::size_t j = 0; j < kNumJoints; ++j) q_[q_index_[j]] = q[static_cast<Eigen::Index>(j)];
  }
  dynamics::Model model_;
  dynamics::Data data_;
  dynamics::Matrix6Xd J_;
  std::array<int, kNumJoints> q_index_{};
  std::array<int, kNumJoints> v_index_{};
  std::array<int, kNumLegs> frame_{};
  Eigen::VectorXd q_;
};

inline Eigen::Vector4d wxyz(const Eigen::Quaterniond& q) { return {q.w(), q.x(), q.y(), q.z()}; }

}  // namespace legd::estimator::test
