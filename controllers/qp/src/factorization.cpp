// The factorization the Goldfarb-Idnani method carries along (docs/qp.md, "Algorithm"):
//   H = L L',   L^-1 N_A = Q [R; 0],   J = L^-T Q = [J1 J2]  (J1: first q columns),
// with N_A the q active constraint normals (columns). Then J1 R = H^-1 N_A, J2 spans the
// H-orthogonal complement of the active normals, and J J' = H^-1.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>

#include "kernels.hpp"
#include "legd/qp/solver.hpp"

namespace legd::qp {

using detail::Givens;
using detail::idx;

bool Solver::factorize_hessian(const Problem& problem) {
  const int n = dims_.n;
  double* l = L_.data();
  std::memcpy(l, problem.H.data(), sizeof(double) * static_cast<std::size_t>(n) * n);
  double max_diag = 0.0;
  for (int i = 0; i < n; ++i) max_diag = std::max(max_diag, l[i * n + i]);
  if (!(max_diag > 0.0)) return false;
  if (!detail::cholesky_lower(l, n, settings_.pivot_tolerance * max_diag)) return false;
  double lo = l[0];
  double hi = l[0];
  for (int i = 1; i < n; ++i) {
    lo = std::min(lo, l[i * n + i]);
    hi = std::max(hi, l[i * n + i]);
  }
  condition_estimate_ = (hi / lo) * (hi / lo);  // a lower bound on cond(H)
  return true;
}

void Solver::start_unconstrained() {
  // No active constraint: Q = I, J = L^-T.
  detail::inverse_transpose_lower(L_.data(), J_.data(), dims_.n);
  q_ = 0;
  j_triangular_ = true;
}

// x = -H^-1 g from the Cholesky factor (forward, then back substitution), refined once
// as the polish would be when H is ill-conditioned; true, with x_ set, if every row and
// bound holds with a slack of at least kInteriorMargin per unit normal (ten times the
// primal tolerance): then the dual method would stop at once, at this x, with nothing
// active. A zero row is left to the full method (it decides feasibility there).
bool Solver::unconstrained_is_interior(const Problem& p) {
  const int n = dims_.n;
  const double* l = L_.data();
  double* x = x_.data();
  auto solve_h = [&](double* v) {  // v <- H^-1 v
    for (int j = 0; j < n; ++j) {
      const double* lj = l + j * n;
      v[j] /= lj[j];
      for (int i = j + 1; i < n; ++i) v[i] -= lj[i] * v[j];
    }
    for (int j = n - 1; j >= 0; --j) {
      const double* lj = l + j * n;
      v[j] = (v[j] - detail::dot(lj + j + 1, v + j + 1, n - j - 1)) / lj[j];
    }
  };
  for (int i = 0; i < n; ++i) x[i] = -p.g[i];
  solve_h(x);
  if (settings_.polish && condition_estimate_ > settings_.refine_above_condition) {
    double* rho = z_.data();  // -(H x + g), H from its lower triangle
    for (int i = 0; i < n; ++i) rho[i] = -p.g[i];
    const double* h = p.H.data();
    for (int j = 0; j < n; ++j) {
      const double* hj = h + j * n;
      rho[j] -= hj[j] * x[j] + detail::dot(hj + j + 1, x + j + 1, n - j - 1);
      detail::axpy(-x[j], hj + j + 1, rho + j + 1, n - j - 1);
    }
    solve_h(rho);
    detail::axpy(1.0, rho, x, n);
  }
  const double margin = kInteriorMargin * settings_.primal_tolerance;
  const int n_in = dims_.n_in;
  for (int i = 0; i < n_in; ++i) {
    const double* a = p.A_in.data() + idx(i) * idx(n);
    const double norm = std::sqrt(detail::dot(a, a, n));
    if (!(norm > 0.0)) return false;
    const double ax = detail::dot(a, x, n);
    if (!((ax - p.lb_in[i]) >= margin * norm) || !((p.ub_in[i] - ax) >= margin * norm)) return false;
  }
  for (int i = 0; i < n; ++i) {
    if (!((x[i] - p.lb[i]) >= margin) || !((p.ub[i] - x[i]) >= margin)) return false;
  }
  return x_.head(n).allFinite();
}

// d = J' n+ on entry (overwritten). One Householder reflection of J's columns q..n-1,
// H = I - beta v v' with v = d(q..n-1) - sigma e_q, maps d(q..n-1) onto sigma e_q
// (|sigma| = |d(q..n-1)|, the sign opposite to d(q) so that v has no cancellation); J H
// keeps J J' = H^-1 and gives (J H)' n+ = H d, zero below q. Column q is then negated if
// sigma < 0, so that R's diagonal stays positive, and (d(0..q)) is the new column q of R.
// (One square root and one division per added constraint; the equivalent sequence of
// Givens rotations of the pairs (j-1, j) costs one of each per rotation, in a dependent
// chain.)
bool Solver::add_to_factorization(double* d) {
  const int n = dims_.n;
  const int q = q_;
  if (q >= n) return false;
  double tail = 0.0;
  for (int j = q; j < n; ++j) tail += d[j] * d[j];
  const double head = detail::dot(d, d, q);
  const double tol = settings_.dependency_tolerance;
  if (!(tail > tol * tol * (head + tail))) return false;  // n+ in span of the active set

  bool below = false;
  for (int j = q + 1; j < n; ++j) below |= d[j] != 0.0;
  if (below) {
    double* jm = J_.data();
    const double alpha = d[q];
    const double norm = std::sqrt(tail);
    const double sigma = alpha > 0.0 ? -norm : norm;
    d[q] = alpha - sigma;                        // v, in place of d(q..n-1)
    const double beta = 1.0 / (norm * (norm + std::abs(alpha)));  // 2 / v'v
    double* w = w_.data();                       // w = J2 v
    for (int i = 0; i < n; ++i) w[i] = 0.0;
    detail::gemv_add(jm + q * n, n, d + q, n - q, w, n);
    for (int j = q; j < n; ++j) detail::axpy(-beta * d[j], w, jm + j * n, n);
    for (int j = q + 1; j < n; ++j) d[j] = 0.0;
    d[q] = sigma;
    if (sigma < 0.0) {
      double* jq = jm + q * n;
      for (int i = 0; i < n; ++i) jq[i] = -jq[i];
      d[q] = -sigma;
    }
    j_triangular_ = false;
  }
  double* rq = R_.data() + q * n;
  for (int i = 0; i <= q; ++i) rq[i] = d[i];
  q_ = q + 1;
  return true;
}

// Removes the active constraint at position k: R loses column k and becomes upper
// Hessenberg from column k on; rotations of rows (j, j+1) restore the triangle and the
// same rotations of J's columns (j, j+1) keep J = L^-T Q.
void Solver::drop_from_factorization(int k) {
  const int n = dims_.n;
  const int q = q_;
  double* rm = R_.data();
  double* jm = J_.data();
  for (int j = k + 1; j < q; ++j) {
    std::memcpy(rm + (j - 1) * n, rm + j * n, sizeof(double) * static_cast<std::size_t>(j + 1));
  }
  for (int j = k; j < q - 1; ++j) {
    double* cj = rm + j * n;
    Givens g;
    const double h = detail::make_givens(cj[j], cj[j + 1], g);
    cj[j] = h;
    cj[j + 1] = 0.0;
    if (h == 0.0) continue;  // cannot happen for independent normals; keeps R as it is
    for (int l = j + 1; l < q - 1; ++l) {
      double* cl = rm + l * n;
      const double a = cl[j];
      const double b = cl[j + 1];
      cl[j] = g.c * a + g.s * b;
      cl[j + 1] = g.c * b - g.s * a;
    }
    detail::rotate_columns(jm + j * n, jm + (j + 1) * n, g, n);
    j_triangular_ = false;
  }
  is_active_[static_cast<std::size_t>(active_[static_cast<std::size_t>(k)])] = 0;
  double* u = u_.data();
  for (int j = k + 1; j < q; ++j) {
    active_[static_cast<std::size_t>(j - 1)] = active_[static_cast<std::size_t>(j)];
    u[j - 1] = u[j];
  }
  q_ = q - 1;
}

// The minimizer of the QP with the active constraints as equalities, in closed form:
// with w = R^-T b_A and c = J' g,
//   x = J1 w - J2 c2,     u = R^-1 (w + c1).
void Solver::solve_on_active_set(const Problem& problem) {
  const int n = dims_.n;
  const int q = q_;
  const double* jm = J_.data();
  const double* rm = R_.data();
  double* w = w_.data();
  double* c = d_.data();
  double* x = x_.data();
  double* u = u_.data();
  // w = R^-T b_A (forward substitution; column i of R holds R(0..i, i)).
  for (int i = 0; i < q; ++i) {
    const double* ri = rm + i * n;
    const double bi = constraint_rhs(problem, active_[static_cast<std::size_t>(i)]);
    w[i] = (bi - detail::dot(ri, w, i)) / ri[i];
  }
  const double* g = problem.g.data();
  // While J is still L^-T (upper triangular), column j has only j + 1 nonzeros.
  const bool tri = j_triangular_;
  for (int j = 0; j < n; ++j) c[j] = detail::dot(jm + j * n, g, tri ? j + 1 : n);
  // x = sum_j alpha_j J(:, j), alpha = [w1; -c2] (z_ is free here); with J triangular the
  // columns' zeros below the diagonal add nothing.
  double* alpha = z_.data();
  for (int j = 0; j < q; ++j) alpha[j] = w[j];
  for (int j = q; j < n; ++j) alpha[j] = -c[j];
  for (int i = 0; i < n; ++i) x[i] = 0.0;
  detail::gemv_add(jm, n, alpha, n, x, n);
  // u = R^-1 (w + c1) (back substitution, column-oriented).
  for (int i = 0; i < q; ++i) u[i] = w[i] + c[i];
  for (int k = q - 1; k >= 0; --k) {
    const double* rk = rm + k * n;
    u[k] /= rk[k];
    detail::axpy(-u[k], rk, u, k);
  }
}

// One step of iterative refinement of the equality-constrained KKT system on the active
// set, with residuals computed from the problem data:
//   rho = H x + g - N_A u,  sigma = N_A' x - b_A;
// the correction solves the same system with (g, b_A) replaced by (rho, -sigma).
void Solver::refine_on_active_set(const Problem& problem) {
  const int n = dims_.n;
  const int q = q_;
  const double* jm = J_.data();
  const double* rm = R_.data();
  const double* h = problem.H.data();
  double* x = x_.data();
  double* u = u_.data();
  double* rho = z_.data();
  double* sigma = r_.data();
  double* c = d_.data();
  double* w = w_.data();
  // rho = H x + g (H from its lower triangle)
  for (int i = 0; i < n; ++i) rho[i] = problem.g[i];
  for (int j = 0; j < n; ++j) {
    const double* hj = h + j * n;
    rho[j] += hj[j] * x[j] + detail::dot(hj + j + 1, x + j + 1, n - j - 1);
    detail::axpy(x[j], hj + j + 1, rho + j + 1, n - j - 1);
  }
  for (int k = 0; k < q; ++k) {
    const int code = active_[static_cast<std::size_t>(k)];
    const int row = code >> 1;
    const double sign = (code & 1) != 0 ? -1.0 : 1.0;
    if (row < dims_.n_eq + dims_.n_in) {
      const double* a = row < dims_.n_eq
                            ? problem.A_eq.data() + static_cast<std::size_t>(row) * n
                            : problem.A_in.data() + static_cast<std::size_t>(row - dims_.n_eq) * n;
      detail::axpy(-sign * u[k], a, rho, n);
    } else {
      rho[row - dims_.n_eq - dims_.n_in] -= sign * u[k];
    }
    sigma[k] = constraint_slack(problem, code);
  }
  // w = R^-T (-sigma)
  for (int i = 0; i < q; ++i) {
    const double* ri = rm + i * n;
    w[i] = (-sigma[i] - detail::dot(ri, w, i)) / ri[i];
  }
  for (int j = 0; j < n; ++j) c[j] = detail::dot(jm + j * n, rho, n);
  for (int j = 0; j < q; ++j) detail::axpy(w[j], jm + j * n, x, n);
  for (int j = q; j < n; ++j) detail::axpy(-c[j], jm + j * n, x, n);
  // du = R^-1 (w + c1), accumulated in w
  for (int i = 0; i < q; ++i) w[i] += c[i];
  for (int k = q - 1; k >= 0; --k) {
    const double* rk = rm + k * n;
    w[k] /= rk[k];
    detail::axpy(-w[k], rk, w, k);
  }
  for (int i = 0; i < q; ++i) u[i] += w[i];
}

}  // namespace legd::qp
