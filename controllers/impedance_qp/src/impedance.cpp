#include "legd/impedance_qp/impedance.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace legd::impedance_qp {

template <int N>
Eigen::Matrix<double, N, N> robust_inverse(const Eigen::Matrix<double, N, N>& A,
                                           double relative_damping) noexcept {
  using MatN = Eigen::Matrix<double, N, N>;
  using VecN = Eigen::Matrix<double, N, 1>;
  // Fast path, the same matrix to rounding: for a symmetric positive definite A,
  // sum_i s_i / (s_i^2 + delta^2) u_i u_i' = (A^2 + delta^2 1)^-1 A (A and A^2 + delta^2 1
  // share their eigenvectors; no eigenvalue is clamped), one Cholesky solve, given s_max
  // for delta. s_max by power iteration: its Rayleigh quotient converges as (s_2/s_1)^2k
  // and has to settle to 1e-15 within 24 steps. The clamp (and so the eigenvectors) is
  // needed only for a nearly singular A (a stretched swing leg): the fast path is taken
  // when A's Cholesky pivots are all above 1e-3 s_max, and the eigen-decomposition below
  // otherwise.
  {
    int start = 0;
    A.diagonal().maxCoeff(&start);
    VecN x = A.col(start);
    double rho = 0.0;
    bool converged = false;
    for (int it = 0; it < 24 && !converged; ++it) {
      const double nx = x.norm();
      if (!(nx > 0.0)) break;
      x /= nx;
      const VecN y = A * x;
      const double r = x.dot(y);
      converged = it > 0 && std::abs(r - rho) <= 1e-15 * std::abs(r);
      rho = r;
      x = y;
    }
    const Eigen::LLT<MatN> pd(A);
    bool ok = converged && rho > 0.0 && pd.info() == Eigen::Success;
    if (ok) {
      const double min_pivot2 = pd.matrixLLT().diagonal().cwiseAbs2().minCoeff();
      ok = min_pivot2 > 1e-3 * rho;
    }
    if (ok) {
      const double delta = relative_damping * rho;
      MatN B = A * A;
      B.diagonal().array() += delta * delta;
      const Eigen::LLT<MatN> llt(B);
      if (llt.info() == Eigen::Success) {
        const MatN out = llt.solve(A);
        return 0.5 * (out + out.transpose());
      }
    }
  }
  Eigen::SelfAdjointEigenSolver<MatN> eig(A);
  const auto& s = eig.eigenvalues();
  const double s_max = std::max(s.cwiseAbs().maxCoeff(), 1e-300);
  const double delta = relative_damping * s_max;
  Eigen::Matrix<double, N, 1> inv;
  for (int i = 0; i < N; ++i) {
    const double si = std::max(s[i], 0.0);  // PSD: round-off negatives count as zero
    inv[i] = si / (si * si + delta * delta);
  }
  const MatN& U = eig.eigenvectors();
  MatN out = U * inv.asDiagonal() * U.transpose();
  return 0.5 * (out + out.transpose());
}

Vec3 rotation_log(const Mat3& R) noexcept {
  const double c = std::clamp(0.5 * (R.trace() - 1.0), -1.0, 1.0);
  const double angle = std::acos(c);
  const Vec3 w(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));  // 2 sin(a) axis
  if (angle < 1e-6) return 0.5 * w;                                       // small angle
  if (angle < 3.14159265358979 - 1e-4) return angle / (2.0 * std::sin(angle)) * w;
  // Near pi: axis from the symmetric part, R + R' = 2 cos(a) 1 + 2 (1 - cos(a)) u u'.
  const Mat3 S = 0.5 * (R + R.transpose()) - c * Mat3::Identity();
  int i = 0;
  S.diagonal().maxCoeff(&i);
  Vec3 u = S.col(i) / std::sqrt(std::max(S(i, i), 1e-300));
  if (u.dot(w) < 0.0) u = -u;
  return angle * u.normalized();
}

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
                                            Eigen::Matrix<double, M, M>& Lambda_c) noexcept {
  using MatM = Eigen::Matrix<double, M, M>;
  const Eigen::Matrix<double, M, kNv> JMP = J * Mc_inv_P;
  const MatM inv_Lambda = JMP * J.transpose();                // Jx Mc^-1 P Jx'
  return impedance_force<M>(MatM(0.5 * (inv_Lambda + inv_Lambda.transpose())),
                            Eigen::Matrix<double, M, 1>(J * y - Jdot_v), e, edot, xdd_d, K, D,
                            relative_damping, Lambda_c);
}

