#include "legd/impedance_qp/projection.hpp"

namespace legd::impedance_qp {

bool ProjectedDynamics::compute(const Mat18& M, const MatK18& Jc, const VecK& Jc_drift) noexcept {
  const auto k = Jc.rows();
  Jc_ = Jc;
  G_.resize(k, kNv);
  if (k == 0) {
    P_.setIdentity();
    Pdot_v_.setZero();
  } else {
    JJt_.resize(k, k);
    JJt_.noalias() = Jc * Jc.transpose();
    llt_.compute(JJt_);
    if (llt_.info() != Eigen::Success) return false;
    G_ = llt_.solve(Jc);                           // (Jc Jc')^-1 Jc = (Jc')^+
    P_.setIdentity();
    P_.noalias() -= Jc.transpose() * G_;           // eq. (3): P = I - Jc^+ Jc
    Pdot_v_.noalias() = -G_.transpose() * Jc_drift;  // Pdot qdot = -Jc^+ Jcdot qdot
  }
  Mc_.noalias() = P_ * M;                          // eq. (6): Mc = P M + I - P
  Mc_ -= P_;
  Mc_.diagonal().array() += 1.0;
  lu_.compute(Mc_);
  Mc_inv_P_ = lu_.solve(P_);
  X_.noalias() = M * Mc_inv_P_;
  return true;
}

void ProjectedDynamics::contact_force_map(const Mat18& M, const Vec18& h, MatK12& A,
                                          VecK& rho) const noexcept {
  const auto k = G_.rows();
  A.resize(k, kNj);
  rho.resize(k);
  if (k == 0) return;
  // (I - X) with X = M Mc^-1 P; G (I - X) is k x 18.
  MatK18 GImX(k, kNv);
  GImX = G_;
  GImX.noalias() -= G_ * X_;
  A = -GImX.rightCols<kNj>();                      // eq. (35): eta = A tau
  const Vec18 McinvPdv = lu_.solve(Pdot_v_);
  Vec18 w = M * McinvPdv;
  rho.noalias() = GImX * h;                        // eq. (35): rho
  rho.noalias() += G_ * w;
}

}  // namespace legd::impedance_qp
