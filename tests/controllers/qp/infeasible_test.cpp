// Infeasible problems are reported as such, never answered with a point; problems that are
// only barely feasible are solved.
#include <gtest/gtest.h>

#include <random>

#include "legd/qp/solver.hpp"
#include "qp_test_util.hpp"

namespace legd::qp {
namespace {

Problem identity_problem(Dimensions dims) {
  Problem p(dims);
  p.H.setIdentity();
  p.g.setConstant(-0.3);
  return p;
}

TEST(QpInfeasible, ContradictingBounds) {
  Problem p = identity_problem({3, 0, 0});
  p.lb << 0.0, 2.0, 0.0;
  p.ub << 1.0, 1.0, 1.0;
  Solver s({3, 0, 0});
  EXPECT_EQ(s.solve(p), Status::kInfeasible);
  p.lb[1] = kInf;  // x >= +inf
  p.ub[1] = kInf;
  EXPECT_EQ(s.solve(p), Status::kInfeasible);
}

TEST(QpInfeasible, ContradictingSidesOfOneRow) {
  Problem p = identity_problem({2, 0, 1});
  p.A_in << 1.0, 1.0;
  p.lb_in << 1.0;
  p.ub_in << 0.5;
  Solver s({2, 0, 1});
  EXPECT_EQ(s.solve(p), Status::kInfeasible);
}

TEST(QpInfeasible, ContradictingInequalities) {
  // x0 + x1 >= 2 and x0 + x1 <= 1 on two different rows: found by the dual.
  Problem p = identity_problem({2, 0, 2});
  p.A_in << 1.0, 1.0, 2.0, 2.0;
  p.lb_in << 2.0, -kInf;
  p.ub_in << kInf, 2.0;
  Solver s({2, 0, 2});
  EXPECT_EQ(s.solve(p), Status::kInfeasible);
  p.ub_in[1] = 4.0;  // now x0 + x1 = 2 is the only point on that line: feasible
  EXPECT_EQ(s.solve(p), Status::kOptimal);
  EXPECT_NEAR(s.x().sum(), 2.0, 1e-14);
}

TEST(QpInfeasible, InconsistentEqualities) {
  Problem p = identity_problem({3, 2, 0});
  p.A_eq << 1.0, 1.0, 0.0, 2.0, 2.0, 0.0;
  p.b_eq << 1.0, 3.0;
  Solver s({3, 2, 0});
  EXPECT_EQ(s.solve(p), Status::kInfeasible);
  p.b_eq[1] = 2.0;  // dependent but consistent
  ASSERT_EQ(s.solve(p), Status::kOptimal);
  EXPECT_NEAR(s.x()[0] + s.x()[1], 1.0, 1e-14);
  EXPECT_LT(testing::kkt_residuals(p, s).worst(), 1e-14);
}

TEST(QpInfeasible, ZeroRowWithPositiveBound) {
  Problem p = identity_problem({2, 0, 1});
  p.lb_in << 1.0;  // 0 >= 1
  Solver s({2, 0, 1});
  EXPECT_EQ(s.solve(p), Status::kInfeasible);
  p.lb_in << -1.0;  // 0 >= -1: always true
  EXPECT_EQ(s.solve(p), Status::kOptimal);
}

TEST(QpInfeasible, EqualityOutsideTheBox) {
  Problem p = identity_problem({2, 1, 0});
  p.A_eq << 1.0, 1.0;
  p.b_eq << 3.0;
  p.lb.setZero();
  p.ub.setOnes();
  Solver s({2, 1, 0});
  EXPECT_EQ(s.solve(p), Status::kInfeasible);
  p.b_eq << 2.0;  // exactly the corner
  ASSERT_EQ(s.solve(p), Status::kOptimal);
  EXPECT_LT((s.x() - Eigen::Vector2d(1.0, 1.0)).norm(), 1e-14);
}

// A row a'x >= c with c beyond the largest value of a'x over a finite box, in a random
// problem that is otherwise feasible. Every one must be reported infeasible.
TEST(QpInfeasible, RandomRowBeyondTheBox) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Solver s({20, 3, 31});
  for (int trial = 0; trial < 1000; ++trial) {
    testing::RandomSpec spec;
    spec.n = std::uniform_int_distribution<int>(1, 20)(rng);
    spec.n_eq = 0;
    spec.n_in = std::uniform_int_distribution<int>(1, 31)(rng);
    spec.bound_probability = 1.0;
    spec.condition = trial % 2 == 0 ? 1e2 : 1e7;
    Problem p = testing::random_feasible(spec, rng);
    const int last = spec.n_in - 1;
    double max_ax = 0.0;
    for (int i = 0; i < spec.n; ++i) {
      max_ax += std::max(p.A_in(last, i) * p.lb[i], p.A_in(last, i) * p.ub[i]);
    }
    const double gap = trial % 3 == 0 ? 1e-6 : unit(rng);
    p.lb_in[last] = max_ax + gap;
    p.ub_in[last] = kInf;
    EXPECT_EQ(s.solve(p), Status::kInfeasible) << "trial " << trial;
    // Switched off, the row leaves a problem built feasible around x_f: it must be solved.
    p.lb_in[last] = -kInf;
    EXPECT_EQ(s.solve(p), Status::kOptimal) << "trial " << trial;
  }
}

TEST(QpInfeasible, InconsistentRedundantEqualitiesInRandomProblems) {
  std::mt19937_64 rng(5);
  Solver s({12, 4, 20});
  for (int trial = 0; trial < 300; ++trial) {
    testing::RandomSpec spec;
    spec.n = 12;
    spec.n_eq = 4;
    spec.n_in = 20;
    Problem p = testing::random_feasible(spec, rng);
    p.A_eq.row(3) = p.A_eq.row(0) - 2.0 * p.A_eq.row(1);
    p.b_eq[3] = p.b_eq[0] - 2.0 * p.b_eq[1] + 1e-3;  // off by a little
    EXPECT_EQ(s.solve(p), Status::kInfeasible) << "trial " << trial;
    p.b_eq[3] -= 1e-3;
    EXPECT_EQ(s.solve(p), Status::kOptimal) << "trial " << trial;
  }
}

TEST(QpInfeasible, BarelyFeasibleIsSolved) {
  // [0, 1]^4 with sum(x) >= 4 - 1e-9: a sliver near the corner.
  Problem p = identity_problem({4, 0, 1});
  p.lb.setZero();
  p.ub.setOnes();
  p.A_in.setOnes();
  p.lb_in << 4.0 - 1e-9;
  Solver s({4, 0, 1});
  ASSERT_EQ(s.solve(p), Status::kOptimal);
  EXPECT_GE(s.x().sum(), 4.0 - 1e-9 - 1e-12);
  EXPECT_LT(testing::kkt_residuals(p, s).worst(), 1e-9);
}

}  // namespace
}  // namespace legd::qp
