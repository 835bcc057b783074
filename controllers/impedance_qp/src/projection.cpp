#include "legd/impedance_qp/projection.hpp"

#include <cmath>

// The factorizations of projection.hpp, written as plain loops over contiguous 18-long
// columns: at these sizes (18 x 18, k <= 12) Eigen's general products and triangular
// solves spend most of their time packing and dispatching, not computing.

namespace legd::impedance_qp {

namespace {

/// In-place lower Cholesky (left-looking) of the leading n x n block of a; the strict
/// upper triangle is not referenced. False when a pivot is not positive (Eigen's LLT
/// criterion). inv_diag (may be null) receives 1 / L(j, j).
template <typename Mat>
bool cholesky_lower(Mat& a, int n, double* inv_diag) noexcept {
  for (int j = 0; j < n; ++j) {
    for (int k = 0; k < j; ++k) {
      const double ljk = a(j, k);
      for (int i = j; i < n; ++i) a(i, j) -= ljk * a(i, k);
    }
    const double pivot = a(j, j);
    if (pivot <= 0.0) return false;
    const double d = std::sqrt(pivot);
    a(j, j) = d;
    const double inv = 1.0 / d;
    if (inv_diag != nullptr) inv_diag[j] = inv;
    for (int i = j + 1; i < n; ++i) a(i, j) *= inv;
  }
  return true;
}

/// x <- L^-1 x for the 18 x 18 lower factor L (inv: 1 / diag).
inline void lower_solve(const Mat18& L, const double* inv, double* x) noexcept {
  for (int j = 0; j < kNv; ++j) {
    const double xj = x[j] * inv[j];
    x[j] = xj;
    const double* lj = L.data() + j * kNv;
    for (int i = j + 1; i < kNv; ++i) x[i] -= lj[i] * xj;
  }
}

/// x <- L^-T x, with Lt = L' (upper; its column j is row j of L, so that the
/// substitution is a sequence of contiguous axpys, not of serial dot products).
inline void lower_transpose_solve(const Mat18& Lt, const double* inv, double* x) noexcept {
  for (int j = kNv - 1; j >= 0; --j) {
    const double xj = x[j] * inv[j];
    x[j] = xj;
    const double* lj = Lt.data() + j * kNv;
    for (int i = 0; i < j; ++i) x[i] -= lj[i] * xj;
  }
}

/// Six partial sums (three SSE pairs): no 18-long chain of dependent adds.
inline double dot18(const double* a, const double* b) noexcept {
  double s[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  for (int i = 0; i < kNv; i += 6) {
    for (int l = 0; l < 6; ++l) s[l] += a[i + l] * b[i + l];
  }
  return ((s[0] + s[1]) + (s[2] + s[3])) + (s[4] + s[5]);
}

/// Xt <- Xt L^-T for the k x 18 Xt (its rows are k right-hand sides, each column one
/// component of all of them: every step is one k-long axpy, the k solves run side by side).
template <typename MatK>
void lower_solve_rows(const Mat18& L, const double* inv, MatK& Xt, int k) noexcept {
  for (int j = 0; j < kNv; ++j) {
    double* xj = Xt.col(j).data();
    for (int a = 0; a < k; ++a) xj[a] *= inv[j];
    const double* lj = L.data() + j * kNv;
    for (int i = j + 1; i < kNv; ++i) {
      const double lij = lj[i];
      double* xi = Xt.col(i).data();
      for (int a = 0; a < k; ++a) xi[a] -= lij * xj[a];
    }
  }
}

/// Xt <- Xt L^-1 (each row x' <- (L^-T x)').
template <typename MatK>
void lower_transpose_solve_rows(const Mat18& Lt, const double* inv, MatK& Xt, int k) noexcept {
  for (int j = kNv - 1; j >= 0; --j) {
    double* xj = Xt.col(j).data();
    for (int a = 0; a < k; ++a) xj[a] *= inv[j];
    const double* lj = Lt.data() + j * kNv;  // row j of L
    for (int i = 0; i < j; ++i) {
      const double lji = lj[i];
      double* xi = Xt.col(i).data();
      for (int a = 0; a < k; ++a) xi[a] -= lji * xj[a];
    }
  }
}

inline void axpy18(double alpha, const double* x, double* y) noexcept {
  for (int i = 0; i < kNv; ++i) y[i] += alpha * x[i];
}

/// Columns of X (18 x k) <- X Lk^-T for the k x k lower factor Lk (X Lk' = old X).
template <typename Mat18K>
void right_solve_lower_transpose(const MatKK& Lk, Mat18K& X, int k) noexcept {
  for (int a = 0; a < k; ++a) {
    double* xa = X.col(a).data();
    for (int b = 0; b < a; ++b) axpy18(-Lk(a, b), X.col(b).data(), xa);
    const double inv = 1.0 / Lk(a, a);
    for (int i = 0; i < kNv; ++i) xa[i] *= inv;
  }
}

/// x <- Lk^-1 x, x <- Lk^-T x for a k-vector.
inline void small_lower_solve(const MatKK& Lk, double* x, int k) noexcept {
  for (int j = 0; j < k; ++j) {
    x[j] /= Lk(j, j);
    for (int i = j + 1; i < k; ++i) x[i] -= Lk(i, j) * x[j];
  }
}
inline void small_lower_transpose_solve(const MatKK& Lk, double* x, int k) noexcept {
  for (int j = k - 1; j >= 0; --j) {
    double s = x[j];
    for (int i = j + 1; i < k; ++i) s -= Lk(i, j) * x[i];
    x[j] = s / Lk(j, j);
  }
}

}  // namespace

bool ProjectedDynamics::compute(const Mat18& M, const MatK18& Jc, const VecK& Jc_drift) noexcept {
  const int k = static_cast<int>(Jc.rows());
  k_ = k;
  Jc_ = Jc;
  drift_ = Jc_drift;
  M_ = M;
  have_P_ = have_Mc_ = have_S_ = have_X_ = have_G_ = false;
  L_ = M;
  if (!cholesky_lower(L_, kNv, inv_diag_L_)) return false;
  Lt_ = L_.transpose();
  Lg_.resize(k, k);
  Ld_.resize(k, k);
  Kt_.resize(kNv, k);
  V_.resize(kNv, k);
  E_.resize(kNv, k);
  F_.resize(kNv, k);
  Pjj_.setIdentity();
  Pdot_v_.setZero();
  if (k == 0) return true;

  // Jc Jc' = Lg Lg', Kt = Jc' Lg^-T: P = I - Kt Kt' (eq. 3), its joint block.
  V_ = Jc.transpose();
  for (int a = 0; a < k; ++a) {
    for (int b = 0; b <= a; ++b) Lg_(a, b) = dot18(V_.col(a).data(), V_.col(b).data());
  }
  if (!cholesky_lower(Lg_, k, nullptr)) return false;
  Kt_ = V_;
  right_solve_lower_transpose(Lg_, Kt_, k);
  for (int a = 0; a < k; ++a) {
    const double* ka = Kt_.col(a).data() + 6;
    for (int j = 0; j < kNj; ++j) {
      const double kj = ka[j];
      for (int i = 0; i < kNj; ++i) Pjj_(i, j) -= ka[i] * kj;
    }
  }
  // Pdot qdot = -Jc^+ (Jcdot qdot) = -Kt Lg^-1 drift.
  double mu[kMaxK];
  for (int a = 0; a < k; ++a) mu[a] = Jc_drift[a];
  small_lower_solve(Lg_, mu, k);
  for (int a = 0; a < k; ++a) axpy18(-mu[a], Kt_.col(a).data(), Pdot_v_.data());

  // V = L^-1 Jc', Jc M^-1 Jc' = V'V = Ld Ld', E = L^-T V Ld^-T, F = E Ld^-1.
  MatK18 Xt = Jc;
  lower_solve_rows(L_, inv_diag_L_, Xt, k);
  V_ = Xt.transpose();
  for (int a = 0; a < k; ++a) {
    for (int b = 0; b <= a; ++b) Ld_(a, b) = dot18(V_.col(a).data(), V_.col(b).data());
  }
  if (!cholesky_lower(Ld_, k, nullptr)) return false;
  E_ = V_;
  right_solve_lower_transpose(Ld_, E_, k);
  Xt = E_.transpose();
  lower_transpose_solve_rows(Lt_, inv_diag_L_, Xt, k);
  E_ = Xt.transpose();
  for (int a = k - 1; a >= 0; --a) {
    double* fa = F_.col(a).data();
    const double* ea = E_.col(a).data();
    for (int i = 0; i < kNv; ++i) fa[i] = ea[i];
    for (int b = a + 1; b < k; ++b) axpy18(-Ld_(b, a), F_.col(b).data(), fa);
    const double inv = 1.0 / Ld_(a, a);
    for (int i = 0; i < kNv; ++i) fa[i] *= inv;
  }
  return true;
}

const Mat18& ProjectedDynamics::P() const noexcept {
  if (!have_P_) {
    P_.setIdentity();
    for (int a = 0; a < k_; ++a) {
      const double* ka = Kt_.col(a).data();
      for (int j = 0; j < kNv; ++j) axpy18(-ka[j], ka, P_.col(j).data());
    }
    have_P_ = true;
  }
  return P_;
}

Vec18 ProjectedDynamics::project(const Vec18& x) const noexcept {
  Vec18 out = x;
  for (int a = 0; a < k_; ++a) {
    const double* ka = Kt_.col(a).data();
    axpy18(-dot18(ka, x.data()), ka, out.data());
  }
  return out;
}

const Mat18& ProjectedDynamics::Mc() const noexcept {
  if (!have_Mc_) {
    Mc_.noalias() = P() * M_;  // eq. (6): Mc = P M + I - P
    Mc_ -= P_;
    Mc_.diagonal().array() += 1.0;
    have_Mc_ = true;
  }
  return Mc_;
}

const Mat18& ProjectedDynamics::Mc_inv_P() const noexcept {
  if (!have_S_) {
    // M^-1 - E E'
    for (int j = 0; j < kNv; ++j) {
      double* c = Mc_inv_P_.col(j).data();
      for (int i = 0; i < kNv; ++i) c[i] = i == j ? 1.0 : 0.0;
      lower_solve(L_, inv_diag_L_, c);
      lower_transpose_solve(Lt_, inv_diag_L_, c);
    }
    for (int a = 0; a < k_; ++a) {
      const double* ea = E_.col(a).data();
      for (int j = 0; j < kNv; ++j) axpy18(-ea[j], ea, Mc_inv_P_.col(j).data());
    }
    Mc_inv_P_ = 0.5 * (Mc_inv_P_ + Mc_inv_P_.transpose()).eval();
    have_S_ = true;
  }
  return Mc_inv_P_;
}

const Mat18& ProjectedDynamics::M_Mc_inv_P() const noexcept {
  if (!have_X_) {
    X_.noalias() = M_ * Mc_inv_P();
    have_X_ = true;
  }
  return X_;
}

const MatK18& ProjectedDynamics::G() const noexcept {
  if (!have_G_) {
    // G' = Kt Lg^-1 (as F = E Ld^-1)
    Mat18K Gt(kNv, k_);
    for (int a = k_ - 1; a >= 0; --a) {
      Gt.col(a) = Kt_.col(a);
      for (int b = a + 1; b < k_; ++b) axpy18(-Lg_(b, a), Gt.col(b).data(), Gt.col(a).data());
      Gt.col(a) /= Lg_(a, a);
    }
    G_ = Gt.transpose();
    have_G_ = true;
  }
  return G_;
}

Vec18 ProjectedDynamics::solve_Mc(const Vec18& b) const noexcept {
  // Mc^-1 b = M^-1 b - F (Jc M^-1 b - Jc b)
  Vec18 x = b;
  lower_solve(L_, inv_diag_L_, x.data());
  lower_transpose_solve(Lt_, inv_diag_L_, x.data());
  const Vec18 d = x - b;
  double c[kMaxK] = {};
  for (int i = 0; i < kNv; ++i) {
    const double di = d[i];
    const double* ji = Jc_.col(i).data();
    for (int a = 0; a < k_; ++a) c[a] += ji[a] * di;
  }
  for (int a = 0; a < k_; ++a) axpy18(-c[a], F_.col(a).data(), x.data());
  return x;
}

template <int Rows>
Eigen::Matrix<double, Rows, Rows> ProjectedDynamics::task_inverse_inertia(
    const Eigen::Matrix<double, Rows, kNv>& Jx) const noexcept {
  // (L^-1 Jx')'(L^-1 Jx') - (Jx E)(Jx E)'
  Eigen::Matrix<double, kNv, Rows> Jt = Jx.transpose();
  Eigen::Matrix<double, Rows, kNv> Rt = Jx;
  lower_solve_rows(L_, inv_diag_L_, Rt, Rows);
  const Eigen::Matrix<double, kNv, Rows> R = Rt.transpose();
  double JE[Rows][kMaxK];
  for (int r = 0; r < Rows; ++r) {
    for (int a = 0; a < k_; ++a) JE[r][a] = dot18(Jt.col(r).data(), E_.col(a).data());
  }
  Eigen::Matrix<double, Rows, Rows> out;
  for (int r = 0; r < Rows; ++r) {
    for (int s = 0; s <= r; ++s) {
      double v = dot18(R.col(r).data(), R.col(s).data());
      for (int a = 0; a < k_; ++a) v -= JE[r][a] * JE[s][a];
      out(r, s) = v;
      out(s, r) = v;
    }
  }
  return out;
}

template Eigen::Matrix<double, 3, 3> ProjectedDynamics::task_inverse_inertia<3>(
    const Eigen::Matrix<double, 3, kNv>&) const noexcept;
template Eigen::Matrix<double, 6, 6> ProjectedDynamics::task_inverse_inertia<6>(
    const Eigen::Matrix<double, 6, kNv>&) const noexcept;

void ProjectedDynamics::contact_force_map(const Mat18& /*M*/, const Vec18& h, MatK12& A,
                                          VecK& rho) const noexcept {
  const int k = k_;
  A.resize(k, kNj);
  rho.resize(k);
  if (k == 0) return;
  // A = -Lambda Jc M^-1 B = -(F' B), rho = F'h - Lambda drift.
  double ld[kMaxK];
  for (int a = 0; a < k; ++a) ld[a] = drift_[a];
  small_lower_solve(Ld_, ld, k);
  small_lower_transpose_solve(Ld_, ld, k);
  for (int a = 0; a < k; ++a) {
    const double* fa = F_.col(a).data();
    for (int j = 0; j < kNj; ++j) A(a, j) = -fa[6 + j];
    rho[a] = dot18(fa, h.data()) - ld[a];
  }
}

}  // namespace legd::impedance_qp
