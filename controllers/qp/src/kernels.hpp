#pragma once
// Small dense kernels on raw column-major storage, written out so that the compiler sees
// plain contiguous loops (n is ~12 here: the cost is in loop overhead and memory traffic,
// not flops). Private to legd::qp. All are real-time safe.

#include <cmath>
#include <cstddef>

namespace legd::qp::detail {

inline std::size_t idx(int i) { return static_cast<std::size_t>(i); }

inline double dot(const double* a, const double* b, int n) {
  // Four independent partial sums: two SSE lanes pairs, short dependency chains.
  double s0 = 0.0;
  double s1 = 0.0;
  double s2 = 0.0;
  double s3 = 0.0;
  int i = 0;
  for (; i + 3 < n; i += 4) {
    s0 += a[i] * b[i];
    s1 += a[i + 1] * b[i + 1];
    s2 += a[i + 2] * b[i + 2];
    s3 += a[i + 3] * b[i + 3];
  }
  for (; i < n; ++i) s0 += a[i] * b[i];
  return (s0 + s2) + (s1 + s3);
}

/// y += alpha * x
inline void axpy(double alpha, const double* x, double* y, int n) {
  for (int i = 0; i < n; ++i) y[i] += alpha * x[i];
}

/// In-place lower Cholesky of the n x n column-major matrix `a` (lower triangle read and
/// overwritten; the strict upper triangle is left as it was). Returns false when a pivot
/// is not finite or below `min_pivot`.
inline bool cholesky_lower(double* a, int n, double min_pivot) {
  for (int j = 0; j < n; ++j) {
    double* cj = a + j * n;
    // Left-looking: column j minus the contributions of columns 0..j-1.
    for (int k = 0; k < j; ++k) {
      const double* ck = a + k * n;
      const double ljk = ck[j];
      for (int i = j; i < n; ++i) cj[i] -= ljk * ck[i];
    }
    const double pivot = cj[j];
    if (!(pivot > min_pivot) || !std::isfinite(pivot)) return false;
    const double ljj = std::sqrt(pivot);
    cj[j] = ljj;
    const double inv = 1.0 / ljj;
    for (int i = j + 1; i < n; ++i) cj[i] *= inv;
  }
  return true;
}

/// J = L^-T for the lower Cholesky factor `l` (column-major, n x n). J is upper
/// triangular; its strict lower triangle is set to zero. Column c of J is row c of L^-1:
///   J(:, c) = (e_c - sum_{k<c} L(c, k) J(:, k)) / L(c, c),
/// contiguous axpys over the nonzero heads of earlier columns, one division per column.
inline void inverse_transpose_lower(const double* __restrict l, double* __restrict j_out,
                                    int n) {
  for (int c = 0; c < n; ++c) {
    double* __restrict y = j_out + c * n;
    for (int i = 0; i < n; ++i) y[i] = 0.0;
    for (int k = 0; k < c; ++k) {
      const double lck = l[k * n + c];
      const double* __restrict jk = j_out + k * n;
      for (int i = 0; i <= k; ++i) y[i] -= lck * jk[i];
    }
    y[c] = 1.0;
    const double inv = 1.0 / l[c * n + c];
    for (int i = 0; i <= c; ++i) y[i] *= inv;
  }
}

/// False if any of the n values is NaN or +-inf. (A boolean reduction, not a sum, so that
/// the compiler may vectorize it without reassociating floating-point adds.)
inline bool all_finite(const double* v, long n) {
  bool ok = true;
  for (long i = 0; i < n; ++i) ok &= (v[i] * 0.0 == 0.0);  // inf * 0 and NaN * 0 are NaN
  return ok;
}

/// True if any of the n values is NaN (infinities allowed).
inline bool any_nan(const double* v, long n) {
  bool nan = false;
  for (long i = 0; i < n; ++i) nan |= v[i] != v[i];
  return nan;
}

/// A Givens rotation [c s; -s c] that maps (a, b) to (h, 0); returns h.
struct Givens {
  double c = 1.0;
  double s = 0.0;
};

inline double make_givens(double a, double b, Givens& g) {
  const double h = std::sqrt(a * a + b * b);
  if (h == 0.0) {
    g = {};
    return 0.0;
  }
  g.c = a / h;
  g.s = b / h;
  return h;
}

/// Columns (p, q) <- (c p + s q, c q - s p), each of length n.
inline void rotate_columns(double* __restrict p, double* __restrict q, const Givens& g, int n) {
  const double c = g.c;
  const double s = g.s;
  for (int i = 0; i < n; ++i) {
    const double pi = p[i];
    const double qi = q[i];
    p[i] = c * pi + s * qi;
    q[i] = c * qi - s * pi;
  }
}

}  // namespace legd::qp::detail