template <int M>
Eigen::Matrix<double, M, 1> impedance_force(const Eigen::Matrix<double, M, M>& inv_Lambda,
                                            const Eigen::Matrix<double, M, 1>& bias,
                                            const Eigen::Matrix<double, M, 1>& e,
                                            const Eigen::Matrix<double, M, 1>& edot,
                                            const Eigen::Matrix<double, M, 1>& xdd_d,
                                            const Eigen::Matrix<double, M, 1>& K,
                                            const Eigen::Matrix<double, M, 1>& D,
                                            double relative_damping,
                                            Eigen::Matrix<double, M, M>& Lambda_c) noexcept {
  using VecM = Eigen::Matrix<double, M, 1>;
  Lambda_c = robust_inverse<M>(inv_Lambda, relative_damping);
  const VecM hc = Lambda_c * bias;                            // eq. (15)-(16)
  VecM F = hc + Lambda_c * xdd_d;                             // eq. (18)
  F -= D.cwiseProduct(edot) + K.cwiseProduct(e);
  return F;
}

template Eigen::Matrix<double, 3, 3> robust_inverse<3>(const Eigen::Matrix<double, 3, 3>&, double) noexcept;
template Eigen::Matrix<double, 6, 6> robust_inverse<6>(const Eigen::Matrix<double, 6, 6>&, double) noexcept;
template Eigen::Matrix<double, 3, 1> impedance_force<3>(
    const Eigen::Matrix<double, 3, kNv>&, const Eigen::Matrix<double, 3, 1>&, const Mat18&,
    const Vec18&, const Eigen::Matrix<double, 3, 1>&, const Eigen::Matrix<double, 3, 1>&,
    const Eigen::Matrix<double, 3, 1>&, const Eigen::Matrix<double, 3, 1>&,
    const Eigen::Matrix<double, 3, 1>&, double, Eigen::Matrix<double, 3, 3>&) noexcept;
template Eigen::Matrix<double, 6, 1> impedance_force<6>(
    const Eigen::Matrix<double, 6, kNv>&, const Eigen::Matrix<double, 6, 1>&, const Mat18&,
    const Vec18&, const Eigen::Matrix<double, 6, 1>&, const Eigen::Matrix<double, 6, 1>&,
    const Eigen::Matrix<double, 6, 1>&, const Eigen::Matrix<double, 6, 1>&,
    const Eigen::Matrix<double, 6, 1>&, double, Eigen::Matrix<double, 6, 6>&) noexcept;

template Eigen::Matrix<double, 3, 1> impedance_force<3>(
    const Eigen::Matrix<double, 3, 3>&, const Eigen::Matrix<double, 3, 1>&,
    const Eigen::Matrix<double, 3, 1>&, const Eigen::Matrix<double, 3, 1>&,
    const Eigen::Matrix<double, 3, 1>&, const Eigen::Matrix<double, 3, 1>&,
    const Eigen::Matrix<double, 3, 1>&, double, Eigen::Matrix<double, 3, 3>&) noexcept;
template Eigen::Matrix<double, 6, 1> impedance_force<6>(
    const Eigen::Matrix<double, 6, 6>&, const Eigen::Matrix<double, 6, 1>&,
    const Eigen::Matrix<double, 6, 1>&, const Eigen::Matrix<double, 6, 1>&,
    const Eigen::Matrix<double, 6, 1>&, const Eigen::Matrix<double, 6, 1>&,
    const Eigen::Matrix<double, 6, 1>&, double, Eigen::Matrix<double, 6, 6>&) noexcept;

}  // namespace legd::impedance_qp
