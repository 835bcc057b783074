#pragma once
// Goldfarb-Idnani dual active-set solver for dense strictly convex QPs (problem.hpp).
//
//   legd::qp::Solver solver({.n = 12, .n_eq = 0, .n_in = 20});   // allocates: setup only
//   legd::qp::Problem problem({12, 0, 20});                       // allocates: setup only
//   ... every tick: fill problem.H, g, A_in, lb_in, ... in place, then
//   if (solver.solve(problem, legd::qp::Start::kWarm) == legd::qp::Status::kOptimal)
//     use(solver.x());
//
// The method (docs/qp.md): Cholesky H = L L' once per solve, J = L^-T Q and the upper
// triangular R of the active normals kept up to date (a Householder reflection per added
// constraint, Givens rotations per dropped one) as constraints
// enter and leave; each iteration picks the most violated constraint, steps along the
// primal direction z = J2 J2' n+ and the dual direction r = R^-1 J1' n+, with the dual step
// length t1 (a multiplier reaching zero: drop) and the primal one t2 (the constraint
// becomes satisfied: add). If the dual can grow without bound the problem is infeasible.
//
// Multiplier convention (KKT):  H x + g = A_eq' y_eq + A_in' y_in + y_bound, with
// y_in[i] >= 0 when the lower side of row i is active, <= 0 when the upper side is,
// 0 when inactive; likewise y_bound. y_eq has any sign.

#include "legd/qp/problem.hpp"

#include <Eigen/Core>

#include <vector>

namespace legd::qp {

class Solver {
 public:
  /// Reserves everything for problems up to `capacity` (n, n_eq, n_in each at most).
  /// Not real-time safe (allocates); throws std::invalid_argument on negative sizes.
  explicit Solver(Dimensions capacity, Settings settings = {});

  /// Solves `problem`, whose dimensions must fit the capacity (else kInvalidInput).
  /// Real-time safe: no allocation, no exception, no log, no system call.
  /// With Start::kWarm the active set of the previous optimal solve (same dimensions) is
  /// re-added first; should that lead anywhere but kOptimal the solve is repeated cold,
  /// so a warm start never changes the verdict (but may cost up to two solves). A warm
  /// start from an empty set (no equalities) first tries the unconstrained minimiser: if
  /// it lies inside every constraint by 10 x the primal tolerance it is returned at once.
  Status solve(const Problem& problem, Start start = Start::kCold);

  /// Forgets the active set kept for the next warm start. Real-time safe.
  void reset_warm_start() { previous_count_ = 0; }

  [[nodiscard]] Status status() const { return status_; }
  /// Primal solution (n). Meaningful only when status() == kOptimal.
  [[nodiscard]] Eigen::Ref<const Eigen::VectorXd> x() const { return x_.head(dims_.n); }
  /// Multipliers (see the convention above). Meaningful only when status() == kOptimal.
  [[nodiscard]] Eigen::Ref<const Eigen::VectorXd> y_eq() const {
    return y_eq_.head(dims_.n_eq);
  }
  [[nodiscard]] Eigen::Ref<const Eigen::VectorXd> y_in() const {
    return y_in_.head(dims_.n_in);
  }
  [[nodiscard]] Eigen::Ref<const Eigen::VectorXd> y_bound() const {
    return y_bound_.head(dims_.n);
  }
  /// 1/2 x'Hx + g'x at x().
  [[nodiscard]] double objective() const { return objective_; }
  /// Active-set changes (adds and drops chosen by the dual method) in the last solve,
  /// summed over both attempts when a warm start fell back to cold. The re-adding of a
  /// warm start's constraints is counted separately in warm_start_added().
  [[nodiscard]] int iterations() const { return iterations_; }
  /// Constraints taken over from the previous active set in the last solve (0 if cold).
  [[nodiscard]] int warm_start_added() const { return warm_added_; }
  /// True when the last solve asked for a warm start and had to repeat cold.
  [[nodiscard]] bool warm_start_fell_back() const { return warm_fell_back_; }

