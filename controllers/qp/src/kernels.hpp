#pragma once
// Small dense kernels on raw column-major storage, written out so that the compiler sees
// plain contiguous loops (n is ~12 here: the cost is in loop overhead and memory traffic,
// not flops). Private to legd::qp. All are real-time safe.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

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

/// y[0..n) += sum_{j < m} alpha[j] * a[j * lda + 0..n): a combination of m columns. The
/// partial sums of each block of 8 (then 4, 1) entries of y stay in registers over all m
/// columns; m separate axpys into the same y would instead pass every partial sum through
/// memory (a store-to-load chain per column), which at n ~ 12 costs more than the flops.
/// Each entry is summed in the same order as by the m axpys, so the result is the same.
inline void gemv_add(const double* __restrict a, long lda, const double* __restrict alpha, int m,
                     double* __restrict y, int n) {
  int i = 0;
  for (; i + 8 <= n; i += 8) {
    double s[8];
    for (int l = 0; l < 8; ++l) s[l] = y[i + l];
    for (int j = 0; j < m; ++j) {
      const double aj = alpha[j];
      const double* c = a + j * lda + i;
      for (int l = 0; l < 8; ++l) s[l] += aj * c[l];
    }
    for (int l = 0; l < 8; ++l) y[i + l] = s[l];
  }
  for (; i + 4 <= n; i += 4) {
    double s[4];
    for (int l = 0; l < 4; ++l) s[l] = y[i + l];
    for (int j = 0; j < m; ++j) {
      const double aj = alpha[j];
      const double* c = a + j * lda + i;
      for (int l = 0; l < 4; ++l) s[l] += aj * c[l];
    }
    for (int l = 0; l < 4; ++l) y[i + l] = s[l];
  }
  for (; i < n; ++i) {
    double s = y[i];
    for (int j = 0; j < m; ++j) s += alpha[j] * a[j * lda + i];
    y[i] = s;
  }
}

/// In-place lower Cholesky of the n x n column-major matrix `a` (lower triangle read and
/// overwritten; the strict upper triangle is left as it was). Returns false when a pivot
/// is not finite or below `min_pivot`.
inline bool cholesky_lower(double* a, int n, double min_pivot) {
  for (int j = 0; j < n; ++j) {
    double* cj = a + j * n;
    // Left-looking: column j minus the contributions of columns 0..j-1 (in blocks of 16).
    for (int k0 = 0; k0 < j; k0 += 16) {
      const int m = j - k0 < 16 ? j - k0 : 16;
      double minus_l[16];
      for (int t = 0; t < m; ++t) minus_l[t] = -a[(k0 + t) * n + j];
      gemv_add(a + k0 * n + j, n, minus_l, m, cj + j, n - j);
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
    // y(0..c) -= sum_k L(c, k) J(:, k); J(i, k) = 0 for i > k, so the full length c adds
    // exact zeros where the triangle has none.
    for (int k0 = 0; k0 < c; k0 += 16) {
      const int m = c - k0 < 16 ? c - k0 : 16;
      double minus_l[16];
      for (int t = 0; t < m; ++t) minus_l[t] = -l[(k0 + t) * n + c];
      gemv_add(j_out + k0 * n, n, minus_l, m, y, c);
    }
    y[c] = 1.0;
    const double inv = 1.0 / l[c * n + c];
    for (int i = 0; i <= c; ++i) y[i] *= inv;
  }
}

/// False if any of the n values is NaN or +-inf. On the bit patterns: a value is not finite
/// exactly when its exponent field is all ones, i.e. when (bits & exponent) + 2^52 carries
/// into the sign bit; OR-ing those sums is plain 64-bit integer work that SSE2 vectorizes
/// (the floating-point forms of the test do not vectorize without reassociation).
inline bool all_finite(const double* v, long n) {
  constexpr std::uint64_t kExponent = 0x7ff0000000000000ull;
  constexpr std::uint64_t kCarry = 0x0010000000000000ull;
  std::uint64_t acc = 0;
  for (long i = 0; i < n; ++i) {
    std::uint64_t bits;
    std::memcpy(&bits, v + i, sizeof bits);
    acc |= (bits & kExponent) + kCarry;
  }
  return (acc >> 63) == 0;
}

/// True if any of the n values is NaN (infinities allowed): exponent all ones and a nonzero
/// mantissa, i.e. (bits without the sign) > the bit pattern of +inf.
inline bool any_nan(const double* v, long n) {
  constexpr std::uint64_t kMagnitude = 0x7fffffffffffffffull;
  constexpr std::uint64_t kInfBits = 0x7ff0000000000000ull;
  std::uint64_t acc = 0;
  for (long i = 0; i < n; ++i) {
    std::uint64_t bits;
    std::memcpy(&bits, v + i, sizeof bits);
    // (kInfBits - magnitude) wraps to a value with the sign bit set iff magnitude > inf.
    acc |= kInfBits - (bits & kMagnitude);
  }
  return (acc >> 63) != 0;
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
  const double inv = 1.0 / h;
  g.c = a * inv;
  g.s = b * inv;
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
