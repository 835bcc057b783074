// solve() makes no heap allocation, on every path: cold, warm, infeasible, not convex,
// invalid input, iteration cap, degenerate.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "legd/qp/solver.hpp"
#include "legd/testing/alloc_counter.hpp"
#include "qp_test_util.hpp"

namespace legd::qp {
namespace {

using legd::testing::AllocationCounter;

TEST(QpAllocation, SolveNeverAllocates) {
  std::mt19937_64 rng(6);
  std::vector<Problem> problems;
  for (int i = 0; i < 50; ++i) {
    testing::RandomSpec spec;
    spec.n = 12;
    spec.n_eq = i % 4 == 0 ? 2 : 0;
    spec.n_in = 20;
    spec.condition = i % 5 == 0 ? 1e8 : 1e2;  // also takes the refinement path
    problems.push_back(testing::random_feasible(spec, rng));
  }
  Problem infeasible = problems[1];
  infeasible.lb_in[0] = 1e6;
  infeasible.A_in.row(1) = infeasible.A_in.row(0);
  infeasible.ub_in[1] = 0.0;
  Problem not_convex = problems[2];
  not_convex.H(0, 0) = -1.0;
  Problem nan = problems[3];
  nan.g[2] = std::numeric_limits<double>::quiet_NaN();
  Problem degenerate = problems[4];
  degenerate.A_in.row(5) = degenerate.A_in.row(4);
  degenerate.lb_in[5] = degenerate.lb_in[4];
  const Problem wbc = testing::wbc_force_distribution(
      {}, (Eigen::Matrix<double, 6, 1>() << 200, 0, 294, 0, 10, 0).finished(),
      testing::standing_feet());

  Solver s({12, 2, 20});
  Settings capped;
  capped.max_iterations = 1;
  Solver s_capped({12, 2, 20}, capped);
  int optimal = 0;
  {
    AllocationCounter counter;
    for (const Problem& p : problems) {
      optimal += s.solve(p, Start::kCold) == Status::kOptimal ? 1 : 0;
      optimal += s.solve(p, Start::kWarm) == Status::kOptimal ? 1 : 0;
      optimal += s.solve(p, Start::kWarm) == Status::kOptimal ? 1 : 0;
    }
    EXPECT_EQ(s.solve(infeasible, Start::kWarm), Status::kInfeasible);
    EXPECT_EQ(s.solve(not_convex), Status::kNotConvex);
    EXPECT_EQ(s.solve(nan), Status::kInvalidInput);
    EXPECT_EQ(s.solve(degenerate), Status::kOptimal);
    EXPECT_EQ(s.solve(wbc), Status::kOptimal);
    EXPECT_EQ(s.solve(wbc, Start::kWarm), Status::kOptimal);
    EXPECT_EQ(s_capped.solve(problems[0]), Status::kMaxIterations);
    // Reading the results does not copy either.
    double sum = s.x().sum() + s.y_in().sum() + s.y_bound().sum() + s.y_eq().size();
    for (int i = 0; i < s.num_active(); ++i) sum += s.active(i).index;
    EXPECT_TRUE(std::isfinite(sum));
    EXPECT_EQ(counter.allocations(), 0u);
    EXPECT_EQ(counter.deallocations(), 0u);
  }
  EXPECT_EQ(optimal, 150);
}

}  // namespace
}  // namespace legd::qp