  /// Constraints whose violation, at a degenerate vertex, stayed below the rounding error of
  /// the infeasibility proof and were accepted at that level (docs/qp.md, "Numerics and degeneracy").
  [[nodiscard]] int relaxed_constraints() const { return relaxed_; }

  /// The active set at the end of the last solve (equalities first).
  [[nodiscard]] int num_active() const { return q_; }
  [[nodiscard]] ActiveConstraint active(int i) const;

  [[nodiscard]] const Settings& settings() const { return settings_; }
  void set_settings(const Settings& settings) { settings_ = settings; }
  [[nodiscard]] Dimensions capacity() const { return capacity_; }

 private:
  Status solve_once(const Problem& problem, bool warm);
  Status check_input(const Problem& problem) const;
  bool factorize_hessian(const Problem& problem);
  void start_unconstrained();
  bool unconstrained_is_interior(const Problem& problem);
  static constexpr double kInteriorMargin = 10.0;  // x primal_tolerance: the shortcut's slack
  bool try_interior_ = false;  // this solve is a warm start from an empty active set
  void constraint_normal_product(const Problem& problem, int code, double* d) const;
  double constraint_slack(const Problem& problem, int code) const;
  double constraint_rhs(const Problem& problem, int code) const;
  bool add_to_factorization(double* d);
  void drop_from_factorization(int k);
  void solve_on_active_set(const Problem& problem);
  void refine_on_active_set(const Problem& problem);
  int most_violated(const Problem& problem);
  void write_outputs(const Problem& problem);
  double inverse_normal_norm(const Problem& problem, int code) const;
  bool infeasibility_is_proved(const Problem& problem, int code) const;
  int restore_dual_feasibility(const Problem& problem);

  Dimensions capacity_;
  Settings settings_;
  Dimensions dims_{};

  // Factorization: J (n x n) and R (n x n, upper triangular in its first q columns),
  // both column-major with leading dimension n of the current problem.
  Eigen::VectorXd J_;
  Eigen::VectorXd R_;
  Eigen::VectorXd L_;  // Cholesky factor scratch.
  bool j_triangular_ = false;  // J is still L^-T (no rotation since the factorization)

  // Iterate and work vectors, each of capacity n.
  Eigen::VectorXd x_;
  Eigen::VectorXd z_;
  Eigen::VectorXd d_;
  Eigen::VectorXd r_;
  Eigen::VectorXd u_;   // multipliers of the active constraints, in active-set order
  Eigen::VectorXd w_;   // scratch
  Eigen::VectorXd inv_norm_in_;  // 1 / |row i of A_in|
  Eigen::VectorXd a_col_;        // A_in column-major (n_in x n), copied once per solve
  Eigen::VectorXd ax_;           // A_in x (n_in), scratch of most_violated

  // Active set: constraint codes (see solver.cpp), equalities in [0, q_eq_).
  std::vector<int> active_;
  std::vector<unsigned char> is_active_;  // by code
  std::vector<int> dependent_eq_;         // equalities skipped as linearly dependent
  std::vector<double> threshold_;         // by code: violation (per unit normal) tolerated
  int q_ = 0;
  int q_eq_ = 0;
  int n_dependent_eq_ = 0;
  int relaxed_ = 0;
  double condition_estimate_ = 1.0;

  // Warm start memory: inequality/bound codes active at the last optimal solve.
  std::vector<int> previous_;
  int previous_count_ = 0;
  Dimensions previous_dims_{};

  // Outputs.
  Eigen::VectorXd y_eq_;
  Eigen::VectorXd y_in_;
  Eigen::VectorXd y_bound_;
  Status status_ = Status::kInvalidInput;
  double objective_ = 0.0;
  int iterations_ = 0;
  int warm_added_ = 0;
  bool warm_fell_back_ = false;
};

}  // namespace legd::qp
