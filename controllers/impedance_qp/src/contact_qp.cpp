#include "legd/impedance_qp/contact_qp.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <algorithm>
#include <bit>
#include <cmath>

namespace legd::impedance_qp {

void tangent_basis(const Vec3& n, Vec3& t1, Vec3& t2) noexcept {
  const Vec3 seed = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  t1 = (seed - seed.dot(n) * n).normalized();
  t2 = n.cross(t1);
}

void friction_rows(double mu_edge, const Vec3& n, const Vec3& t1, const Vec3& t2, double f_min,
                   Eigen::Matrix<double, 5, 3>& C, Eigen::Matrix<double, 5, 1>& lower, double reserve) noexcept {
  C.row(0) = n.transpose();                         // eq. (30): n . lambda >= f_min
  C.row(1) = (mu_edge * n - t1).transpose();        // eq. (31) linearised: 4 edges
  C.row(2) = (mu_edge * n + t1).transpose();
  C.row(3) = (mu_edge * n - t2).transpose();
  C.row(4) = (mu_edge * n + t2).transpose();
  const double r = mu_edge * reserve;  // mu (n . lambda - reserve) -+ t . lambda >= 0
  lower << f_min, r, r, r, r;
}

ContactQp::ContactQp(const ContactQpSettings& settings)
    : settings_(settings),
      problem_({kNj, 0, kFeet * kRowsPerFoot}),
      solver_({kNj, 0, kFeet * kRowsPerFoot}) {
  result_.lambda.resize(0);
  for (Vec3& d : offsets_) d.setZero();  // (Eigen leaves a default-constructed vector unset)
}

Vec12 motion_to_joint_torque(const Mat18& P, const Vec18& x, double tolerance) noexcept {
  // (P B)^+ = (B'P B)^+ (P B)', and (P B)' x = (P x) restricted to the joints.
  const Mat12 Pjj = P.bottomRightCorner<kNj, kNj>();
  Eigen::SelfAdjointEigenSolver<Mat12> eig(0.5 * (Pjj + Pjj.transpose()));
  Vec12 inv;
  for (int i = 0; i < kNj; ++i) {
    const double s = eig.eigenvalues()[i];
    inv[i] = s > tolerance ? 1.0 / s : 0.0;
  }
  const Vec12 Ptx = (P * x).tail<kNj>();
  return eig.eigenvectors() * (inv.asDiagonal() * (eig.eigenvectors().transpose() * Ptx));
}

namespace {

/// Solves H x = b for a symmetric positive definite 12 x 12 H (lower triangle read) by a
/// Cholesky factorization, written out (Eigen's LLT at this size is dominated by
/// dispatch). False if a pivot is not positive.
bool cholesky_solve12(const Mat12& H, const Vec12& b, Vec12& x) noexcept {
  Mat12 L = H;
  double inv[kNj];
  for (int j = 0; j < kNj; ++j) {
    for (int k = 0; k < j; ++k) {
      const double ljk = L(j, k);
      for (int i = j; i < kNj; ++i) L(i, j) -= ljk * L(i, k);
    }
    const double pivot = L(j, j);
    if (pivot <= 0.0) return false;
    const double d = std::sqrt(pivot);
    L(j, j) = d;
    inv[j] = 1.0 / d;
    for (int i = j + 1; i < kNj; ++i) L(i, j) *= inv[j];
  }
  x = b;
  for (int j = 0; j < kNj; ++j) {
    x[j] *= inv[j];
    for (int i = j + 1; i < kNj; ++i) x[i] -= L(i, j) * x[j];
  }
  for (int j = kNj - 1; j >= 0; --j) {
    double t = x[j];
    for (int i = j + 1; i < kNj; ++i) t -= L(i, j) * x[i];
    x[j] = t * inv[j];
  }
  return true;
}

/// The orthogonal projector N onto null(P B) = {Jc_j' mu : Jc_b' mu = 0} for K = 9 or 12
/// stacked rows: an orthonormal basis V of null(Jc_b') from a QR of the K x 6 base block,
/// Z = Jc_j' V, N = Z (Z'Z)^-1 Z'. Fixed sizes throughout. False if Z'Z is not positive
/// definite (a leg at a singularity); the caller then takes the general route.
template <int K>
bool internal_force_projector(const MatK18& Jc, Mat12& N) noexcept {
  constexpr int D = K - 6;
  const Eigen::Matrix<double, K, 6> Jb = Jc.template leftCols<6>();
  const Eigen::HouseholderQR<Eigen::Matrix<double, K, 6>> qr(Jb);
  Eigen::Matrix<double, K, D> V = Eigen::Matrix<double, K, D>::Zero();
  V.template bottomRows<D>().setIdentity();
  V.applyOnTheLeft(qr.householderQ());  // the last D columns of Q
  const Eigen::Matrix<double, kNj, K> JjT = Jc.template rightCols<kNj>().transpose();
  Eigen::Matrix<double, kNj, D> Z = JjT.lazyProduct(V);
  // Z <- Z Lz^-T with Z'Z = Lz Lz' (column by column), then N = Z Z'.
  double lz[D][D];
  for (int a = 0; a < D; ++a) {
    for (int b = 0; b <= a; ++b) {
      double v = Z.col(a).dot(Z.col(b));
      for (int c = 0; c < b; ++c) v -= lz[a][c] * lz[b][c];
      if (a == b) {
        if (!(v > 0.0)) return false;
        lz[a][a] = std::sqrt(v);
      } else {
        lz[a][b] = v / lz[b][b];
      }
    }
  }
  for (int a = 0; a < D; ++a) {
    for (int b = 0; b < a; ++b) Z.col(a) -= lz[a][b] * Z.col(b);
    Z.col(a) /= lz[a][a];
  }
  N.noalias() = Z.lazyProduct(Z.transpose());
  return true;
}

}  // namespace

const ContactQpResult& ContactQp::solve(const ProjectedDynamics& pd, const Mat18& M,
                                        const Vec18& h, StanceMask stance, const Vec18& tau_m,
                                        const MatK18& Js) noexcept {
  pd.contact_force_map(M, h, A_, rho_);

  // Cost: eq. (37) or, with swing Jacobians, eq. (38).
  Vec12 tau_s = Vec12::Zero();
  Vec18 target = tau_m;  // the part of tau_m the QP tracks
  Mat18 W = Mat18::Identity();
  const bool null_space = Js.rows() > 0;
  if (null_space) {
    const Mat18& P = pd.P();
    MatKK JJt(Js.rows(), Js.rows());
    JJt.noalias() = Js * Js.transpose();
    Eigen::LLT<MatKK> llt(JJt);
    MatK18 Jpinv_t(Js.rows(), kNv);
    Jpinv_t = llt.solve(Js);                      // (Js')^+
    W.noalias() -= Js.transpose() * Jpinv_t;      // N_s = I - Js^+ Js
    const Vec18 swing_part = tau_m - W * tau_m;   // (I - N_s) tau_m
    tau_s = motion_to_joint_torque(P, swing_part);  // eq. (39) via eq. (24)
    target = W * tau_m;
  }
  // 1/2 |W (P B tau - tau_m)|^2 with W a symmetric projector: H = B'P W P B, g = -B'P W tau_m.
  // (Without the null-space variant W = 1: H = B'P B, the projection's joint block.)
  const Mat12 PWPjj = null_space ? Mat12(Mat18(pd.P() * W * pd.P()).bottomRightCorner<kNj, kNj>())
                                 : pd.P_joints();
  const Vec18 PWt = pd.project(target);
  Mat12 H = PWPjj;
  H.diagonal().array() += settings_.regularization;
  Vec12 g = -PWt.tail<kNj>();
  // (epsilon regularises tau* only: tau_s is the swing command and is not traded off.)

  const Vec3 n = settings_.normal.normalized();
  Vec3 t1, t2;
  tangent_basis(n, t1, t2);

  // Internal forces: least tangential force within the null space of the tracking term.
  const int n_stance = static_cast<int>(A_.rows()) / 3;
  if (settings_.tangential_weight > 0.0 && n_stance > 0) {
    Mat12 N = Mat12::Zero();
    Vec12 tau_r = Vec12::Zero();  // the tracking solution's range part
    const int k = static_cast<int>(A_.rows());
    bool have_N = false;
    if (!null_space && (k == 9 || k == 12)) {
      have_N = k == 12 ? internal_force_projector<12>(pd.Jc(), N) : internal_force_projector<9>(pd.Jc(), N);
    }
    if (have_N) {
      // Range part of the regularised unconstrained minimiser (before this term).
      Vec12 tau_eps;
      cholesky_solve12(H, Vec12(-g), tau_eps);
      tau_r = tau_eps - N * tau_eps;
    } else if (!null_space && k > 6) {
      // null(P B) = {Jc_j' mu : Jc_b' mu = 0}: a QR of the k x 6 base block gives
      // null(Jc_b'), a QR of Jc_j' times it an orthonormal basis (cheaper than an
      // eigen-decomposition of B'P B).
      const MatK18& Jc = pd.Jc();
      using MatK6 = Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::ColMajor, kMaxK, 6>;
      using Mat12K = Eigen::Matrix<double, kNj, Eigen::Dynamic, Eigen::ColMajor, kNj, kMaxK>;
      const MatK6 Jb = Jc.leftCols<6>();
      Eigen::HouseholderQR<MatK6> qr_b(Jb);
      MatKK Q = MatKK::Identity(k, k);
      Q.applyOnTheLeft(qr_b.householderQ());
      const Mat12K Z = Jc.rightCols<kNj>().transpose() * Q.rightCols(k - 6);
      Eigen::HouseholderQR<Mat12K> qr_z(Z);
      Mat12 Qz = Mat12::Identity();
      Qz.applyOnTheLeft(qr_z.householderQ());
      N.noalias() = Qz.leftCols(k - 6) * Qz.leftCols(k - 6).transpose();
      // Range part of the regularised unconstrained minimiser (before this term).
      Eigen::LLT<Mat12> llt(H);
      const Vec12 tau_eps = llt.solve(Vec12(-g));
      tau_r = tau_eps - N * tau_eps;
    } else {
      const Mat12 Pjj = PWPjj;
      Eigen::SelfAdjointEigenSolver<Mat12> eig(Pjj);
      const double tol = 1e-8 * std::max(1.0, eig.eigenvalues().maxCoeff());
      const Vec12 b = PWt.tail<kNj>();
      for (int i = 0; i < kNj; ++i) {
        const auto vi = eig.eigenvectors().col(i);
        const double si = eig.eigenvalues()[i];
        if (si <= tol) N.noalias() += vi * vi.transpose();
        else tau_r += (vi.dot(b) / si) * vi;
      }
    }
    Eigen::Matrix<double, 2 * kFeet, kNj> TAN = Eigen::Matrix<double, 2 * kFeet, kNj>::Zero();
    Eigen::Matrix<double, 2 * kFeet, 1> c = Eigen::Matrix<double, 2 * kFeet, 1>::Zero();
    Eigen::Matrix<double, 2, 3> T;
    T.row(0) = t1.transpose();
    T.row(1) = t2.transpose();
    const Vec12 tau_rs = tau_r + tau_s;
    int foot_of[kFeet] = {0, 0, 0, 0};  // stance slot -> foot
    for (int f = 0, j = 0; f < kFeet; ++f)
      if (in_stance(stance, f) && j < kFeet) foot_of[j++] = f;
    for (int i = 0; i < n_stance; ++i) {
      const Eigen::Matrix<double, 2, kNj> TA = T.lazyProduct(A_.middleRows<3>(3 * i));
      TAN.middleRows<2>(2 * i).noalias() = TA.lazyProduct(N);
      c.segment<2>(2 * i) = TA * tau_rs + T * rho_.segment<3>(3 * i);
      if (settings_.hold_stiffness > 0.0 && i < kFeet) {
        // Target +k d_t: c is the tangential force at the null-space origin less the target.
        Eigen::Vector2d d = T * offsets_[static_cast<std::size_t>(foot_of[i])];
        if (!(d.allFinite())) d.setZero();
        if (d.norm() > kHoldRange) d *= kHoldRange / d.norm();
        c.segment<2>(2 * i) -= settings_.hold_stiffness * d;
      }
    }
    const double w = settings_.tangential_weight;
    H.noalias() += w * TAN.transpose().lazyProduct(TAN);
    g.noalias() += w * (TAN.transpose() * c);
    // Unloading: (n . lambda_f)^2 of the feet whose load factor is below 1, in the same
    // null space (it moves internal forces only).
    if (settings_.unload_weight > 0.0) {
      int slot = 0;
      for (int f = 0; f < kFeet; ++f) {
        if (!in_stance(stance, f)) continue;
        const double u = 1.0 - std::clamp(loads_[static_cast<std::size_t>(f)], 0.0, 1.0);
        if (u > 0.0) {
          const Eigen::Matrix<double, 1, kNj> nA = n.transpose().lazyProduct(A_.middleRows<3>(3 * slot));
          const Eigen::Matrix<double, 1, kNj> nAN = nA.lazyProduct(N);
          const double cn = nA.dot(tau_rs) + n.dot(rho_.segment<3>(3 * slot));
          const double wn = settings_.unload_weight * u * u;
          H.noalias() += wn * nAN.transpose() * nAN;
          g.noalias() += (wn * cn) * nAN.transpose();
        }
        ++slot;
      }
    }
  }
  problem_.H = H;
  problem_.g = g;

  // Friction pyramid and unilateral rows on the final tau = tau* + tau_s.
  const double mu_edge = settings_.inscribed_pyramid ? settings_.mu / std::sqrt(2.0) : settings_.mu;
  Eigen::Matrix<double, 5, 3> C;
  Eigen::Matrix<double, 5, 1> lower;
  friction_rows(mu_edge, n, t1, t2, settings_.min_normal_force, C, lower, settings_.friction_reserve);
  int slot = 0;
  for (int f = 0; f < kFeet; ++f) {
    const int r0 = kRowsPerFoot * f;
    if (!in_stance(stance, f)) {
      problem_.A_in.middleRows(r0, kRowsPerFoot).setZero();
      problem_.lb_in.segment<kRowsPerFoot>(r0).setConstant(-qp::kInf);
      problem_.ub_in.segment<kRowsPerFoot>(r0).setConstant(qp::kInf);
      continue;
    }
    const auto Af = A_.middleRows<3>(3 * slot);
    const Vec3 lambda0 = rho_.segment<3>(3 * slot) + Af * tau_s;
    problem_.A_in.middleRows<kRowsPerFoot>(r0).noalias() = C.lazyProduct(Af);
    problem_.lb_in.segment<kRowsPerFoot>(r0) = lower - C * lambda0;
    problem_.ub_in.segment<kRowsPerFoot>(r0).setConstant(qp::kInf);
    ++slot;
  }
  problem_.lb = -settings_.torque_limit - tau_s;
  problem_.ub = settings_.torque_limit - tau_s;

  if (stance != last_stance_) solver_.reset_warm_start();
  last_stance_ = stance;
  ContactQpResult& r = result_;
  r.status = solver_.solve(problem_, qp::Start::kWarm);
  r.iterations = solver_.iterations();
  r.active_bits = 0;
  r.active_count = 0;
  r.fallback = r.status != qp::Status::kOptimal;
  r.relaxation = 0;
  Vec12 tau_star;
  if (!r.fallback) {
    tau_star = solver_.x();
    for (int i = 0; i < solver_.num_active(); ++i) {
      const qp::ActiveConstraint a = solver_.active(i);
      const int bit = a.kind == qp::ConstraintKind::kBound ? 20 + a.index : a.index;
      if (bit >= 0 && bit < 64) r.active_bits |= std::uint64_t{1} << bit;
    }
    r.active_count = std::popcount(r.active_bits);
  } else {
    // Fall back through ever looser problems, each convex and the last always feasible:
    // (1) no friction rows and unilateral n . lambda >= 0 instead of >= f_min (a foot that
    // has just landed or is about to lift, where the full set can be inconsistent); (2) the
    // torque bounds alone; (3) the pre-QP controller (unconstrained minimiser, clamped).
    const Eigen::Matrix<double, kRowsPerFoot * kFeet, 1> lb_full = problem_.lb_in;
    r.relaxation = 3;
    for (int level = 1; level <= 2 && r.relaxation == 3; ++level) {
      for (int f = 0; f < kFeet; ++f) {
        if (!in_stance(stance, f)) continue;
        const int r0 = kRowsPerFoot * f;
        problem_.lb_in[r0] = level == 1 ? lb_full[r0] - settings_.min_normal_force : -qp::kInf;
        problem_.lb_in.segment<kRowsPerFoot - 1>(r0 + 1).setConstant(-qp::kInf);
      }
      solver_.reset_warm_start();
      if (solver_.solve(problem_, qp::Start::kCold) == qp::Status::kOptimal) {
        tau_star = solver_.x();
        r.relaxation = level;
      }
    }
    problem_.lb_in = lb_full;
    solver_.reset_warm_start();
    if (r.relaxation == 3) {
      Eigen::LLT<Mat12> llt(H);
      tau_star = llt.solve(Vec12(-g));
      tau_star = tau_star.cwiseMax(problem_.lb).cwiseMin(problem_.ub);
    }
  }
  r.tau = tau_star + tau_s;
  r.lambda.resize(A_.rows());
  r.lambda.noalias() = A_ * r.tau;
  r.lambda += rho_;
  Vec18 Btau = Vec18::Zero();
  Btau.tail<kNj>() = r.tau;
  const Vec18 residual = null_space ? Vec18(W * (pd.P() * Btau - tau_m)) : Vec18(pd.project(Btau) - tau_m);
  r.cost = 0.5 * residual.squaredNorm();
  return r;
}

}  // namespace legd::impedance_qp
