#pragma once
// Every buffer the algorithms need, sized once from a Model. Constructing a Data is not
// real-time safe (it allocates); nothing that takes a Data& allocates afterwards.
//
// Contents are valid after the algorithm that fills them (named in each comment). All
// spatial quantities are in world axes at the world origin (see spatial.hpp).

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <vector>

#include "legd/dynamics/model.hpp"
#include "legd/dynamics/spatial.hpp"

namespace legd::dynamics {

struct Data {
  explicit Data(const Model& model);

  // ---- forward_kinematics(q) ----
  std::vector<Eigen::Matrix3d> R_WB;  ///< body orientations
  std::vector<Eigen::Vector3d> p_WB;  ///< body origins [m]
  std::vector<Eigen::Matrix3d> R_WF;  ///< frame orientations (model.frames order)
  std::vector<Eigen::Vector3d> p_WF;  ///< frame origins [m]
  Matrix6Xd S;                        ///< 6 x nv: joint motion subspace, column k = twist
                                      ///< of dof k's body per unit rate of dof k
  // ---- forward_kinematics(q, v) ----
  std::vector<Vector6d> v;            ///< body twists
  std::vector<Vector6d> c;            ///< v_i x (S_i qdot_i): velocity-product acceleration
  std::vector<Vector6d> a_drift;      ///< body accelerations at zero generalized acceleration,
                                      ///< without gravity (for J-dot q-dot)
  // ---- inertias (crba, rnea, aba, energy, com) ----
  std::vector<SpatialInertia> I_W;    ///< body inertias about the world origin
  std::vector<SpatialInertia> I_C;    ///< composite (subtree) inertias (crba, com)
  // ---- rnea / nonlinear_effects / gravity_vector ----
  std::vector<Vector6d> a;            ///< body accelerations, gravity included as a_0 = -g
  std::vector<Vector6d> f;            ///< body wrenches (subtree sums after the backward pass)
  Eigen::VectorXd tau;                ///< rnea result (nv)
  Eigen::VectorXd h;                  ///< nonlinear_effects result C(q,v) v + g(q) (nv)
  Eigen::VectorXd g;                  ///< gravity_vector result (nv)
  // ---- crba ----
  Eigen::MatrixXd M;                  ///< joint-space inertia (nv x nv, full symmetric)
  // ---- factorize_mass_matrix ----
  Eigen::MatrixXd LD;                 ///< M = L' D L, L unit lower triangular stored
                                      ///< transposed: L(k, j) = LD(j, k) for j an ancestor
                                      ///< of k (other entries unused); D(k) = LD(k, k)
  // ---- aba ----
  Eigen::VectorXd ddq;                ///< aba result (nv)
  std::vector<Matrix6d> IA;           ///< articulated-body inertias
  std::vector<Vector6d> pA;           ///< articulated bias forces
  Matrix6Xd U;                        ///< IA S per dof
  Eigen::VectorXd u;                  ///< tau - S' pA per dof
  Eigen::VectorXd Dinv;               ///< 1 / (S' IA S) per revolute dof
  Eigen::LLT<Matrix6d> root_llt;      ///< factor of S' IA S of a floating root
  // ---- center_of_mass / com_jacobian ----
  Eigen::Vector3d p_WC = Eigen::Vector3d::Zero();  ///< centre of mass of the robot [m]
  Matrix3Xd J_com;                    ///< 3 x nv, world-aligned
};

}  // namespace legd::dynamics
