// The shape of the whole-body controller's QP: 12 contact-force variables, 20 inequality
// rows (per stance foot 4 friction-pyramid edges + a minimum normal force), 24 bounds.
#include <gtest/gtest.h>

#include "legd/qp/solver.hpp"
#include "qp_test_util.hpp"

namespace legd::qp {
namespace {

using Wrench = Eigen::Matrix<double, 6, 1>;

double friction_margin(const Eigen::VectorXd& f, double mu, int foot) {
  const double fx = f[3 * foot];
  const double fy = f[3 * foot + 1];
  const double fz = f[3 * foot + 2];
  return std::min({mu * fz - std::abs(fx), mu * fz - std::abs(fy)});
}

TEST(QpWbc, StandingNeedsNoConstraintAndMatchesTheWrench) {
  const testing::WbcSpec spec;
  Wrench w;
  w << 0.0, 0.0, spec.mass * 9.81, 0.0, 0.0, 0.0;
  const Problem p = testing::wbc_force_distribution(spec, w, testing::standing_feet());
  ASSERT_EQ(p.A_in.rows(), 20);
  ASSERT_EQ(p.H.rows(), 12);
  Solver s({12, 0, 20});
  ASSERT_EQ(s.solve(p), Status::kOptimal);
  EXPECT_EQ(s.num_active(), 0);
  const Eigen::VectorXd unconstrained = -p.H.llt().solve(p.g);
  EXPECT_LT((s.x() - unconstrained).norm() / unconstrained.norm(), 1e-9);
  EXPECT_LT(testing::kkt_residuals(p, s).stationarity, 1e-14);
  for (int foot = 0; foot < 4; ++foot) EXPECT_NEAR(s.x()[3 * foot + 2], spec.mass * 9.81 / 4, 1e-2);
}

TEST(QpWbc, TooMuchLateralForceSaturatesTheFrictionPyramid) {
  const testing::WbcSpec spec;
  const double weight = spec.mass * 9.81;
  Wrench w;
  w << 0.9 * weight, 0.0, weight, 0.0, 0.0, 0.0;  // mu = 0.6 cannot give 0.9 g sideways
  const Problem p = testing::wbc_force_distribution(spec, w, testing::standing_feet());
  Solver s({12, 0, 20});
  ASSERT_EQ(s.solve(p), Status::kOptimal);
  EXPECT_LT(testing::kkt_residuals(p, s).worst(), 1e-9);
  const Eigen::VectorXd f = s.x();
  double fx = 0.0;
  double fz = 0.0;
  for (int foot = 0; foot < 4; ++foot) {
    EXPECT_GE(friction_margin(f, spec.mu, foot), -1e-9);
    EXPECT_GE(f[3 * foot + 2], spec.f_min - 1e-9);
    EXPECT_NEAR(f[3 * foot], spec.mu * f[3 * foot + 2], 1e-8);  // each x edge is active
    fx += f[3 * foot];
    fz += f[3 * foot + 2];
  }
  EXPECT_NEAR(fx, spec.mu * fz, 1e-7);
  EXPECT_GE(s.num_active(), 4);
  for (int foot = 0; foot < 4; ++foot) EXPECT_GT(s.y_in()[5 * foot], 0.0);
}

TEST(QpWbc, LiftingAFootWithSwitchedOffRows) {
  // Three-leg stance without resizing: the swing foot's rows get -inf lower sides and its
  // forces the bounds [0, 0].
  const testing::WbcSpec spec;
  Wrench w;
  w << 10.0, -5.0, spec.mass * 9.81, 1.0, -2.0, 0.5;
  Problem p = testing::wbc_force_distribution(spec, w, testing::standing_feet());
  const int swing = 1;
  for (int k = 0; k < 5; ++k) p.lb_in[5 * swing + k] = -kInf;
  for (int k = 0; k < 3; ++k) {
    p.lb[3 * swing + k] = 0.0;
    p.ub[3 * swing + k] = 0.0;
  }
  Solver s({12, 0, 20});
  ASSERT_EQ(s.solve(p), Status::kOptimal);
  EXPECT_LT(testing::kkt_residuals(p, s).worst(), 1e-9);
  EXPECT_LT(s.x().segment<3>(3 * swing).norm(), 1e-12);
  for (int foot = 0; foot < 4; ++foot) {
    if (foot == swing) continue;
    EXPECT_GE(friction_margin(s.x(), spec.mu, foot), -1e-9);
    EXPECT_GE(s.x()[3 * foot + 2], spec.f_min - 1e-9);
  }
}

TEST(QpWbc, WarmStartAcrossLiftOffAndTouchDown) {
  // The warm set of a four-leg stance contains rows that are switched off (-inf) when a
  // foot lifts; they must be skipped, not re-added.
  const testing::WbcSpec spec;
  Wrench w;
  w << 0.8 * spec.mass * 9.81, 0.3 * spec.mass * 9.81, spec.mass * 9.81, 5.0, -5.0, 2.0;
  const Problem stance = testing::wbc_force_distribution(spec, w, testing::standing_feet());
  Problem lifted = stance;
  for (int k = 0; k < 5; ++k) lifted.lb_in[5 * 2 + k] = -kInf;
  for (int k = 0; k < 3; ++k) {
    lifted.lb[3 * 2 + k] = 0.0;
    lifted.ub[3 * 2 + k] = 0.0;
  }
  Solver warm({12, 0, 20});
  Solver cold({12, 0, 20});
  for (int tick = 0; tick < 6; ++tick) {
    const Problem& p = (tick / 2) % 2 == 0 ? stance : lifted;
    ASSERT_EQ(warm.solve(p, Start::kWarm), Status::kOptimal) << "tick " << tick;
    ASSERT_EQ(cold.solve(p, Start::kCold), Status::kOptimal) << "tick " << tick;
    EXPECT_FALSE(warm.warm_start_fell_back()) << "tick " << tick;
    EXPECT_LT((warm.x() - cold.x()).norm(), 1e-9 * (1.0 + cold.x().norm())) << "tick " << tick;
    EXPECT_LT(testing::kkt_residuals(p, warm).worst(), 1e-9) << "tick " << tick;
  }
}

TEST(QpWbc, PullingUpIsInfeasibleOnlyWhenForcesCannotFollow) {
  // Asking for an upward pull: unilateral contact cannot pull, but the QP is a least-squares
  // fit, so it stays feasible with every normal force at its minimum.
  const testing::WbcSpec spec;
  Wrench w;
  w << 0.0, 0.0, -100.0, 0.0, 0.0, 0.0;
  Problem p = testing::wbc_force_distribution(spec, w, testing::standing_feet());
  Solver s({12, 0, 20});
  ASSERT_EQ(s.solve(p), Status::kOptimal);
  for (int foot = 0; foot < 4; ++foot) EXPECT_NEAR(s.x()[3 * foot + 2], spec.f_min, 1e-9);
  // A minimum normal force above the bound on that component: infeasible.
  p.lb_in[4] = spec.f_max + 1.0;
  EXPECT_EQ(s.solve(p), Status::kInfeasible);
}

}  // namespace
}  // namespace legd::qp
