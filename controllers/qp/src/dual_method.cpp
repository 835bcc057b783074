// The Goldfarb-Idnani iteration (docs/qp.md, "Algorithm"): start (cold or warm) from an
// S-pair, add the most violated constraint by primal/dual steps, drop constraints whose
// multiplier reaches zero, stop when nothing is violated or the dual is unbounded.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>

#include "kernels.hpp"
#include "legd/qp/solver.hpp"

namespace legd::qp {

using detail::idx;

// Called with r = R^-1 J1' n+ for constraint `code`, whose normal n+ = N_A r lies in the
// span of the active normals with r_j <= 0 on every active inequality. For any feasible x
//   n+'x - b+ = sum_j r_j (n_j'x - b_j) + gamma <= gamma,   gamma = sum_j r_j b_j - b+,
// so gamma < 0 proves infeasibility. gamma is evaluated from the data, not from x (whose
// active slacks carry the rounding of an ill-conditioned H), and it has to clear the
// primal tolerance plus its own rounding error.
bool Solver::infeasibility_is_proved(const Problem& p, int code) const {
  const double xnorm = x_.head(dims_.n).norm();
  const double* r = r_.data();
  const double b_plus = constraint_rhs(p, code);
  double gamma = -b_plus;
  double scale = std::abs(b_plus) + xnorm / inverse_normal_norm(p, code);
  for (int j = 0; j < q_; ++j) {
    const int c = active_[idx(j)];
    const double b = constraint_rhs(p, c);
    const double inv = inverse_normal_norm(p, c);
    gamma += r[j] * b;
    scale += std::abs(r[j]) * (std::abs(b) + (inv > 0.0 ? xnorm / inv : 0.0));
  }
  constexpr double kRoundingFactor = 1e3 * std::numeric_limits<double>::epsilon();
  const double tolerance =
      settings_.primal_tolerance / inverse_normal_norm(p, code) + kRoundingFactor * scale;
  return gamma < -tolerance;
}

// Makes (x, u) an S-pair for the current active set: x its minimizer with the active
// constraints as equalities, every inequality multiplier >= 0 (dropping the most negative
// one until that holds). Returns the number dropped.
int Solver::restore_dual_feasibility(const Problem& p) {
  solve_on_active_set(p);
  int dropped = 0;
  const double* u = u_.data();
  for (;;) {
    int k = -1;
    double most_negative = 0.0;
    for (int j = q_eq_; j < q_; ++j) {
      if (u[j] < most_negative) {
        most_negative = u[j];
        k = j;
      }
    }
    if (k < 0) return dropped;
    drop_from_factorization(k);
    ++dropped;
    solve_on_active_set(p);
  }
}

Status Solver::solve_once(const Problem& p, bool warm) {
  const int n = dims_.n;
  const int n_eq = dims_.n_eq;
  const int n_in = dims_.n_in;
  if (!factorize_hessian(p)) return Status::kNotConvex;
  // A warm start from an empty active set (the last solve ended with nothing active) and no
  // equality: if the unconstrained minimiser is inside every constraint by a margin, it is
  // the answer (the dual method would stop at once; its set-up is skipped). Cold starts,
  // the general case, go the full way.
  if (!warm && try_interior_ && n_eq == 0 && unconstrained_is_interior(p)) {
    q_ = 0;
    q_eq_ = 0;
    relaxed_ = 0;
    n_dependent_eq_ = 0;
    write_outputs(p);
    return Status::kOptimal;
  }
  start_unconstrained();
  std::memset(is_active_.data(), 0, 2 * idx(n_eq + n_in + n));
  std::fill(threshold_.begin(), threshold_.end(), settings_.primal_tolerance);
  relaxed_ = 0;
  // A_in column by column, so that most_violated forms A_in x with contiguous axpys over
  // the rows (vectorized) instead of n_in short dot products; the squared row norms the
  // same way.
  double* a_col = a_col_.data();
  double* sq = ax_.data();
  for (int i = 0; i < n_in; ++i) {
    const double* a = p.A_in.data() + idx(i) * idx(n);
    for (int j = 0; j < n; ++j) a_col[idx(j) * idx(n_in) + idx(i)] = a[j];
    sq[i] = 0.0;
  }
  for (int j = 0; j < n; ++j) {
    const double* cj = a_col + idx(j) * idx(n_in);
    for (int i = 0; i < n_in; ++i) sq[i] += cj[i] * cj[i];
  }
  for (int i = 0; i < n_in; ++i) {
    const double norm = std::sqrt(sq[i]);
    if (norm > 0.0) {
      inv_norm_in_[i] = 1.0 / norm;
    } else {
      // A zero row reads 0 in [lb_in, ub_in]: decided here, never picked later.
      if (p.lb_in[i] > settings_.primal_tolerance || p.ub_in[i] < -settings_.primal_tolerance) {
        return Status::kInfeasible;
      }
      inv_norm_in_[i] = 0.0;
    }
  }
  double* d = d_.data();
  double* u = u_.data();

  // Equalities first: they never leave. Dependent ones are checked for consistency below.
  n_dependent_eq_ = 0;
  for (int i = 0; i < n_eq; ++i) {
    constraint_normal_product(p, 2 * i, d);
    if (add_to_factorization(d)) {
      active_[idx(q_ - 1)] = 2 * i;
      is_active_[idx(2 * i)] = 1;
    } else {
      dependent_eq_[idx(n_dependent_eq_++)] = i;
    }
  }
  q_eq_ = q_;

  // Warm start: re-add the previous active inequalities as if they were equalities.
  if (warm) {
    for (int i = 0; i < previous_count_; ++i) {
      const int code = previous_[idx(i)];
      if (is_active_[idx(code)] != 0 || is_active_[idx(code ^ 1)] != 0) continue;
      // A side switched off since (now +-inf) is not a constraint any more.
      if (!std::isfinite(constraint_rhs(p, code))) continue;
      constraint_normal_product(p, code, d);
      if (add_to_factorization(d)) {
        active_[idx(q_ - 1)] = code;
        is_active_[idx(code)] = 1;
        ++warm_added_;
      }
    }
  }
  solve_on_active_set(p);

  for (int k = 0; k < n_dependent_eq_; ++k) {
    const int i = dependent_eq_[idx(k)];
    const double* a = p.A_eq.data() + idx(i) * idx(n);
    const double residual = std::abs(detail::dot(a, x_.data(), n) - p.b_eq[i]);
    const double scale = 1.0 + std::abs(p.b_eq[i]) +
                         std::sqrt(detail::dot(a, a, n)) * x_.head(n).norm();
    if (residual > settings_.consistency_tolerance * scale) return Status::kInfeasible;
  }

  // A warm set is a valid start (an "S-pair") once every inequality multiplier is >= 0.
  if (warm) warm_added_ -= restore_dual_feasibility(p);

  double* x = x_.data();
  double* z = z_.data();
  double* r = r_.data();
  const double* jm = J_.data();
  const double* rm = R_.data();
  const double tol2 = settings_.dependency_tolerance * settings_.dependency_tolerance;
  int iterations = 0;
  Status status = Status::kOptimal;

  for (;;) {
    // Step 1: choose a violated constraint p; none left means x is optimal.
    const int code = most_violated(p);
    if (code < 0) break;
    double u_plus = 0.0;  // multiplier of p, grown by the steps below
    for (;;) {
      if (iterations >= settings_.max_iterations) {
        iterations_ += iterations;
        return Status::kMaxIterations;
      }
      ++iterations;
      const int q = q_;
      // Step 2(a): d = J' n+, primal direction z = J2 d2, dual direction r = R^-1 d1.
      constraint_normal_product(p, code, d);
      double tail = 0.0;
      for (int j = q; j < n; ++j) tail += d[j] * d[j];
      for (int i = 0; i < n; ++i) z[i] = 0.0;
      detail::gemv_add(jm + q * n, n, d + q, n - q, z, n);
      const double head = detail::dot(d, d, q);
      for (int i = 0; i < q; ++i) r[i] = d[i];
      for (int k = q - 1; k >= 0; --k) {
        const double* rk = rm + k * n;
        r[k] /= rk[k];
        detail::axpy(-r[k], rk, r, k);
      }
      // Step 2(b): dual step length t1 (first inequality multiplier to reach zero).
      double t1 = kInf;
      int drop = -1;
      for (int j = q_eq_; j < q; ++j) {
        if (r[j] > 0.0 && u[j] < t1 * r[j]) {
          t1 = u[j] / r[j];
          drop = j;
        }
      }
      const bool full_rank = tail > tol2 * (head + tail);
      if (!full_rank) {
        // Step 2(c): n+ is a combination of active normals; no primal step exists.
        if (drop < 0) {
          // The dual grows without bound along r: for every feasible x,
          //   n+'x - b+ <= sum_j r_j (n_j'x_now - b_j) + (n+'x_now - b+)  (r_j <= 0),
          // a proof of infeasibility unless the violation is within the rounding error
          // of that sum (a degenerate vertex: normals nearly dependent, huge multipliers).
          if (infeasibility_is_proved(p, code)) {
            status = Status::kInfeasible;
            break;
          }
          // Not resolvable in floating point: accept p as satisfied at this level and
          // go back to an S-pair without it (its partial multiplier is discarded).
          threshold_[idx(code)] = 2.0 * std::abs(constraint_slack(p, code)) *
                                  inverse_normal_norm(p, code);
          ++relaxed_;
          restore_dual_feasibility(p);
          break;
        }
        for (int j = 0; j < q; ++j) u[j] -= t1 * r[j];
        u_plus += t1;
        u[drop] = 0.0;
        drop_from_factorization(drop);
        continue;
      }
      // Primal step length t2: the step that makes constraint p hold with equality.
      const double slack = constraint_slack(p, code);
      const double t2 = std::max(0.0, -slack / tail);
      const double t = std::min(t1, t2);
      detail::axpy(t, z, x, n);
      for (int j = 0; j < q; ++j) u[j] -= t * r[j];
      u_plus += t;
      if (t2 <= t1) {
        // Full step: p becomes active.
        if (!add_to_factorization(d)) {
          return Status::kNumericalFailure;
        }
        active_[idx(q_ - 1)] = code;
        is_active_[idx(code)] = 1;
        u[q_ - 1] = u_plus;
        break;
      }
      // Partial step: a multiplier reached zero first; drop that constraint, go on with p.
      u[drop] = 0.0;
      drop_from_factorization(drop);
    }
    if (status != Status::kOptimal) break;
  }
  iterations_ += iterations;
  if (status != Status::kOptimal) return status;

  if (settings_.polish) {
    solve_on_active_set(p);
    if (condition_estimate_ > settings_.refine_above_condition) refine_on_active_set(p);
  }
  if (!x_.head(n).allFinite() || !u_.head(q_).allFinite()) {
    return Status::kNumericalFailure;
  }
  write_outputs(p);
  return Status::kOptimal;
}

}  // namespace legd::qp
