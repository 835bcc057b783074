#include "legd/estimator/leg_kinematics.hpp"

#include <stdexcept>

#include "legd/dynamics/configuration.hpp"
#include "legd/dynamics/kinematics.hpp"

namespace legd::estimator {

LegKinematics::LegKinematics(const dynamics::Model& model, const LegKinematicsNames& names)
    : model_(model), data_(model_) {
  if (!model_.floating_base) {
    throw std::invalid_argument("legd::estimator::LegKinematics: the model needs a floating base");
  }
  for (std::size_t j = 0; j < kNumJoints; ++j) {
    q_index_[j] = model_.joint_q_index(names.joints[j]);  // throws with the name if absent
    v_index_[j] = model_.joint_v_index(names.joints[j]);
  }
  for (std::size_t f = 0; f < kNumLegs; ++f) foot_frame_[f] = model_.frame_id(names.feet[f]);
  q_ = dynamics::neutral(model_);  // base at the origin, identity orientation
  v_ = Eigen::VectorXd::Zero(model_.nv);
  for (auto& p : p_BF_) p.setZero();
  for (auto& v : v_BF_) v.setZero();
}

void LegKinematics::compute(const Vector12d& q, const Vector12d& dq, const Eigen::Vector3d& omega_B) {
  // With the base at the identity pose, world-aligned quantities are base quantities.
  for (std::size_t j = 0; j < kNumJoints; ++j) {
    q_[q_index_[j]] = q[static_cast<Eigen::Index>(j)];
    v_[v_index_[j]] = dq[static_cast<Eigen::Index>(j)];
  }
  v_.segment<3>(3) = omega_B;  // base linear velocity stays 0: v_BF is relative to the base
  dynamics::forward_kinematics(model_, data_, q_, v_);
  for (std::size_t f = 0; f < kNumLegs; ++f) {
    const int frame = foot_frame_[f];
    p_BF_[f] = data_.p_WF[static_cast<std::size_t>(frame)];
    // Linear part of the world-aligned twist = d/dt p_WF = w_B x p_BF + J_BF dq here.
    v_BF_[f] = dynamics::frame_velocity(model_, data_, frame, dynamics::ReferenceFrame::kWorldAligned)
                   .head<3>();
  }
}

}  // namespace legd::estimator
