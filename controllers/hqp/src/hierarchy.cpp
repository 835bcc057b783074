#include "legd/hqp/hierarchy.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

// Every temporary below has a fixed maximum size (kMaxX and friends), so Eigen keeps it
// (and its product blocking space) on the stack: nothing allocates after reserve().

namespace legd::hqp {

namespace {

using MatEE = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxEq, kMaxEq>;
using MatXE = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxX, kMaxEq>;
using MatTT = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxTask, kMaxTask>;
using MatXT = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxX, kMaxTask>;

constexpr double kRankTolerance = 1e-10;  // eigenvalues of a Gram matrix below this x the largest: zero

/// W (n x r) with W W' = B' (B B')^+ B for B (m x n), from an eigen-decomposition of B B'
/// (m <= Max): the columns B' u_i / sqrt(s_i) of the non-zero eigenvalues. Returns r.
template <int Max, class MatB, class MatW>
int range_basis(const MatB& B, MatW& W) noexcept {
  using MatMM = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, Max, Max>;
  const Eigen::Index m = B.rows();
  MatMM G(m, m);
  G.noalias() = B * B.transpose();
  Eigen::SelfAdjointEigenSolver<MatMM> eig(G);
  const double s_max = std::max(eig.eigenvalues().maxCoeff(), 0.0);
  W.resize(B.cols(), m);
  int r = 0;
  for (Eigen::Index i = 0; i < m; ++i) {
    const double s = eig.eigenvalues()[i];
    if (!(s > kRankTolerance * s_max) || s_max <= 0.0) continue;
    W.col(r).noalias() = B.transpose() * eig.eigenvectors().col(i);
    W.col(r) /= std::sqrt(s);
    ++r;
  }
  W.conservativeResize(Eigen::NoChange, r);
  return r;
}

}  // namespace

Hierarchy::Hierarchy(double regularization) : regularization_(regularization) {
  for (auto& s : solvers_) s = std::make_unique<qp::Solver>(qp::Dimensions{kMaxX, kMaxEq, kMaxIn});
}

void Hierarchy::reserve(int n, int m_eq, int m_in) {
  if (n < 1 || n > kMaxX || m_eq < 0 || m_eq > kMaxEq || m_in < 0 || m_in > kMaxIn)
    throw std::invalid_argument("legd::hqp::Hierarchy: shape (" + std::to_string(n) + ", " + std::to_string(m_eq) +
                                ", " + std::to_string(m_in) + ") exceeds the capacity");
  Shapes& s = shapes_[static_cast<std::size_t>(n)];
  if (s.first && (s.first->A_eq.rows() != m_eq || s.first->A_in.rows() != m_in))
    throw std::invalid_argument("legd::hqp::Hierarchy: a second shape with n = " + std::to_string(n));
  if (!s.first) {
    s.first = std::make_unique<qp::Problem>(qp::Dimensions{n, m_eq, m_in});
    s.task = std::make_unique<qp::Problem>(qp::Dimensions{n, 0, m_in});
    s.first->H.setIdentity();
  }
}

qp::Problem* Hierarchy::first_problem() noexcept { return shapes_[static_cast<std::size_t>(n_)].first.get(); }
qp::Problem* Hierarchy::task_problem() noexcept { return shapes_[static_cast<std::size_t>(n_)].task.get(); }

void Hierarchy::reset_warm_start() noexcept {
  for (auto& s : solvers_) s->reset_warm_start();
}

bool Hierarchy::begin(const MatEX& E, const VecE& e, const MatIX& C, const VecI& lo, const VecI& hi) noexcept {
  const int n = static_cast<int>(E.cols());
  if (n < 1 || n > kMaxX || C.cols() != n || e.size() != E.rows() || lo.size() != C.rows() ||
      hi.size() != C.rows())
    return false;
  const qp::Problem* p = shapes_[static_cast<std::size_t>(n)].first.get();
  if (p == nullptr || p->A_eq.rows() != E.rows() || p->A_in.rows() != C.rows()) return false;
  n_ = n;
  m_eq_ = static_cast<int>(E.rows());
  m_in_ = static_cast<int>(C.rows());
  E_ = E;
  e_ = e;
  C_ = C;
  lo_ = lo;
  hi_ = hi;
  x_.setZero(n);
  Cx_.setZero(m_in_);
  N_.setIdentity(n, n);
  dropped_ = false;
  last_solved_ = false;
  for (auto& r : reports_) r = LevelReport{};
  return true;
}

qp::Status Hierarchy::solve_constraints() noexcept {
  qp::Problem& p = *first_problem();
  // minimize 1/2 |x|^2 (H = I, set by reserve; g = 0) on the constraints.
  p.A_eq = E_;
  p.b_eq = e_;
  p.A_in = C_;
  p.lb_in = lo_;
  p.ub_in = hi_;
  qp::Solver& s = *solvers_[0];
  LevelReport& rep = reports_[0];
  rep.status = s.solve(p, qp::Start::kWarm);
  rep.iterations = s.iterations();
  rep.skipped = rep.status != qp::Status::kOptimal;
  if (!rep.skipped) {
    x_ = s.x();
    Cx_.noalias() = C_ * x_;
  }
  dropped_ = rep.skipped;  // x then comes from project_constraints (least norm)
  return rep.status;
}

bool Hierarchy::project_constraints() noexcept {
  const Eigen::Index m = E_.rows();
  N_.setIdentity(n_, n_);
  if (m == 0) return true;
  // N_1 = I - E'(E E')^-1 E = I - K K' with K = E' L^-T, E E' = L L'.
  MatEE G(m, m);
  G.noalias() = E_ * E_.transpose();
  Eigen::LLT<MatEE> llt(G);
  bool ok = llt.info() == Eigen::Success;
  MatXE K(n_, m);
  if (ok) {
    MatEX LinvE = llt.matrixL().solve(E_);  // L^-1 E = K'
    K = LinvE.transpose();
    if (dropped_) {
      VecE w = llt.matrixL().solve(e_);
      x_.noalias() = K * w;  // E^+ e
    }
  } else {
    // Rank-deficient E (a leg at a singularity): N from the non-zero eigenvalues of E E'.
    const int r = range_basis<kMaxEq>(E_, K);
    if (dropped_) {
      // E^+ e = sum_i (u_i' e / s_i) E' u_i; K.col(i) = E' u_i / sqrt(s_i), so with
      // w_i = E K.col(i) = sqrt(s_i) u_i the term is (w_i' e / |w_i|^2) K.col(i).
      x_.setZero(n_);
      for (int i = 0; i < r; ++i) {
        VecE w(m);
        w.noalias() = E_ * K.col(i);
        const double s = w.squaredNorm();
        if (s > 0.0) x_ += (w.dot(e_) / s) * K.col(i);
      }
    }
  }
  N_.noalias() -= K * K.transpose();
  return ok;
}

qp::Status Hierarchy::solve_task(int level, const MatTX& A, const VecT& b) noexcept {
  LevelReport& rep = reports_[static_cast<std::size_t>(level)];
  last_solved_ = false;
  if (level < 1 || level >= kMaxLevels || A.cols() != n_ || b.size() != A.rows()) {
    rep = LevelReport{};
    rep.skipped = true;
    return rep.status;
  }
  qp::Problem& p = *task_problem();
  // Cost 1/2 |B z - r|^2 + eps/2 |z|^2, B = A N, r = b - A x.
  B_.resize(A.rows(), n_);
  B_.noalias() = A * N_;
  VecT r = b;
  r.noalias() -= A * x_;
  MatX H(n_, n_);
  H.noalias() = B_.transpose() * B_;
  double d_max = 1e-12;
  for (int i = 0; i < n_; ++i) d_max = std::max(d_max, H(i, i));
  const double eps = regularization_ * d_max;
  for (int i = 0; i < n_; ++i) H(i, i) += eps;
  p.H = H;
  VecX g(n_);
  g.noalias() = -(B_.transpose() * r);
  p.g = g;
  // The constraints on x + N z: lo - C x <= (C N) z <= hi - C x.
  if (!dropped_) {
    MatIX D(m_in_, n_);
    D.noalias() = C_ * N_;
    p.A_in = D;
    p.lb_in = lo_ - Cx_;
    p.ub_in = hi_ - Cx_;
  } else {
    p.A_in.setZero();
    p.lb_in.setConstant(-qp::kInf);
    p.ub_in.setConstant(qp::kInf);
  }
  qp::Solver& s = *solvers_[static_cast<std::size_t>(level)];
  rep.status = s.solve(p, qp::Start::kWarm);
  rep.iterations = s.iterations();
  rep.skipped = rep.status != qp::Status::kOptimal;
  if (!rep.skipped) {
    VecX dx(n_);
    dx.noalias() = N_ * s.x();
    x_ += dx;
    if (!dropped_) Cx_.noalias() += C_ * dx;
    last_solved_ = true;
  }
  VecT res = b;
  res.noalias() -= A * x_;
  rep.residual = 0.5 * res.squaredNorm();
  return rep.status;
}

void Hierarchy::project_task() noexcept {
  if (!last_solved_) return;
  MatXT W;
  range_basis<kMaxTask>(B_, W);
  N_.noalias() -= W * W.transpose();
  last_solved_ = false;
}

}  // namespace legd::hqp
