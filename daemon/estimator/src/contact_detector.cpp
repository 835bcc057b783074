#include "legd/estimator/contact_detector.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/LU>

#include "legd/dynamics/configuration.hpp"
#include "legd/dynamics/dynamics.hpp"
#include "legd/dynamics/jacobians.hpp"

namespace legd::estimator {

ContactDetector::ContactDetector(const dynamics::Model& model, const ContactDetectorParams& params,
                                 const LegKinematicsNames& names)
    : model_(model), data_(model_), params_(params) {
  if (!model_.floating_base) throw std::invalid_argument("legd::estimator::ContactDetector: needs a floating base");
  if (!(std::isfinite(params.force_off) && std::isfinite(params.force_on) && params.force_off < params.force_on)) {
    throw std::invalid_argument("legd::estimator::ContactDetector: need force_off < force_on, both finite");
  }
  if (!(params.min_jacobian_determinant >= 0.0)) {
    throw std::invalid_argument("legd::estimator::ContactDetector: min_jacobian_determinant must be >= 0");
  }
  for (std::size_t j = 0; j < kNumJoints; ++j) {
    q_index_[j] = model_.joint_q_index(names.joints[j]);
    v_index_[j] = model_.joint_v_index(names.joints[j]);
  }
  for (std::size_t f = 0; f < kNumLegs; ++f) foot_frame_[f] = model_.frame_id(names.feet[f]);
  q_ = dynamics::neutral(model_);
  J_ = dynamics::Matrix6Xd::Zero(6, model_.nv);
  for (auto& f : f_WF_) f.setZero();
}

void ContactDetector::set_contact(bool in_contact) {
  contact_.fill(in_contact);
  probability_.fill(in_contact ? 1.0 : 0.0);
}

bool ContactDetector::update(const Vector12d& q, const Vector12d& tau, const Eigen::Vector4d& quat_WB) {
  if (!q.allFinite() || !tau.allFinite() || !quat_WB.allFinite() || !(quat_WB.norm() > 0.5)) return false;
  for (std::size_t j = 0; j < kNumJoints; ++j) q_[q_index_[j]] = q[static_cast<Eigen::Index>(j)];
  q_.segment<4>(3) = quat_WB.normalized();  // (w, x, y, z), the model's order
  // g(q) runs forward_kinematics(q), which the Jacobians below need as well.
  const Eigen::VectorXd& g = dynamics::gravity_vector(model_, data_, q_);
  for (std::size_t f = 0; f < kNumLegs; ++f) {
    dynamics::frame_jacobian(model_, data_, foot_frame_[f], dynamics::ReferenceFrame::kWorldAligned, J_);
    Eigen::Matrix3d J_leg;  // d p_WF / d (this leg's joints), world axes
    Eigen::Vector3d rhs;
    for (int k = 0; k < 3; ++k) {
      const std::size_t j = 3 * f + static_cast<std::size_t>(k);
      J_leg.col(k) = J_.block<3, 1>(0, v_index_[j]);
      rhs[k] = g[v_index_[j]] - tau[static_cast<Eigen::Index>(j)];
    }
    if (std::abs(J_leg.determinant()) < params_.min_jacobian_determinant) continue;
    f_WF_[f] = J_leg.transpose().partialPivLu().solve(rhs);
    const double fz = f_WF_[f].z();
    if (contact_[f] && fz < params_.force_off) contact_[f] = false;
    if (!contact_[f] && fz > params_.force_on) contact_[f] = true;
    probability_[f] = std::clamp((fz - params_.force_off) / (params_.force_on - params_.force_off), 0.0, 1.0);
  }
  return true;
}

}  // namespace legd::estimator
