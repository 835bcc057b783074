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

#include "legd/impedance_qp/types.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>

namespace legd::impedance_qp {

class ProjectedDynamics {
 public:
  /// Computes P, Mc (and its LU), G, Pdot qdot and M Mc^-1 P for one tick.
  /// M: joint-space inertia (18 x 18); Jc: k x 18 stacked contact Jacobians (k may be 0);
  /// Jc_drift: Jcdot qdot (k). Returns false if Jc Jc' is not positive definite.
  bool compute(const Mat18& M, const MatK18& Jc, const VecK& Jc_drift) noexcept;

  int k() const noexcept { return static_cast<int>(G_.rows()); }
  const MatK18& Jc() const noexcept { return Jc_; }             ///< the stacked Jacobian
  const Mat18& P() const noexcept { return P_; }
  const Mat18& Mc() const noexcept { return Mc_; }
  const MatK18& G() const noexcept { return G_; }             ///< (Jc')^+, k x 18
  const Vec18& Pdot_v() const noexcept { return Pdot_v_; }    ///< Pdot qdot
  const Mat18& Mc_inv_P() const noexcept { return Mc_inv_P_; }  ///< Mc^-1 P
  const Mat18& M_Mc_inv_P() const noexcept { return X_; }     ///< M Mc^-1 P
  /// x = Mc^-1 b.
  Vec18 solve_Mc(const Vec18& b) const noexcept { return lu_.solve(b); }

  /// The affine map lambda = A tau + rho (eq. 35) for joint torques tau (12), given the
  /// inertia M and nonlinear terms h of the same tick. A: k x 12, rho: k.
  void contact_force_map(const Mat18& M, const Vec18& h, MatK12& A, VecK& rho) const noexcept;

 private:
  Mat18 P_ = Mat18::Identity();
  Mat18 Mc_ = Mat18::Identity();
  Mat18 Mc_inv_P_ = Mat18::Identity();
  Mat18 X_ = Mat18::Identity();
  MatK18 G_;
  MatK18 Jc_;
  Vec18 Pdot_v_ = Vec18::Zero();
  MatKK JJt_;
  Eigen::LLT<MatKK> llt_{kMaxK};
  Eigen::PartialPivLU<Mat18> lu_{kNv};
};

}  // namespace legd::impedance_qp
