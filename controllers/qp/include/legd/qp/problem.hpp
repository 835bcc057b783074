#pragma once
// A dense strictly convex quadratic program and the vocabulary of its solver.
//
//   minimize    1/2 x' H x + g' x
//   subject to  A_eq x  = b_eq                       (n_eq rows)
//               lb_in  <= A_in x <= ub_in            (n_in rows, either side may be +-inf)
//               lb     <=   x    <= ub               (n bounds, either side may be +-inf)
//
// H is n x n symmetric positive definite (only its lower triangle is read). Rows of the
// constraint matrices are stored row-major so that a constraint normal is contiguous.
// See docs/qp.md for the formulation, the multiplier convention and the numerics.

#include <Eigen/Core>

#include <limits>
#include <string_view>

namespace legd::qp {

/// Sizes of a problem: n variables, n_eq equality rows, n_in (two-sided) inequality rows.
/// Bounds always come with the variables: one lower and one upper per variable.
struct Dimensions {
  int n = 0;
  int n_eq = 0;
  int n_in = 0;

  friend bool operator==(const Dimensions&, const Dimensions&) = default;
};

using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// The data of one QP. Constructing it allocates (not real-time safe); filling it in place
/// (`p.H = ...; p.g = ...;` with unchanged sizes) does not.
///
/// An absent side of an inequality or bound is -inf (lower) or +inf (upper); that is also
/// the way to switch a row off at run time (e.g. the friction rows of a swing foot)
/// without changing the problem's size. lb == ub expresses an equality on that row.
struct Problem {
  /// Sizes every member for `dims`; inequality and bound sides start at -inf / +inf,
  /// everything else at zero.
  explicit Problem(Dimensions dims);

  /// Sizes read off the members (H decides n).
  [[nodiscard]] Dimensions dimensions() const {
    return {static_cast<int>(H.rows()), static_cast<int>(A_eq.rows()),
            static_cast<int>(A_in.rows())};
  }

  Eigen::MatrixXd H;     ///< n x n, symmetric positive definite; lower triangle read.
  Eigen::VectorXd g;     ///< n.
  RowMajorMatrix A_eq;   ///< n_eq x n.
  Eigen::VectorXd b_eq;  ///< n_eq.
  RowMajorMatrix A_in;   ///< n_in x n.
  Eigen::VectorXd lb_in; ///< n_in, -inf where a row has no lower side.
  Eigen::VectorXd ub_in; ///< n_in, +inf where a row has no upper side.
  Eigen::VectorXd lb;    ///< n, -inf where a variable has no lower bound.
  Eigen::VectorXd ub;    ///< n, +inf where a variable has no upper bound.
};

inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// Outcome of a solve. Only kOptimal comes with a meaningful x and multipliers.
enum class Status {
  kOptimal,          ///< KKT point found within the tolerances.
  kInfeasible,       ///< The constraints admit no point (proved by the dual, or lb > ub,
                     ///< or inconsistent equalities).
  kMaxIterations,    ///< Settings::max_iterations active-set changes without finishing.
  kNotConvex,        ///< H is not (numerically) positive definite: Cholesky failed.
  kInvalidInput,     ///< NaN/inf in H, g, A or b, NaN in a bound, n = 0, or sizes that
                     ///< do not match each other or exceed the solver's capacity.
  kNumericalFailure, ///< A non-finite intermediate appeared; the answer is withheld.
};

/// A short, stable name for logs and telemetry ("optimal", "infeasible", ...).
std::string_view to_string(Status status);

/// Tolerances and limits; the defaults suit problems whose data are O(1e-3 .. 1e3).
/// docs/qp.md explains each one.
struct Settings {
  /// Cap on active-set changes (adds + drops) per solve; bounds the worst-case run time.
  int max_iterations = 1000;
  /// A constraint counts as satisfied when its violation per unit normal,
  /// (b - a'x) / |a|, is at most this.
  double primal_tolerance = 1e-10;
  /// A new constraint normal counts as linearly dependent on the active ones when the part
  /// of it (in the metric of H^-1) outside their span is below this fraction of its norm.
  double dependency_tolerance = 1e-10;
  /// Cholesky fails (kNotConvex) when a pivot drops below this times the largest diagonal
  /// entry of H.
  double pivot_tolerance = 1e-14;
  /// An equality row that is linearly dependent on the others is accepted when the solution
  /// of the independent ones satisfies it to |a'x - b| <= this * (1 + |b| + |a| |x|);
  /// otherwise the equalities are inconsistent (kInfeasible).
  double consistency_tolerance = 1e-9;
  /// At the end, recompute x and the multipliers from the final factorization in closed
  /// form (about 2 n^2 flops) instead of keeping the accumulated updates.
  bool polish = true;
  /// With polish, also apply one step of iterative refinement to the final KKT system
  /// (about 4 n^2 flops) when (max L_ii / min L_ii)^2, a lower bound on cond(H), exceeds
  /// this. 0 refines always, +inf never.
  double refine_above_condition = 1e6;
};

/// Where a solve starts.
enum class Start {
  kCold,  ///< From the unconstrained minimum (plus the equalities).
  kWarm,  ///< First re-add the inequalities/bounds that were active at the end of the
          ///< previous optimal solve of a problem with the same dimensions.
};

/// Which kind of row an active constraint is.
enum class ConstraintKind { kEquality, kInequality, kBound };

/// One entry of the active set: row `index` of its kind, at its lower or upper side.
struct ActiveConstraint {
  ConstraintKind kind = ConstraintKind::kEquality;
  int index = 0;
  bool upper = false;  ///< The upper side (<= ub) is active; always false for equalities.

  friend bool operator==(const ActiveConstraint&, const ActiveConstraint&) = default;
};

}  // namespace legd::qp
