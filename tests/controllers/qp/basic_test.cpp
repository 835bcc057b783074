// Small problems whose answer is known by hand, and the status of each kind of bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "legd/qp/solver.hpp"
#include "qp_test_util.hpp"

namespace legd::qp {
namespace {

TEST(QpBasic, UnconstrainedIsTheNewtonStep) {
  Problem p({2, 0, 0});
  p.H << 2.0, 0.5, 0.5, 1.0;
  p.g << -1.0, 3.0;
  Solver s({2, 0, 0});
  ASSERT_EQ(s.solve(p), Status::kOptimal);
  const Eigen::Vector2d expected = -p.H.inverse() * p.g;
  EXPECT_LT((s.x() - expected).norm(), 1e-14);
  EXPECT_EQ(s.num_active(), 0);
  EXPECT_EQ(s.iterations(), 0);
  EXPECT_NEAR(s.objective(), 0.5 * expected.dot(p.H * expected) + p.g.dot(expected), 1e-14);
}

TEST(QpBasic, ProjectionOntoABox) {
  // min 1/2 |x - c|^2 on [0, 1]^3: the clamp of c, with multipliers c - x... sign-checked.
  Problem p({3, 0, 0});
  p.H.setIdentity();
  const Eigen::Vector3d c(2.0, -0.5, 0.25);
  p.g = -c;
  p.lb.setZero();
  p.ub.setOnes();
  Solver s({3, 0, 0});
  ASSERT_EQ(s.solve(p), Status::kOptimal);
  EXPECT_LT((s.x() - Eigen::Vector3d(1.0, 0.0, 0.25)).norm(), 1e-15);
  // H x + g = y_b: y_b = x - c = (-1, 0.5, 0): upper side active (< 0), lower side (> 0).
  EXPECT_NEAR(s.y_bound()[0], -1.0, 1e-15);
  EXPECT_NEAR(s.y_bound()[1], 0.5, 1e-15);
  EXPECT_EQ(s.y_bound()[2], 0.0);
  ASSERT_EQ(s.num_active(), 2);
  EXPECT_EQ(s.iterations(), 2);
}

TEST(QpBasic, EqualityAndInequality) {
  // min x0^2 + x1^2  s.t.  x0 + x1 = 1,  x0 - x1 >= 0.5  ->  x = (0.75, 0.25).
  Problem p({2, 1, 1});
  p.H = 2.0 * Eigen::Matrix2d::Identity();
  p.A_eq << 1.0, 1.0;
  p.b_eq << 1.0;
  p.A_in << 1.0, -1.0;
  p.lb_in << 0.5;
  Solver s({2, 1, 1});
  ASSERT_EQ(s.solve(p), Status::kOptimal);
  EXPECT_LT((s.x() - Eigen::Vector2d(0.75, 0.25)).norm(), 1e-15);
  EXPECT_NEAR(s.y_eq()[0], 1.0, 1e-14);
  EXPECT_NEAR(s.y_in()[0], 0.5, 1e-14);
  EXPECT_LT(testing::kkt_residuals(p, s).worst(), 1e-15);
  ASSERT_EQ(s.num_active(), 2);
  EXPECT_EQ(s.active(0), (ActiveConstraint{ConstraintKind::kEquality, 0, false}));
  EXPECT_EQ(s.active(1), (ActiveConstraint{ConstraintKind::kInequality, 0, false}));
}

TEST(QpBasic, UpperSideOfATwoSidedRow) {
  // min 1/2|x - (3, 3)|^2  s.t.  -1 <= x0 + x1 <= 2  ->  x = (1, 1), y_in = -2.
  Problem p({2, 0, 1});
  p.H.setIdentity();
  p.g << -3.0, -3.0;
  p.A_in << 1.0, 1.0;
  p.lb_in << -1.0;
  p.ub_in << 2.0;
  Solver s({2, 0, 1});
  ASSERT_EQ(s.solve(p), Status::kOptimal);
  EXPECT_LT((s.x() - Eigen::Vector2d(1.0, 1.0)).norm(), 1e-15);
  EXPECT_NEAR(s.y_in()[0], -2.0, 1e-14);
  EXPECT_EQ(s.active(0), (ActiveConstraint{ConstraintKind::kInequality, 0, true}));
}

TEST(QpBasic, EqualBoundsFixAVariable) {
  Problem p({2, 0, 0});
  p.H.setIdentity();
  p.g << 1.0, 1.0;
  p.lb << 0.3, -kInf;
  p.ub << 0.3, kInf;
  Solver s({2, 0, 0});
  ASSERT_EQ(s.solve(p), Status::kOptimal);
  EXPECT_NEAR(s.x()[0], 0.3, 1e-15);
  EXPECT_NEAR(s.x()[1], -1.0, 1e-15);
  EXPECT_NEAR(s.y_bound()[0], 1.3, 1e-15);
}

TEST(QpBasic, SmallerProblemThanCapacity) {
  Problem p({2, 0, 1});
  p.H.setIdentity();
  p.g << -3.0, -3.0;
  p.A_in << 1.0, 1.0;
  p.ub_in << 2.0;
  Solver s({12, 4, 20});
  ASSERT_EQ(s.solve(p), Status::kOptimal);
  EXPECT_LT((s.x() - Eigen::Vector2d(1.0, 1.0)).norm(), 1e-15);
  EXPECT_EQ(s.x().size(), 2);
  EXPECT_EQ(s.y_in().size(), 1);
}

TEST(QpBasic, NonPositiveDefiniteHessianIsNotConvex) {
  Problem p({2, 0, 0});
  p.H << 1.0, 2.0, 2.0, 1.0;  // eigenvalues 3 and -1
  Solver s({2, 0, 0});
  EXPECT_EQ(s.solve(p), Status::kNotConvex);
  p.H << 1.0, 1.0, 1.0, 1.0;  // singular
  EXPECT_EQ(s.solve(p), Status::kNotConvex);
  p.H.setZero();
  EXPECT_EQ(s.solve(p), Status::kNotConvex);
  p.H << 1.0, 0.0, 0.0, -1e-300;
  EXPECT_EQ(s.solve(p), Status::kNotConvex);
}

TEST(QpBasic, NanAnywhereIsInvalidInput) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Problem base({2, 1, 1});
  base.H.setIdentity();
  base.A_eq << 1.0, 1.0;
  base.A_in << 1.0, 0.0;
  Solver s({2, 1, 1});
  ASSERT_EQ(s.solve(base), Status::kOptimal);
  for (int which = 0; which < 8; ++which) {
    Problem p = base;
    switch (which) {
      case 0: p.H(1, 0) = nan; break;
      case 1: p.g[0] = nan; break;
      case 2: p.A_eq(0, 1) = nan; break;
      case 3: p.b_eq[0] = nan; break;
      case 4: p.A_in(0, 0) = nan; break;
      case 5: p.lb_in[0] = nan; break;
      case 6: p.ub[1] = nan; break;
      case 7: p.g[1] = std::numeric_limits<double>::infinity(); break;
    }
    EXPECT_EQ(s.solve(p), Status::kInvalidInput) << "case " << which;
  }
}

TEST(QpBasic, MismatchedOrTooLargeSizesAreInvalidInput) {
  Solver s({2, 1, 1});
  Problem too_big({3, 0, 0});
  too_big.H.setIdentity();
  EXPECT_EQ(s.solve(too_big), Status::kInvalidInput);
  Problem p({2, 0, 1});
  p.H.setIdentity();
  p.lb_in.resize(2);
  EXPECT_EQ(s.solve(p), Status::kInvalidInput);
  Problem empty({0, 0, 0});
  EXPECT_EQ(s.solve(empty), Status::kInvalidInput);
}

TEST(QpBasic, IterationCapIsReported) {
  Problem p({3, 0, 0});
  p.H.setIdentity();
  p.g << -2.0, -2.0, -2.0;
  p.ub.setOnes();  // three bounds to add
  Settings settings;
  settings.max_iterations = 2;
  Solver s({3, 0, 0}, settings);
  EXPECT_EQ(s.solve(p), Status::kMaxIterations);
  EXPECT_EQ(s.iterations(), 2);
  settings.max_iterations = 3;
  s.set_settings(settings);
  EXPECT_EQ(s.solve(p), Status::kOptimal);
}

TEST(QpBasic, StatusNames) {
  EXPECT_EQ(to_string(Status::kOptimal), "optimal");
  EXPECT_EQ(to_string(Status::kInfeasible), "infeasible");
  EXPECT_EQ(to_string(Status::kMaxIterations), "max_iterations");
  EXPECT_EQ(to_string(Status::kNotConvex), "not_convex");
  EXPECT_EQ(to_string(Status::kInvalidInput), "invalid_input");
  EXPECT_EQ(to_string(Status::kNumericalFailure), "numerical_failure");
}

}  // namespace
}  // namespace legd::qp
