#pragma once
// Inverse and forward dynamics, the mass matrix and its factorisation. Real-time safe:
// no allocation, no exceptions. Equation of motion (v, vdot in the convention of model.hpp):
//     M(q) vdot + h(q, v) = tau,   h = C(q, v) v + g(q).
// For a floating base, tau's first six entries are the wrench on the base expressed in the
// base frame at its origin [force; moment] (the dual of the base twist).

#include <Eigen/Core>

#include "legd/dynamics/data.hpp"
#include "legd/dynamics/model.hpp"

namespace legd::dynamics {

/// Inverse dynamics (RNEA): tau = M(q) a + h(q, v). Result in data.tau (also returned).
/// Runs forward_kinematics(q, v) and compute_world_inertias itself.
const Eigen::VectorXd& rnea(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                            const Eigen::Ref<const Eigen::VectorXd>& v,
                            const Eigen::Ref<const Eigen::VectorXd>& a);

/// h(q, v) = rnea(q, v, 0), in data.h. Runs the kinematics itself.
const Eigen::VectorXd& nonlinear_effects(const Model& model, Data& data,
                                         const Eigen::Ref<const Eigen::VectorXd>& q,
                                         const Eigen::Ref<const Eigen::VectorXd>& v);

/// g(q) = rnea(q, 0, 0), in data.g. Runs forward_kinematics(q) and the inertias itself.
const Eigen::VectorXd& gravity_vector(const Model& model, Data& data,
                                      const Eigen::Ref<const Eigen::VectorXd>& q);

/// CRBA: data.M = M(q), both triangles (entries the tree makes zero are never written:
/// they stay zero from construction). Needs forward_kinematics(q); computes the composite
/// inertias data.I_C itself (data.I_W is not updated).
const Eigen::MatrixXd& crba(const Model& model, Data& data);

/// Convenience: forward_kinematics(q) then crba.
const Eigen::MatrixXd& mass_matrix(const Model& model, Data& data,
                                   const Eigen::Ref<const Eigen::VectorXd>& q);

/// ABA forward dynamics: vdot = M^-1 (tau - h), in data.ddq. Runs the kinematics itself.
const Eigen::VectorXd& aba(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                           const Eigen::Ref<const Eigen::VectorXd>& v,
                           const Eigen::Ref<const Eigen::VectorXd>& tau);

/// Sparse L'DL factorisation of data.M (after crba) into data.LD, touching only the
/// entries the tree makes non-zero (Featherstone, RBDA sec. 6.5). M must be SPD.
void factorize_mass_matrix(const Model& model, Data& data);

/// Solves M x = b in place (x holds b on entry), using data.LD.
void solve_mass_matrix(const Model& model, const Data& data, Eigen::Ref<Eigen::VectorXd> x);

}  // namespace legd::dynamics
