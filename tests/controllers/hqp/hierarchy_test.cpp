// The hierarchy on the ANYmal model: each level's constraints hold, and strict priorities
// hold: a lower level never changes a higher level's task value, every level reaches the
// optimum of an independent reference (a lexicographic least-squares solve by SVD when no
// inequality binds; the equality formulation of the same level, solved as one QP on x
// with the higher levels' task values as equalities, when inequalities bind), and no
// feasible move inside a level's null space improves it (brute force).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "legd/qp/solver.hpp"
#include "test_util.hpp"

namespace legd::hqp {
namespace {

/// One tick run level by level, keeping x and N before and after each level.
struct Steps {
  std::vector<Eigen::VectorXd> x_after;   // after level i
  std::vector<Eigen::MatrixXd> N_before;  // the projector level i optimised in (level 0: I)
  bool any_active = false;                // some inequality active in a level >= 1
};

Steps run_steps(HqpController& c) {
  Steps s;
  const int L = c.level_count();
  for (int i = 0; i < L; ++i) {
    s.N_before.push_back(Eigen::MatrixXd(c.hierarchy().N()));
    c.solve_level(i);
    s.x_after.push_back(Eigen::VectorXd(c.hierarchy().x()));
    if (i >= 1 && c.hierarchy().report(i).status == qp::Status::kOptimal) {
      for (int a = 0; a < c.hierarchy().solver(i).num_active(); ++a)
        s.any_active = s.any_active || c.hierarchy().solver(i).active(a).kind == qp::ConstraintKind::kInequality;
    }
    if (i + 1 < L) c.project_level(i);
  }
  c.finish(0.0025);
  return s;
}

/// A random tick near the stance (trial picks the stance mask: four feet, then each
/// triangle), targets `scale` times the usual offsets, run level by level.
Steps random_tick(HqpController& c, std::mt19937_64& rng, const Vec19& q0, int trial, double scale) {
  Vec19 q;
  Vec18 v;
  test::near_stance(rng, q0, q, v);
  c.set_state(q, v);
  const StanceMask mask = test::kMasks[static_cast<std::size_t>(trial % 5)];
  EXPECT_TRUE(c.setup(test::random_targets(rng, c, mask, scale)));
  return run_steps(c);
}

double task_cost(const HqpController& c, int level, const Eigen::VectorXd& x) {
  if (level == 0) return 0.5 * (c.constraint_equalities() * x - c.constraint_equalities_rhs()).squaredNorm();
  return 0.5 * (c.task_matrix(level) * x - c.task_target(level)).squaredNorm();
}

/// Largest violation of lo <= C x <= hi, relative to 1 + |bound|.
double inequality_violation(const HqpController& c, const Eigen::VectorXd& x) {
  const Eigen::VectorXd Cx = c.constraint_rows() * x;
  double worst = 0.0;
  for (int r = 0; r < Cx.size(); ++r) {
    const double lo = c.constraint_lower()[r], hi = c.constraint_upper()[r];
    if (std::isfinite(lo)) worst = std::max(worst, (lo - Cx[r]) / (1.0 + std::abs(lo)));
    if (std::isfinite(hi)) worst = std::max(worst, (Cx[r] - hi) / (1.0 + std::abs(hi)));
  }
  return worst;
}

HqpSettings generous() {
  HqpSettings s;
  s.torque_limit.setConstant(1e4);
  s.mu = 2.0;
  s.min_normal_force = 0.0;
  return s;
}

TEST(Hierarchy, ConstraintsHoldAfterEveryLevel) {
  HqpController c(test::anymal(), HqpSettings{});
  const Vec19 q0 = test::standing_q(c);
  std::mt19937_64 rng(7);
  int cases = 0, dropped = 0;
  double worst_eq = 0.0, worst_in = 0.0, worst_eom = 0.0;
  for (int trial = 0; trial < 240; ++trial) {
    const Steps s = random_tick(c, rng, q0, trial, 2.0);
    if (c.hierarchy().constraints_dropped()) {
      ++dropped;
      continue;
    }
    ++cases;
    const double e_scale = 1.0 + c.constraint_equalities_rhs().cwiseAbs().maxCoeff();
    for (const Eigen::VectorXd& x : s.x_after) {
      worst_eq = std::max(worst_eq, std::sqrt(2.0 * task_cost(c, 0, x)) / e_scale);
      worst_in = std::max(worst_in, inequality_violation(c, x));
    }
    // The command is dynamically consistent: M qdd + h = B tau + Jc' lambda (all 18 rows).
    const auto& w = c.terms();
    Vec18 rhs = Vec18::Zero();
    rhs.tail<kNj>() = c.tau();
    const VecX lam = c.lambda();
    for (int sl = 0, f = 0; f < kFeet; ++f) {
      if (!impedance_qp::in_stance(c.stance(), f)) continue;
      rhs += w.J_foot(f).transpose() * lam.segment<3>(3 * sl++);
    }
    const Vec18 eom = w.M() * c.qdd() + w.h() - rhs;
    worst_eom = std::max(worst_eom, eom.cwiseAbs().maxCoeff() / (1.0 + w.h().cwiseAbs().maxCoeff()));
    for (int j = 0; j < kNj; ++j) EXPECT_LE(std::abs(c.tau()[j]), 40.0 + 1e-6);
  }
  std::printf("constraints: %d cases (%d with infeasible level 1), worst |E x - e| %.2e, inequality %.2e, "
              "equations of motion %.2e\n",
              cases, dropped, worst_eq, worst_in, worst_eom);
  EXPECT_GE(cases, 200);
  EXPECT_LE(worst_eq, 1e-9);
  EXPECT_LE(worst_in, 1e-9);
  EXPECT_LE(worst_eom, 1e-9);
}

TEST(Hierarchy, LowerLevelsNeverChangeAHigherLevelsTask) {
  HqpController c(test::anymal(), HqpSettings{});
  const Vec19 q0 = test::standing_q(c);
  std::mt19937_64 rng(11);
  double worst = 0.0;
  int active_cases = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Steps s = random_tick(c, rng, q0, trial, 3.0);
    active_cases += s.any_active ? 1 : 0;
    const Eigen::VectorXd& x_final = s.x_after.back();
    for (int i = 1; i + 1 < c.level_count(); ++i) {
      const Eigen::VectorXd Ax_i = c.task_matrix(i) * s.x_after[static_cast<std::size_t>(i)];
      const Eigen::VectorXd Ax_f = c.task_matrix(i) * x_final;
      worst = std::max(worst, (Ax_f - Ax_i).cwiseAbs().maxCoeff() / (1.0 + Ax_i.cwiseAbs().maxCoeff()));
    }
  }
  std::printf("priorities: worst change of a higher task's A x by the levels below %.2e (%d of 200 ticks "
              "with an active inequality)\n",
              worst, active_cases);
  EXPECT_LE(worst, 1e-9);
  EXPECT_GE(active_cases, 20) << "the sample should include ticks where constraints bind";
}

TEST(Hierarchy, MatchesLexicographicReferenceWhenNoInequalityBinds) {
  HqpController c(test::anymal(), generous());
  const Vec19 q0 = test::standing_q(c);
  std::mt19937_64 rng(3);
  int compared = 0;
  double worst_res = 0.0, worst_x = 0.0;
  for (int trial = 0; trial < 250; ++trial) {
    const Steps s = random_tick(c, rng, q0, trial, 1.0);
    if (s.any_active || c.hierarchy().constraints_dropped()) continue;
    ++compared;
    std::vector<Eigen::MatrixXd> A;
    std::vector<Eigen::VectorXd> b;
    for (int i = 1; i < c.level_count(); ++i) {
      A.emplace_back(c.task_matrix(i));
      b.emplace_back(c.task_target(i));
    }
    const test::Lexicographic ref = test::lexicographic(Eigen::MatrixXd(c.constraint_equalities()),
                                                        Eigen::VectorXd(c.constraint_equalities_rhs()), A, b);
    for (int i = 1; i < c.level_count(); ++i) {
      const double ours = task_cost(c, i, s.x_after.back());
      const double theirs = ref.residual[static_cast<std::size_t>(i)];
      worst_res = std::max(worst_res, std::abs(ours - theirs) / (1.0 + theirs));
    }
    const Eigen::VectorXd& x = s.x_after.back();
    worst_x = std::max(worst_x, (x - ref.x).cwiseAbs().maxCoeff() / (1.0 + ref.x.cwiseAbs().maxCoeff()));
  }
  std::printf("lexicographic reference: %d ticks without a binding inequality, worst level cost difference "
              "%.2e, worst x difference %.2e\n",
              compared, worst_res, worst_x);
  EXPECT_GE(compared, 100);
  EXPECT_LE(worst_res, 1e-7);
  EXPECT_LE(worst_x, 1e-6);
}

/// Level i as one QP on x: minimize 1/2 |A_i x - b_i|^2 + delta/2 |x|^2 subject to E x = e,
/// A_j x = (A_j x_final) for the levels j < i, lo <= C x <= hi. Returns its task cost.
double equality_formulation(const HqpController& c, int level, const Eigen::VectorXd& x_final, bool& ok) {
  const int n = c.hierarchy().n();
  int m_eq = static_cast<int>(c.constraint_equalities().rows());
  for (int j = 1; j < level; ++j) m_eq += static_cast<int>(c.task_matrix(j).rows());
  const int m_in = static_cast<int>(c.constraint_rows().rows());
  qp::Problem p({n, m_eq, m_in});
  const Eigen::MatrixXd A = c.task_matrix(level);
  const Eigen::MatrixXd H = A.transpose() * A;
  p.H = H;
  p.H.diagonal().array() += 1e-12 * std::max(1.0, H.diagonal().maxCoeff());
  p.g = -A.transpose() * Eigen::VectorXd(c.task_target(level));
  int r = static_cast<int>(c.constraint_equalities().rows());
  p.A_eq.topRows(r) = c.constraint_equalities();
  p.b_eq.head(r) = c.constraint_equalities_rhs();
  for (int j = 1; j < level; ++j) {
    const int m = static_cast<int>(c.task_matrix(j).rows());
    p.A_eq.middleRows(r, m) = c.task_matrix(j);
    p.b_eq.segment(r, m) = c.task_matrix(j) * x_final;
    r += m;
  }
  p.A_in = c.constraint_rows();
  p.lb_in = c.constraint_lower();
  p.ub_in = c.constraint_upper();
  qp::Settings st;
  st.refine_above_condition = 0.0;
  qp::Solver solver({n, m_eq, m_in}, st);
  ok = solver.solve(p) == qp::Status::kOptimal;
  return ok ? 0.5 * (A * solver.x() - Eigen::VectorXd(c.task_target(level))).squaredNorm() : 0.0;
}

TEST(Hierarchy, EachLevelReachesTheOptimumOfItsEqualityFormulationWhenConstraintsBind) {
  HqpController c(test::anymal(), HqpSettings{});
  const Vec19 q0 = test::standing_q(c);
  std::mt19937_64 rng(5);
  int compared = 0, with_active = 0, ref_failed = 0;
  double worst = 0.0;
  for (int trial = 0; trial < 150; ++trial) {
    const Steps s = random_tick(c, rng, q0, trial, 3.0);
    if (c.hierarchy().constraints_dropped()) continue;
    with_active += s.any_active ? 1 : 0;
    for (int i = 1; i < c.level_count(); ++i) {
      bool ok = false;
      const double theirs = equality_formulation(c, i, s.x_after.back(), ok);
      if (!ok) {
        ++ref_failed;
        continue;
      }
      ++compared;
      const double ours = task_cost(c, i, s.x_after.back());
      worst = std::max(worst, std::abs(ours - theirs) / (1.0 + theirs));
    }
  }
  std::printf("equality formulation: %d level solves compared (%d ticks with a binding inequality, %d "
              "reference failures), worst cost difference %.2e\n",
              compared, with_active, ref_failed, worst);
  EXPECT_GE(with_active, 20);
  EXPECT_GE(compared, 300);
  EXPECT_LE(worst, 1e-6);
}

TEST(Hierarchy, NoFeasibleMoveInsideALevelsNullSpaceImprovesIt) {
  HqpController c(test::anymal(), HqpSettings{});
  const Vec19 q0 = test::standing_q(c);
  std::mt19937_64 rng(9);
  std::normal_distribution<double> nd(0.0, 1.0);
  int feasible = 0, improved = 0;
  double worst = 0.0;
  for (int trial = 0; trial < 60; ++trial) {
    const Steps s = random_tick(c, rng, q0, trial, 3.0);
    if (c.hierarchy().constraints_dropped()) continue;
    const int n = c.hierarchy().n();
    for (int i = 1; i < c.level_count(); ++i) {
      const Eigen::VectorXd& xi = s.x_after[static_cast<std::size_t>(i)];
      const double fi = task_cost(c, i, xi);
      for (int k = 0; k < 300; ++k) {
        Eigen::VectorXd w(n);
        for (int j = 0; j < n; ++j) w[j] = nd(rng);
        const Eigen::VectorXd d = s.N_before[static_cast<std::size_t>(i)] * w;
        if (d.norm() < 1e-12) continue;
        const double t = std::pow(10.0, -4.0 + 3.0 * (k % 4) / 3.0) * (1.0 + xi.norm()) / d.norm();
        const Eigen::VectorXd x2 = xi + t * d;
        if (inequality_violation(c, x2) > 1e-12) continue;
        ++feasible;
        const double f2 = task_cost(c, i, x2);
        const double gain = (fi - f2) / (1.0 + fi);
        worst = std::max(worst, gain);
        improved += gain > 1e-9 ? 1 : 0;
      }
    }
  }
  std::printf("brute force: %d feasible moves in the levels' null spaces, %d improved a level (largest "
              "relative gain %.2e)\n",
              feasible, improved, worst);
  EXPECT_GE(feasible, 1000);
  EXPECT_EQ(improved, 0);
}

}  // namespace
}  // namespace legd::hqp
