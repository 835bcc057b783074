// Warm start: on sequences of slowly changing problems it gives the same answer as a cold
// start and needs fewer active-set iterations on average (counts are deterministic).
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "legd/qp/solver.hpp"
#include "qp_test_util.hpp"

namespace legd::qp {
namespace {

struct Totals {
  long cold_iterations = 0;
  long warm_iterations = 0;
  long warm_added = 0;
  long fell_back = 0;
  long solves = 0;
  double worst_difference = 0.0;
};

void compare(const Problem& p, Solver& cold, Solver& warm, Totals& t, int step) {
  const Status sc = cold.solve(p, Start::kCold);
  const Status sw = warm.solve(p, Start::kWarm);
  ASSERT_EQ(sc, Status::kOptimal) << "step " << step;
  ASSERT_EQ(sw, Status::kOptimal) << "step " << step;
  const double diff = (cold.x() - warm.x()).norm() / (1.0 + cold.x().norm());
  t.worst_difference = std::max(t.worst_difference, diff);
  EXPECT_LT(diff, 1e-9) << "step " << step;
  EXPECT_LT(testing::kkt_residuals(p, warm).worst(), 1e-9) << "step " << step;
  t.cold_iterations += cold.iterations();
  t.warm_iterations += warm.iterations();
  t.warm_added += warm.warm_start_added();
  t.fell_back += warm.warm_start_fell_back() ? 1 : 0;
  ++t.solves;
}

void report(const char* name, const Totals& t) {
  std::printf("%s: %ld solves, mean iterations cold %.2f warm %.2f (+%.2f re-added), "
              "%ld fallbacks, worst |x_warm - x_cold| %.1e\n",
              name, t.solves, static_cast<double>(t.cold_iterations) / t.solves,
              static_cast<double>(t.warm_iterations) / t.solves,
              static_cast<double>(t.warm_added) / t.solves, t.fell_back, t.worst_difference);
}

TEST(QpWarmStart, RandomPerturbedSequences) {
  std::mt19937_64 rng(2);
  std::normal_distribution<double> normal;
  Solver cold({12, 2, 20});
  Solver warm({12, 2, 20});
  Totals t;
  for (int sequence = 0; sequence < 200; ++sequence) {
    testing::RandomSpec spec;
    spec.n = 12;
    spec.n_eq = sequence % 3 == 0 ? 2 : 0;
    spec.n_in = 20;
    const Problem base = testing::random_feasible(spec, rng);
    Problem p = base;
    warm.reset_warm_start();
    for (int step = 0; step < 25; ++step) {
      // A random walk of the data: gradient, right-hand sides and Hessian drift.
      for (int i = 0; i < spec.n; ++i) p.g[i] += 0.05 * normal(rng);
      for (int i = 0; i < spec.n_in; ++i) {
        const double shift = 0.005 * normal(rng);
        p.lb_in[i] += shift;
        p.ub_in[i] += shift;
      }
      Eigen::MatrixXd e = 0.01 * testing::random_spd(spec.n, 10.0, rng);
      p.H = base.H + (step % 5) * e;
      compare(p, cold, warm, t, step);
    }
  }
  report("random sequences", t);
  EXPECT_GT(t.cold_iterations, 5 * t.solves);  // the problems do have binding constraints
  EXPECT_LT(2 * t.warm_iterations, t.cold_iterations);
  EXPECT_LT(t.fell_back, t.solves / 100);
}

TEST(QpWarmStart, ForceDistributionSequence) {
  // A standing robot's force distribution with a wrench that sways from side to side and
  // asks for more lateral force than friction allows part of the time.
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal;
  const testing::WbcSpec spec;
  Solver cold({12, 0, 20});
  Solver warm({12, 0, 20});
  Totals t;
  Eigen::Matrix<double, 6, 1> wrench;
  for (int step = 0; step < 2000; ++step) {
    const double phase = 0.01 * step;
    wrench << 250.0 * std::sin(phase), 120.0 * std::cos(0.7 * phase), spec.mass * 9.81,
        15.0 * std::sin(1.3 * phase), 20.0 * std::cos(phase), 5.0 * std::sin(0.3 * phase);
    for (int i = 0; i < 6; ++i) wrench[i] += 2.0 * normal(rng);
    const Problem p = testing::wbc_force_distribution(spec, wrench, testing::standing_feet());
    compare(p, cold, warm, t, step);
  }
  report("force distribution", t);
  EXPECT_GT(t.cold_iterations, 2 * t.solves);
  EXPECT_LT(2 * t.warm_iterations, t.cold_iterations);
  EXPECT_EQ(t.fell_back, 0);
}

TEST(QpWarmStart, LargeJumpsStillAgree) {
  // Unrelated consecutive problems of one size: the warm set is mostly wrong; answers must
  // still agree (negative multipliers dropped, violated constraints added).
  std::mt19937_64 rng(11);
  Solver cold({10, 1, 15});
  Solver warm({10, 1, 15});
  Totals t;
  for (int step = 0; step < 500; ++step) {
    testing::RandomSpec spec;
    spec.n = 10;
    spec.n_eq = 1;
    spec.n_in = 15;
    spec.condition = step % 2 == 0 ? 1e2 : 1e6;
    compare(testing::random_feasible(spec, rng), cold, warm, t, step);
  }
  report("unrelated problems", t);
  EXPECT_EQ(t.fell_back, 0);
}

TEST(QpWarmStart, InteriorShortcutAgreesAcrossTheBoundary) {
  // A warm start after a solve with nothing active may return the unconstrained minimiser
  // at once (docs/qp.md, "Interior shortcut"). Move that minimiser from deep inside a row
  // and a bound, through the shortcut's margin, to outside and back: the warm answer must
  // be the cold one on every step, also where the slack is below or near the margin.
  std::mt19937_64 rng(5);
  const Eigen::MatrixXd h = testing::random_spd(3, 1e3, rng);
  Solver cold({3, 0, 1});
  Solver warm({3, 0, 1});
  Totals t;
  Problem p({3, 0, 1});
  p.H = h;
  p.A_in << 1.0, -2.0, 0.5;
  p.lb_in[0] = -1.0;
  p.ub_in[0] = 1.0;
  p.lb.setConstant(-0.8);
  p.ub.setConstant(0.8);
  const Eigen::Vector3d direction(0.3, -0.9, 0.2);
  int step = 0;
  for (int pass = 0; pass < 2; ++pass) {
    for (int i = -400; i <= 400; ++i, ++step) {
      const double s = (pass == 0 ? i : -i) * 2.5e-3;  // 0 .. +-1 and back, fine steps
      const Eigen::Vector3d x_free = s * direction;
      p.g = -(h.selfadjointView<Eigen::Lower>() * x_free);
      compare(p, cold, warm, t, step);
    }
  }
  // The row binds for |s| > 1/2.2 (a.x = 2.2 s), a bound for |s| > 0.8/0.9: part of the
  // path is outside, and it crosses the margin four times.
  EXPECT_GT(t.cold_iterations, 0);
  EXPECT_EQ(t.fell_back, 0);
}

TEST(QpWarmStart, NoWarmStartAcrossSizesOrAfterFailure) {
  Solver s({4, 0, 2});
  Problem a({2, 0, 0});
  a.H.setIdentity();
  a.g << -2.0, -2.0;
  a.ub.setOnes();
  ASSERT_EQ(s.solve(a, Start::kWarm), Status::kOptimal);
  ASSERT_EQ(s.solve(a, Start::kWarm), Status::kOptimal);
  EXPECT_EQ(s.warm_start_added(), 2);
  EXPECT_EQ(s.iterations(), 0);  // the warm set was exactly right
  Problem b({3, 0, 0});
  b.H.setIdentity();
  b.ub.setOnes();
  b.g << -2.0, -2.0, -2.0;
  ASSERT_EQ(s.solve(b, Start::kWarm), Status::kOptimal);
  EXPECT_EQ(s.warm_start_added(), 0);  // other dimensions: cold
  b.lb[0] = 2.0;  // infeasible
  EXPECT_EQ(s.solve(b, Start::kWarm), Status::kInfeasible);
  b.lb[0] = -kInf;
  ASSERT_EQ(s.solve(b, Start::kWarm), Status::kOptimal);
  EXPECT_EQ(s.warm_start_added(), 0);  // nothing kept from a failed solve
}

}  // namespace
}  // namespace legd::qp
