#pragma once
// A strict task hierarchy solved as a sequence of QPs with null-space projectors between
// them (De Lasa et al. 2010; Kanoun et al. 2011), the HQP baseline of Xin et al. 2020,
// section 5.1. Generic in the decision variables x (n <= kMaxX):
//
//   level 1 (hard constraints):  E x = e,  lo <= C x <= hi
//     QP_1:  minimize 1/2 |x|^2  subject to  E x = e,  lo <= C x <= hi
//     N_1 = I - E^+ E                                  (orthogonal projector onto null(E))
//   level i >= 2 (a task A_i x ~ b_i), with x_{i-1} and N_{i-1} from the level above:
//     QP_i:  minimize 1/2 |A_i (x_{i-1} + N_{i-1} z) - b_i|^2 + eps_i/2 |z|^2
//            subject to lo <= C (x_{i-1} + N_{i-1} z) <= hi
//     x_i = x_{i-1} + N_{i-1} z*
//     N_i = N_{i-1} - (A_i N_{i-1})^+ (A_i N_{i-1})      (projector onto null(A_i) in range(N_{i-1}))
//
// A lower level moves x only inside range(N_{i-1}), so A_j x of every level j above is
// kept exactly (strict priority); the inequalities of level 1 hold at every level. As in
// the paper (Table 1: "we did not employ that technique"), the decision vector keeps its
// full size at every level (no reduction to a basis of the null space): each QP_i has n
// variables, and its Hessian (A N)'(A N) is only positive semi-definite, so eps_i =
// regularization * max(diag((A N)'(A N)), 1e-12) makes it definite for Goldfarb-Idnani;
// it selects the least-norm z among a level's optima (the part the levels below use).
//
// If QP_1 fails (the constraints are infeasible for this state), x_1 is the least-norm
// solution of E x = e and the levels below solve their tasks without the inequalities
// (`constraints_dropped()`); the caller must clamp what it commands. If a lower QP fails,
// that level is skipped (x and N unchanged).
//
// Allocation: reserve() (and the constructor) allocate; begin(), the solve and project
// steps do not (real-time safe).

#include <Eigen/Core>

#include <array>
#include <memory>

#include "legd/qp/problem.hpp"
#include "legd/qp/solver.hpp"

namespace legd::hqp {

inline constexpr int kMaxX = 30;     ///< decision variables: 18 accelerations + 12 contact forces
inline constexpr int kMaxEq = 18;    ///< level-1 equalities: 6 base rows + 12 contact rows
inline constexpr int kMaxIn = 32;    ///< level-1 inequalities: 20 friction rows + 12 torque rows
inline constexpr int kMaxTask = 20;  ///< rows of one task (least torque: 12 + 2 tangential per stance foot)
inline constexpr int kMaxLevels = 5; ///< levels including the first

using MatX = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxX, kMaxX>;
using VecX = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxX, 1>;
using MatEX = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxEq, kMaxX>;
using VecE = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxEq, 1>;
using MatIX = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor, kMaxIn, kMaxX>;
using VecI = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxIn, 1>;
using MatTX = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxTask, kMaxX>;
using VecT = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxTask, 1>;

/// What one level's QP did.
struct LevelReport {
  qp::Status status = qp::Status::kInvalidInput;
  int iterations = 0;
  bool skipped = false;   ///< the QP failed: x and N were left as they were
  double residual = 0.0;  ///< 1/2 |A x - b|^2 right after this level (level 1: |E x - e|^2 / 2)
};

class Hierarchy {
 public:
  /// regularization: relative eps of the task levels (see above). Allocates the solvers.
  explicit Hierarchy(double regularization = 1e-9);

  /// Sizes the QPs for problems with n variables, m_eq equalities and m_in inequality
  /// rows (call once per shape the caller will use). Not real-time safe.
  void reserve(int n, int m_eq, int m_in);

  double& regularization() noexcept { return regularization_; }

  // ---- per tick (real-time safe) ----

  /// The hard constraints of level 1 for this tick: sets n, x = 0, N = I. False if the
  /// shape was not reserved.
  bool begin(const MatEX& E, const VecE& e, const MatIX& C, const VecI& lo, const VecI& hi) noexcept;
  /// QP_1 (level 0 of the reports).
  qp::Status solve_constraints() noexcept;
  /// N_1 = I - E^+ E. False if E E' is singular (E rank deficient): N is then computed from
  /// an eigen-decomposition of E E' with eigenvalues below 1e-10 of the largest as zero.
  bool project_constraints() noexcept;
  /// QP_i for the task A x ~ b (level >= 1: the index into the reports and warm starts).
  qp::Status solve_task(int level, const MatTX& A, const VecT& b) noexcept;
  /// N_i from the last solve_task's A N (no-op if that level was skipped).
  void project_task() noexcept;

  /// Forgets the warm starts of every level (call when the problem's structure changes,
  /// e.g. another foot in swing). Real-time safe.
  void reset_warm_start() noexcept;

  int n() const noexcept { return n_; }
  const VecX& x() const noexcept { return x_; }
  const MatX& N() const noexcept { return N_; }
  const LevelReport& report(int level) const noexcept { return reports_[static_cast<std::size_t>(level)]; }
  bool constraints_dropped() const noexcept { return dropped_; }
  /// The active set of a level's last solve (indices into C's rows; bounds are unused).
  const qp::Solver& solver(int level) const noexcept { return *solvers_[static_cast<std::size_t>(level)]; }

 private:
  struct Shapes {
    std::unique_ptr<qp::Problem> first, task;
  };
  qp::Problem* first_problem() noexcept;
  qp::Problem* task_problem() noexcept;

  double regularization_;
  std::array<Shapes, kMaxX + 1> shapes_{};  // by n
  std::array<std::unique_ptr<qp::Solver>, kMaxLevels> solvers_{};
  std::array<LevelReport, kMaxLevels> reports_{};
  int n_ = 0, m_eq_ = 0, m_in_ = 0;
  bool dropped_ = false;
  MatEX E_;
  VecE e_;
  MatIX C_;
  VecI lo_, hi_, Cx_;
  VecX x_;
  MatX N_;
  MatTX B_;           // A N of the last task level
  bool last_solved_ = false;
};

}  // namespace legd::hqp
