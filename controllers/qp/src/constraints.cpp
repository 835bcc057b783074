// How the dual method sees a constraint: its code (see solver.cpp), the product of its
// signed normal with J, its right-hand side and slack, and the choice of the next one.
#include <algorithm>
#include <cmath>
#include <cstddef>

#include "kernels.hpp"
#include "legd/qp/solver.hpp"

namespace legd::qp {

using detail::idx;

void Solver::constraint_normal_product(const Problem& p, int code, double* d) const {
  const int n = dims_.n;
  const int row = code >> 1;
  const double sigma = (code & 1) != 0 ? -1.0 : 1.0;
  const double* jm = J_.data();
  if (row < dims_.n_eq + dims_.n_in) {
    const double* a = row < dims_.n_eq ? p.A_eq.data() + idx(row) * idx(n)
                                       : p.A_in.data() + idx(row - dims_.n_eq) * idx(n);
    if (j_triangular_) {  // J = L^-T still: column j has j + 1 nonzeros
      for (int j = 0; j < n; ++j) d[j] = sigma * detail::dot(jm + j * n, a, j + 1);
    } else {
      for (int j = 0; j < n; ++j) d[j] = sigma * detail::dot(jm + j * n, a, n);
    }
  } else {
    // A bound: the normal is a unit vector, J' e_i is row i of J.
    const int i = row - dims_.n_eq - dims_.n_in;
    for (int j = 0; j < n; ++j) d[j] = sigma * jm[j * n + i];
  }
}

double Solver::constraint_rhs(const Problem& p, int code) const {
  const int row = code >> 1;
  const bool upper = (code & 1) != 0;
  if (row < dims_.n_eq) return p.b_eq[row];
  if (row < dims_.n_eq + dims_.n_in) {
    const int i = row - dims_.n_eq;
    return upper ? -p.ub_in[i] : p.lb_in[i];
  }
  const int i = row - dims_.n_eq - dims_.n_in;
  return upper ? -p.ub[i] : p.lb[i];
}

double Solver::constraint_slack(const Problem& p, int code) const {
  const int n = dims_.n;
  const int row = code >> 1;
  const double sigma = (code & 1) != 0 ? -1.0 : 1.0;
  double ax = 0.0;
  if (row < dims_.n_eq) {
    ax = detail::dot(p.A_eq.data() + idx(row) * idx(n), x_.data(), n);
  } else if (row < dims_.n_eq + dims_.n_in) {
    ax = detail::dot(p.A_in.data() + idx(row - dims_.n_eq) * idx(n), x_.data(), n);
  } else {
    ax = x_[row - dims_.n_eq - dims_.n_in];
  }
  return sigma * ax - constraint_rhs(p, code);
}

// The inactive constraint with the largest violation per unit normal, or -1 if none is
// violated by more than the primal tolerance.
int Solver::most_violated(const Problem& p) {
  const int n = dims_.n;
  const int n_eq = dims_.n_eq;
  const int n_in = dims_.n_in;
  const double* x = x_.data();
  const unsigned char* active = is_active_.data();
  double worst = -settings_.primal_tolerance;
  int code = -1;
  // A_in x from the column-major copy made by solve_once: n axpys of length n_in.
  double* axv = ax_.data();
  const double* a_col = a_col_.data();
  for (int i = 0; i < n_in; ++i) axv[i] = 0.0;
  detail::gemv_add(a_col, n_in, x, n, axv, n_in);
  for (int i = 0; i < n_in; ++i) {
    const double scale = inv_norm_in_[i];
    const double ax = axv[i];
    const int lower = 2 * (n_eq + i);
    const double v_lo = (ax - p.lb_in[i]) * scale;
    if (v_lo < worst && active[lower] == 0 && v_lo < -threshold_[idx(lower)]) {
      worst = v_lo;
      code = lower;
    }
    const double v_up = (p.ub_in[i] - ax) * scale;
    if (v_up < worst && active[lower + 1] == 0 && v_up < -threshold_[idx(lower + 1)]) {
      worst = v_up;
      code = lower + 1;
    }
  }
  const int first_bound = 2 * (n_eq + n_in);
  for (int i = 0; i < n; ++i) {
    const int lower = first_bound + 2 * i;
    const double v_lo = x[i] - p.lb[i];
    if (v_lo < worst && active[lower] == 0 && v_lo < -threshold_[idx(lower)]) {
      worst = v_lo;
      code = lower;
    }
    const double v_up = p.ub[i] - x[i];
    if (v_up < worst && active[lower + 1] == 0 && v_up < -threshold_[idx(lower + 1)]) {
      worst = v_up;
      code = lower + 1;
    }
  }
  return code;
}

double Solver::inverse_normal_norm(const Problem& p, int code) const {
  const int row = code >> 1;
  if (row >= dims_.n_eq + dims_.n_in) return 1.0;
  if (row >= dims_.n_eq) return inv_norm_in_[row - dims_.n_eq];
  const double* a = p.A_eq.data() + idx(row) * idx(dims_.n);
  const double norm = std::sqrt(detail::dot(a, a, dims_.n));
  return norm > 0.0 ? 1.0 / norm : 0.0;
}

}  // namespace legd::qp
