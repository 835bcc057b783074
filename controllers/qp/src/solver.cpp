// Goldfarb-Idnani dual active-set method (D. Goldfarb, A. Idnani, "A numerically stable
// dual method for solving strictly convex quadratic programs", Math. Programming 27, 1983),
// written for legd from the paper's description; docs/qp.md walks through it.
//
// Constraint codes: rows are numbered equalities [0, n_eq), inequalities
// [n_eq, n_eq + n_in), bounds [n_eq + n_in, n_eq + n_in + n); code = 2 * row + side, side 1
// for the upper side. Every constraint is handled as  sigma a'x >= sigma b  with sigma = +1
// (lower side, and equalities) or -1 (upper side).
#include "legd/qp/solver.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>

#include "kernels.hpp"

namespace legd::qp {

using detail::idx;

Solver::Solver(Dimensions capacity, Settings settings)
    : capacity_(capacity), settings_(settings) {
  if (capacity.n < 0 || capacity.n_eq < 0 || capacity.n_in < 0) {
    throw std::invalid_argument("legd::qp::Solver: negative capacity");
  }
  const Eigen::Index n = capacity.n;
  J_.setZero(n * n);
  R_.setZero(n * n);
  L_.setZero(n * n);
  x_.setZero(n);
  z_.setZero(n);
  d_.setZero(n);
  r_.setZero(n);
  u_.setZero(n);
  w_.setZero(n);
  inv_norm_in_.setZero(capacity.n_in);
  a_col_.setZero(static_cast<Eigen::Index>(capacity.n_in) * n);
  ax_.setZero(capacity.n_in);
  threshold_.assign(2 * idx(capacity.n_eq + capacity.n_in + capacity.n), 0.0);
  active_.assign(idx(capacity.n), 0);
  is_active_.assign(2 * idx(capacity.n_eq + capacity.n_in + capacity.n), 0);
  dependent_eq_.assign(idx(capacity.n_eq), 0);
  previous_.assign(idx(capacity.n), 0);
  y_eq_.setZero(capacity.n_eq);
  y_in_.setZero(capacity.n_in);
  y_bound_.setZero(n);
}

Status Solver::check_input(const Problem& p) const {
  const Eigen::Index n = p.H.rows();
  const Eigen::Index n_eq = p.A_eq.rows();
  const Eigen::Index n_in = p.A_in.rows();
  if (n == 0 || n > capacity_.n || n_eq > capacity_.n_eq || n_in > capacity_.n_in) {
    return Status::kInvalidInput;
  }
  if (p.H.cols() != n || p.g.size() != n || p.lb.size() != n || p.ub.size() != n ||
      p.b_eq.size() != n_eq || (n_eq > 0 && p.A_eq.cols() != n) || p.lb_in.size() != n_in ||
      p.ub_in.size() != n_in || (n_in > 0 && p.A_in.cols() != n)) {
    return Status::kInvalidInput;
  }
  using detail::all_finite;
  using detail::any_nan;
  if (!all_finite(p.H.data(), n * n) || !all_finite(p.g.data(), n) ||
      !all_finite(p.A_eq.data(), n_eq * n) || !all_finite(p.b_eq.data(), n_eq) ||
      !all_finite(p.A_in.data(), n_in * n) || any_nan(p.lb_in.data(), n_in) ||
      any_nan(p.ub_in.data(), n_in) || any_nan(p.lb.data(), n) || any_nan(p.ub.data(), n)) {
    return Status::kInvalidInput;
  }
  // Contradicting sides of one row need no iteration to be found out.
  for (Eigen::Index i = 0; i < n_in; ++i) {
    if (p.lb_in[i] > p.ub_in[i] || p.lb_in[i] == kInf || p.ub_in[i] == -kInf) {
      return Status::kInfeasible;
    }
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    if (p.lb[i] > p.ub[i] || p.lb[i] == kInf || p.ub[i] == -kInf) return Status::kInfeasible;
  }
  return Status::kOptimal;
}

Status Solver::solve(const Problem& problem, Start start) {
  iterations_ = 0;
  warm_added_ = 0;
  warm_fell_back_ = false;
  q_ = 0;
  Status status = check_input(problem);
  if (status != Status::kOptimal) {
    dims_ = {};
    status_ = status;
    previous_count_ = 0;
    return status;
  }
  dims_ = problem.dimensions();
  const bool warm = start == Start::kWarm && previous_count_ > 0 && previous_dims_ == dims_;
  try_interior_ = start == Start::kWarm && previous_count_ == 0;
  status = solve_once(problem, warm);
  try_interior_ = false;
  if (warm && status != Status::kOptimal && status != Status::kNotConvex) {
    // The warm active set led somewhere unexpected: repeat from scratch (docs/qp.md).
    warm_fell_back_ = true;
    status = solve_once(problem, false);
  }
  status_ = status;
  if (status == Status::kOptimal) {
    previous_count_ = q_ - q_eq_;
    for (int i = 0; i < previous_count_; ++i) previous_[idx(i)] = active_[idx(q_eq_ + i)];
    previous_dims_ = dims_;
  } else {
    previous_count_ = 0;
  }
  return status;
}

ActiveConstraint Solver::active(int i) const {
  const int code = active_[idx(i)];
  const int row = code >> 1;
  ActiveConstraint a;
  a.upper = (code & 1) != 0;
  if (row < dims_.n_eq) {
    a.kind = ConstraintKind::kEquality;
    a.index = row;
  } else if (row < dims_.n_eq + dims_.n_in) {
    a.kind = ConstraintKind::kInequality;
    a.index = row - dims_.n_eq;
  } else {
    a.kind = ConstraintKind::kBound;
    a.index = row - dims_.n_eq - dims_.n_in;
  }
  return a;
}

void Solver::write_outputs(const Problem& p) {
  const int n = dims_.n;
  y_eq_.head(dims_.n_eq).setZero();
  y_in_.head(dims_.n_in).setZero();
  y_bound_.head(n).setZero();
  for (int i = 0; i < q_; ++i) {
    const int code = active_[idx(i)];
    const int row = code >> 1;
    const double y = (code & 1) != 0 ? -u_[i] : u_[i];
    if (row < dims_.n_eq) {
      y_eq_[row] += y;
    } else if (row < dims_.n_eq + dims_.n_in) {
      y_in_[row - dims_.n_eq] += y;
    } else {
      y_bound_[row - dims_.n_eq - dims_.n_in] += y;
    }
  }
  // 1/2 x'Hx + g'x from the lower triangle of H.
  const double* h = p.H.data();
  const double* x = x_.data();
  double quad = 0.0;
  for (int j = 0; j < n; ++j) {
    const double* hj = h + j * n;
    quad += x[j] * (0.5 * hj[j] * x[j] + detail::dot(hj + j + 1, x + j + 1, n - j - 1));
  }
  objective_ = quad + detail::dot(p.g.data(), x, n);
}

}  // namespace legd::qp
