#pragma once
// Everything a whole-body controller needs per tick, in one call that computes the shared
// parts (kinematics, velocities, world inertias) once.

#include <Eigen/Core>
#include <vector>

#include "legd/dynamics/data.hpp"
#include "legd/dynamics/model.hpp"

namespace legd::dynamics {

/// Outputs of compute_whole_body_terms besides data.M and data.h. Constructing it is not
/// real-time safe (allocates); compute_whole_body_terms is.
struct WholeBodyTerms {
  /// contact_frames: frame ids of the contact points (e.g. the four feet); base_frame: the
  /// frame whose 6-D Jacobian is wanted (e.g. "base"). Throws std::invalid_argument on bad ids.
  WholeBodyTerms(const Model& model, std::vector<int> contact_frames, int base_frame);

  std::vector<int> contact_frames;
  int base_frame;
  std::vector<Matrix3Xd> J_contact;            ///< 3 x nv each: d/dt p_WF = J v (world)
  std::vector<Eigen::Vector3d> drift_contact;  ///< Jdot v each: d2/dt2 p_WF at vdot = 0
  Matrix6Xd J_base;                            ///< 6 x nv, world-aligned [lin; ang]
  Vector6d drift_base = Vector6d::Zero();      ///< Jdot v of the base frame, world-aligned
};

/// Kinematics (poses, twists), M (data.M), h = C v + g (data.h), the contact Jacobians and
/// drifts, and the base Jacobian and drift. Real-time safe: no allocation.
void compute_whole_body_terms(const Model& model, Data& data,
                              const Eigen::Ref<const Eigen::VectorXd>& q,
                              const Eigen::Ref<const Eigen::VectorXd>& v, WholeBodyTerms& out);

}  // namespace legd::dynamics
