#pragma once
// Centre of mass, its Jacobian, and energies. Real-time safe.

#include <Eigen/Core>

#include "legd/dynamics/data.hpp"
#include "legd/dynamics/model.hpp"

namespace legd::dynamics {

/// Centre of mass p_WC [m] (also in data.p_WC). Runs forward_kinematics(q).
const Eigen::Vector3d& center_of_mass(const Model& model, Data& data,
                                      const Eigen::Ref<const Eigen::VectorXd>& q);

/// data.p_WC and the 3 x nv world-aligned COM Jacobian data.J_com (d/dt p_WC = J_com v).
/// Runs forward_kinematics(q).
const Matrix3Xd& com_jacobian(const Model& model, Data& data,
                              const Eigen::Ref<const Eigen::VectorXd>& q);

/// Kinetic energy 1/2 v' M(q) v [J]. Runs forward_kinematics(q, v).
double kinetic_energy(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                      const Eigen::Ref<const Eigen::VectorXd>& v);

/// Potential energy -sum_i m_i g . p_WCi [J] (zero with all mass at the world origin), so
/// that its gradient along any motion is g(q)' v. Runs forward_kinematics(q).
double potential_energy(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q);

}  // namespace legd::dynamics
