#pragma once
// A simple contact detector from the measured joint torques: the quasi-static foot force
//
//   J_leg' f_WF = g_leg(q) - tau_leg      =>   f_WF = J_leg^-T (g_leg - tau_leg)
//
// (the joint rows of M vdot + h = tau + sum J' f with vdot = v = 0; the leg's own inertia
// and Coriolis terms are neglected, so a fast swing leg reads a few tens of N). f_WF is
// the force of the ground on the foot, in W; the foot is in contact when its vertical
// component passes force_on and stays until it falls below force_off (hysteresis).
// stance_probability() ramps linearly from 0 at force_off to 1 at force_on, usable as
// EstimatorInput::stance (alone, or multiplied with the gait schedule's).
//
// Construction is not real-time safe (copies the model, sizes buffers, throws
// std::invalid_argument for bad parameters or names); update() is real-time safe.

#include <array>

#include <Eigen/Core>

#include "legd/dynamics/data.hpp"
#include "legd/dynamics/model.hpp"
#include "legd/estimator/leg_kinematics.hpp"
#include "legd/estimator/types.hpp"

namespace legd::estimator {

struct ContactDetectorParams {
  double force_on = 40.0;   ///< [N] vertical foot force above which a foot touches down
  double force_off = 20.0;  ///< [N] below which it lifts off; force_off < force_on
  /// Legs whose |det J_leg| (m^3) is below this (a stretched leg) keep their last force.
  double min_jacobian_determinant = 1e-5;
};

class ContactDetector {
 public:
  explicit ContactDetector(const dynamics::Model& model, const ContactDetectorParams& params = {},
                           const LegKinematicsNames& names = {});

  /// tau: [Nm] measured joint torques (legd order); quat_WB: base orientation (w, x, y, z).
  /// Non-finite inputs leave everything unchanged and return false. Real-time safe.
  bool update(const Vector12d& q, const Vector12d& tau, const Eigen::Vector4d& quat_WB);

  const std::array<Eigen::Vector3d, kNumLegs>& foot_forces() const { return f_WF_; }  ///< [N], W
  const std::array<bool, kNumLegs>& contact() const { return contact_; }
  const std::array<double, kNumLegs>& stance_probability() const { return probability_; }
  /// Sets every foot's contact state (e.g. all true when the robot is known to stand).
  void set_contact(bool in_contact);

 private:
  dynamics::Model model_;
  dynamics::Data data_;
  ContactDetectorParams params_;
  std::array<int, kNumJoints> q_index_{};
  std::array<int, kNumJoints> v_index_{};
  std::array<int, kNumLegs> foot_frame_{};
  Eigen::VectorXd q_;
  dynamics::Matrix6Xd J_;
  std::array<Eigen::Vector3d, kNumLegs> f_WF_{};
  std::array<bool, kNumLegs> contact_{};
  std::array<double, kNumLegs> probability_{};
};

}  // namespace legd::estimator
