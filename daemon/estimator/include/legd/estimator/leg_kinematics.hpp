#pragma once
// Foot positions and velocities relative to the base, from the joint encoders and the
// gyro, through legd::dynamics on the robot model.
//
//   p_BF = p_BF(q)                      foot F's frame origin in B
//   v_BF = w_B x p_BF + J_BF(q) dq      velocity of F relative to the base origin, in B,
//                                       of a base with angular velocity w_B
//
// With the foot still on the ground, v_WB = -R_WB v_BF (the stance-leg velocity
// measurement of the filter). The constructor is not real-time safe (it copies the model,
// sizes the dynamics Data, looks names up and throws std::invalid_argument for a missing
// joint or frame); compute() is real-time safe: no allocation, no exceptions.

#include <array>
#include <string>

#include <Eigen/Core>

#include "legd/dynamics/data.hpp"
#include "legd/dynamics/model.hpp"
#include "legd/estimator/types.hpp"

namespace legd::estimator {

struct LegKinematicsNames {
  /// legd joint order; each must be a revolute joint of the model.
  std::array<std::string, kNumJoints> joints{"LF_HAA", "LF_HFE", "LF_KFE", "RF_HAA", "RF_HFE",
                                             "RF_KFE", "LH_HAA", "LH_HFE", "LH_KFE", "RH_HAA",
                                             "RH_HFE", "RH_KFE"};
  /// Frames whose origins are the feet (the point assumed still in stance).
  std::array<std::string, kNumLegs> feet{"LF_FOOT", "RF_FOOT", "LH_FOOT", "RH_FOOT"};
};

class LegKinematics {
 public:
  /// `model` must have a floating base. Not real-time safe.
  explicit LegKinematics(const dynamics::Model& model, const LegKinematicsNames& names = {});

  /// Computes p_BF and v_BF of every foot. Real-time safe.
  void compute(const Vector12d& q, const Vector12d& dq, const Eigen::Vector3d& omega_B);

  const Eigen::Vector3d& p_BF(std::size_t foot) const { return p_BF_[foot]; }
  const Eigen::Vector3d& v_BF(std::size_t foot) const { return v_BF_[foot]; }
  const dynamics::Model& model() const { return model_; }
  /// Index into the model's q of each legd joint.
  const std::array<int, kNumJoints>& q_index() const { return q_index_; }

 private:
  dynamics::Model model_;
  dynamics::Data data_;
  std::array<int, kNumJoints> q_index_{};
  std::array<int, kNumJoints> v_index_{};
  std::array<int, kNumLegs> foot_frame_{};
  Eigen::VectorXd q_;  // model configuration, base at the origin with identity orientation
  Eigen::VectorXd v_;  // [0, w_B, joint rates]
  std::array<Eigen::Vector3d, kNumLegs> p_BF_{};
  std::array<Eigen::Vector3d, kNumLegs> v_BF_{};
};

}  // namespace legd::estimator
