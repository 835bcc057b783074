#pragma once
// Cartesian impedance in the motion space, paper section 3.1-3.3, eq. (10)-(18), (26), (29).
//
// For a task with Jacobian Jx (m x 18, world-aligned; m = 6 for the torso [lin; ang],
// m = 3 for a swing foot) the motion-space dynamics (eq. 13-16) are
//   Lambda_c xddot + h_c = F + F_x,
//   Lambda_c = (Jx Mc^-1 P Jx')^-1                           eq. (15)
//   h_c = Lambda_c (Jx Mc^-1 (P h - Pdot qdot) - Jxdot qdot)  eq. (15)-(16)
// and the impedance law with Lambda_d = Lambda_c (eq. 18)
//   F = h_c + Lambda_c xddot_d - D_d edot - K_d e,  e = x - x_d.
// Lambda_c comes from a singularity-robust inverse (eigen-decomposition of the symmetric
// PSD matrix Jx Mc^-1 P Jx', damped: 1/s -> s / (s^2 + delta^2), delta relative to the
// largest eigenvalue), as the remark after eq. (18) asks for rank-deficient tasks.
//
// Orientation error on SO(3): e_R = log(R_WB R_WBd') as a rotation vector in world axes
// (actual minus desired, like e = x - x_d), whose rate is w_WB - w_WBd for small errors.
// Real-time safe.

#include "legd/impedance_qp/types.hpp"

namespace legd::impedance_qp {

/// Singularity-robust inverse of a symmetric positive semi-definite N x N matrix:
/// sum_i s_i / (s_i^2 + delta^2) u_i u_i', delta = relative_damping * max(s_max, tiny).
/// Exact inverse (to O(relative_damping^2)) for well-conditioned input; symmetric PSD output.
template <int N>
Eigen::Matrix<double, N, N> robust_inverse(const Eigen::Matrix<double, N, N>& A,
                                           double relative_damping) noexcept;

/// Rotation vector log(R) (axis * angle, angle in [0, pi]).
Vec3 rotation_log(const Mat3& R) noexcept;

/// Orientation error e_R = log(R_WB R_WBd') in world axes (actual minus desired).
inline Vec3 orientation_error(const Mat3& R_WB, const Mat3& R_WBd) noexcept {
  return rotation_log(R_WB * R_WBd.transpose());
}

/// Shared per-tick motion-space quantity y = Mc^-1 (P h - Pdot qdot) for h_c.
/// (Computed by the caller from ProjectedDynamics.)

/// One impedance task in motion space (eq. 15-18). Fills Lambda_c and returns F.
/// J: m x 18 task Jacobian; Jdot_v: Jxdot qdot (m); Mc_inv_P = Mc^-1 P; y = Mc^-1 (P h -
/// Pdot qdot); e, edot: x - x_d and its rate; xdd_d: desired acceleration; K, D diagonal
/// stiffness and damping.
template <int M>
Eigen::Matrix<double, M, 1> impedance_force(const Eigen::Matrix<double, M, kNv>& J,
                                            const Eigen::Matrix<double, M, 1>& Jdot_v,
                                            const Mat18& Mc_inv_P, const Vec18& y,
                                            const Eigen::Matrix<double, M, 1>& e,
                                            const Eigen::Matrix<double, M, 1>& edot,
                                            const Eigen::Matrix<double, M, 1>& xdd_d,
                                            const Eigen::Matrix<double, M, 1>& K,
                                            const Eigen::Matrix<double, M, 1>& D,
                                            double relative_damping,
                                            Eigen::Matrix<double, M, M>& Lambda_c) noexcept;

/// The same from the task's inverse inertia Jx Mc^-1 P Jx' (symmetric; e.g.
/// ProjectedDynamics::task_inverse_inertia) and its bias Jx y - Jxdot qdot: what the form
/// above computes from Mc^-1 P and y.
template <int M>
Eigen::Matrix<double, M, 1> impedance_force(const Eigen::Matrix<double, M, M>& inv_Lambda,
                                            const Eigen::Matrix<double, M, 1>& bias,
                                            const Eigen::Matrix<double, M, 1>& e,
                                            const Eigen::Matrix<double, M, 1>& edot,
                                            const Eigen::Matrix<double, M, 1>& xdd_d,
                                            const Eigen::Matrix<double, M, 1>& K,
                                            const Eigen::Matrix<double, M, 1>& D,
                                            double relative_damping,
                                            Eigen::Matrix<double, M, M>& Lambda_c) noexcept;

}  // namespace legd::impedance_qp
