#pragma once
// Projected inverse dynamics, paper section 2.2, eq. (3)-(9), and the contact forces the
// projected dynamics imply, eq. (35).
//
// With the stacked stance-foot Jacobian Jc (k x 18, world-aligned, k = 3 per stance foot):
//   G   = (Jc Jc')^-1 Jc = (Jc')^+           (k x 18; Jc^+ = G')
//   P   = I - Jc^+ Jc                         eq. (3)-(4): orthogonal projector onto N(Jc)
//   Mc  = P M + I - P                         eq. (6): constraint inertia, invertible
//   Pdot qdot = -Jc^+ (Jcdot qdot)            from Jc qddot = -Jcdot qdot: (I - P) qddot =
//                                             Jc^+ Jc qddot (eq. 5 without needing Jc qdot = 0)
// Contact forces as an affine function of the joint torques (eq. 9 and 35):
//   lambda = eta + rho,  eta = A tau,  A = -(Jc')^+ (I - P)(I - M Mc^-1 P) B,
//   rho = (Jc')^+ (I - P) [(I - M Mc^-1 P) h + M Mc^-1 Pdot qdot],
// using (Jc')^+ (I - P) = G. lambda is the force of the ground on each stance foot (world),
// the sign of eq. (1): M qddot + h = B tau + Jc' lambda.
//
// Jc is assumed to have full row rank (true for 1-4 distinct feet unless two legs are fully
// stretched at once); P is then an exact projector. Real-time safe: no allocation.
//
// How it is computed (docs/controller.md, "Timing"): not from P and an LU of Mc, but from
// the Cholesky factors M = L L', Jc Jc' = Lg Lg' and of the k x k Delassus matrix
// Jc M^-1 Jc' = Ld Ld' (Lambda = (Jc M^-1 Jc')^-1, the contact-space inertia), with
// V = L^-1 Jc', E = L^-T V Ld^-T, F = M^-1 Jc' Lambda = E Ld^-1 (18 x k each):
//   Mc^-1 P   = M^-1 - M^-1 Jc' Lambda Jc M^-1 = L^-T L^-1 - E E'    (symmetric)
//   Mc^-1 b   = M^-1 b - F (Jc M^-1 b - Jc b)                        (any b)
//   A         = -(F' B) = -Lambda Jc M^-1 B,  rho = Lambda (Jc M^-1 h - Jcdot qdot)
//   Jx Mc^-1 P Jx' = (L^-1 Jx')'(L^-1 Jx') - (Jx E)(Jx E)'
// (with Q = [N Y] orthonormal, N spanning null(Jc), Q'Mc Q = [N'MN N'MY; 0 1], so
// Mc^-1 P = N (N'MN)^-1 N', the constrained inverse inertia; and G (I - M Mc^-1 P) =
// Lambda Jc M^-1.) Everything the controller needs per tick is O(18^2 k); P (18 x 18), Mc,
// Mc^-1 P, M Mc^-1 P and G are formed only when asked for (once per compute).

#include "legd/impedance_qp/types.hpp"

namespace legd::impedance_qp {

class ProjectedDynamics {
 public:
  /// Computes the factors above, P's joint block B'P B and Pdot qdot for one tick.
  /// M: joint-space inertia (18 x 18); Jc: k x 18 stacked contact Jacobians (k may be 0);
  /// Jc_drift: Jcdot qdot (k). Returns false if Jc Jc' (or Jc M^-1 Jc') is not positive
  /// definite.
  bool compute(const Mat18& M, const MatK18& Jc, const VecK& Jc_drift) noexcept;

  int k() const noexcept { return k_; }
  const MatK18& Jc() const noexcept { return Jc_; }             ///< the stacked Jacobian
  /// P = I - Jc^+ Jc. Formed on the first call after compute (O(18^2 k)).
  const Mat18& P() const noexcept;
  /// B'P B = the joint block of P (12 x 12), formed by compute.
  const Mat12& P_joints() const noexcept { return Pjj_; }
  /// P x in O(18 k).
  Vec18 project(const Vec18& x) const noexcept;
  /// Mc = P M + I - P (eq. 6). Formed on the first call after compute.
  const Mat18& Mc() const noexcept;
  const MatK18& G() const noexcept;                             ///< (Jc')^+, k x 18 (on demand)
  const Vec18& Pdot_v() const noexcept { return Pdot_v_; }      ///< Pdot qdot
  const Mat18& Mc_inv_P() const noexcept;                       ///< Mc^-1 P (on demand)
  const Mat18& M_Mc_inv_P() const noexcept;                     ///< M Mc^-1 P (on demand)
  /// x = Mc^-1 b, O(18^2 + 18 k).
  Vec18 solve_Mc(const Vec18& b) const noexcept;
  /// Jx Mc^-1 P Jx' for a task Jacobian Jx (m x 18), O(18^2 m + 18 k m).
  template <int Rows>
  Eigen::Matrix<double, Rows, Rows> task_inverse_inertia(
      const Eigen::Matrix<double, Rows, kNv>& Jx) const noexcept;

  /// The affine map lambda = A tau + rho (eq. 35) for joint torques tau (12), given the
  /// inertia M and nonlinear terms h of the same tick (M must be compute's). A: k x 12,
  /// rho: k.
  void contact_force_map(const Mat18& M, const Vec18& h, MatK12& A, VecK& rho) const noexcept;

 private:
  using Mat18K = Eigen::Matrix<double, kNv, Eigen::Dynamic, Eigen::ColMajor, kNv, kMaxK>;
  int k_ = 0;
  Mat18 M_ = Mat18::Identity();
  Mat18 L_ = Mat18::Identity();  // M = L L' (lower)
  Mat18 Lt_ = Mat18::Identity();  // L'
  double inv_diag_L_[kNv] = {};  // 1 / L(i, i)
  Mat12 Pjj_ = Mat12::Identity();
  MatK18 Jc_;
  VecK drift_;
  Vec18 Pdot_v_ = Vec18::Zero();
  MatKK Lg_;    // Jc Jc' = Lg Lg'
  Mat18K Kt_;   // Jc' Lg^-T: P = I - Kt Kt'
  MatKK Ld_;    // Jc M^-1 Jc' = Ld Ld'
  Mat18K V_;    // L^-1 Jc'
  Mat18K E_;    // L^-T V Ld^-T
  Mat18K F_;    // M^-1 Jc' Lambda
  // Formed on demand (const accessors; the flags are reset by compute).
  mutable Mat18 P_ = Mat18::Identity();
  mutable Mat18 Mc_ = Mat18::Identity();
  mutable Mat18 Mc_inv_P_ = Mat18::Identity();
  mutable Mat18 X_ = Mat18::Identity();
  mutable MatK18 G_;
  mutable bool have_P_ = false, have_Mc_ = false, have_S_ = false, have_X_ = false, have_G_ = false;
};

}  // namespace legd::impedance_qp
