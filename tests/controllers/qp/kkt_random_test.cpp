// KKT residuals on thousands of seeded random problems: general ones, ill-conditioned
// Hessians (condition number 1e8), and degenerate ones (duplicated rows, redundant
// equalities, more constraints active at the solution than there are variables).
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "legd/qp/solver.hpp"
#include "qp_test_util.hpp"

namespace legd::qp {
namespace {

using testing::Kkt;
using testing::kkt_residuals;
using testing::random_feasible;
using testing::RandomSpec;

constexpr double kKktTolerance = 1e-9;
const Dimensions kCapacity{20, 8, 40};

struct Worst {
  Kkt kkt;
  int active = 0;
  int relaxed = 0;  // solves that accepted a constraint at the rounding level
  void update(const Kkt& k, int num_active) {
    kkt.stationarity = std::max(kkt.stationarity, k.stationarity);
    kkt.primal = std::max(kkt.primal, k.primal);
    kkt.dual = std::max(kkt.dual, k.dual);
    kkt.complementarity = std::max(kkt.complementarity, k.complementarity);
    active = std::max(active, num_active);
  }
  void print(const char* name) const {
    std::printf("%s: worst stationarity %.2e primal %.2e dual %.2e complementarity %.2e, "
                "up to %d active, %d solves with a relaxed constraint\n",
                name, kkt.stationarity, kkt.primal, kkt.dual, kkt.complementarity, active,
                relaxed);
  }
};

RandomSpec random_spec(std::mt19937_64& rng, double condition) {
  std::uniform_int_distribution<int> n_dist(1, 20);
  RandomSpec spec;
  spec.n = n_dist(rng);
  spec.n_eq = std::uniform_int_distribution<int>(0, std::min(3, spec.n - 1))(rng);
  spec.n_in = std::uniform_int_distribution<int>(0, 30)(rng);
  spec.condition = condition;
  return spec;
}

void expect_kkt(const Problem& p, Solver& s, Worst& worst, int trial) {
  ASSERT_EQ(s.solve(p), Status::kOptimal) << "trial " << trial;
  const Kkt k = kkt_residuals(p, s);
  worst.update(k, s.num_active());
  worst.relaxed += s.relaxed_constraints() > 0 ? 1 : 0;
  EXPECT_LT(k.stationarity, kKktTolerance) << "trial " << trial;
  EXPECT_LT(k.primal, kKktTolerance) << "trial " << trial;
  EXPECT_LT(k.dual, kKktTolerance) << "trial " << trial;
  EXPECT_LT(k.complementarity, kKktTolerance) << "trial " << trial;
}

TEST(QpKkt, RandomProblems) {
  std::mt19937_64 rng(20261213);
  Solver s(kCapacity);
  Worst worst;
  for (int trial = 0; trial < 3000; ++trial) {
    const Problem p = random_feasible(random_spec(rng, 1e2), rng);
    expect_kkt(p, s, worst, trial);
  }
  worst.print("random");
  EXPECT_GT(worst.active, 15);  // the generator does make constraints bind
}

TEST(QpKkt, IllConditionedHessian) {
  std::mt19937_64 rng(8);
  Solver s(kCapacity);
  Worst worst;
  for (int trial = 0; trial < 1000; ++trial) {
    RandomSpec spec = random_spec(rng, 1e8);
    spec.n = std::max(spec.n, 4);
    spec.n_eq = std::min(spec.n_eq, spec.n - 1);
    const Problem p = random_feasible(spec, rng);
    expect_kkt(p, s, worst, trial);
  }
  worst.print("condition 1e8");
  // This set reaches degenerate vertices where a constraint's violation is below the
  // rounding of the infeasibility proof: the relaxation path is exercised, not dead code.
  EXPECT_GT(worst.relaxed, 0);
}

TEST(QpKkt, DuplicatedRowsAndRedundantEqualities) {
  std::mt19937_64 rng(1983);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Solver s(kCapacity);
  Worst worst;
  for (int trial = 0; trial < 1000; ++trial) {
    RandomSpec spec = random_spec(rng, trial % 2 == 0 ? 1e2 : 1e6);
    spec.n = std::max(spec.n, 3);
    spec.n_eq = std::min(spec.n - 1, 2) + 2;  // two more rows: redundant combinations
    spec.n_in = std::max(spec.n_in, 4);
    Problem p = random_feasible(spec, rng);
    // Equalities 0.. are independent; the last two are combinations of the first ones
    // with consistent right-hand sides.
    const int independent = spec.n_eq - 2;
    p.A_eq.row(independent).setZero();
    p.b_eq[independent] = 0.0;
    for (int r = 0; r < independent; ++r) {
      const double w = unit(rng) - 0.5;
      p.A_eq.row(independent) += w * p.A_eq.row(r);
      p.b_eq[independent] += w * p.b_eq[r];
    }
    if (independent > 0) {
      p.A_eq.row(independent + 1) = -3.0 * p.A_eq.row(0);
      p.b_eq[independent + 1] = -3.0 * p.b_eq[0];
    } else {
      p.A_eq.row(independent + 1).setZero();  // a zero row with b = 0: harmless
      p.b_eq[independent + 1] = 0.0;
    }
    // Duplicated inequality rows: an exact copy, and a positively scaled copy.
    p.A_in.row(1) = p.A_in.row(0);
    p.lb_in[1] = p.lb_in[0];
    p.ub_in[1] = p.ub_in[0];
    p.A_in.row(3) = 2.5 * p.A_in.row(2);
    p.lb_in[3] = 2.5 * p.lb_in[2];
    p.ub_in[3] = 2.5 * p.ub_in[2];
    expect_kkt(p, s, worst, trial);
  }
  worst.print("duplicated/redundant");
}

TEST(QpKkt, MoreActiveConstraintsThanVariables) {
  // Construct the solution: k > n rows pass through x*, multipliers y >= 0 on some of
  // them (zero on others: weakly active), g = A'y - H x*. Then x* is the unique optimum.
  std::mt19937_64 rng(37);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Solver s(kCapacity);
  Worst worst;
  double worst_error = 0.0;
  for (int trial = 0; trial < 1000; ++trial) {
    const int n = std::uniform_int_distribution<int>(2, 12)(rng);
    const int through = n + std::uniform_int_distribution<int>(1, 6)(rng);
    const int others = std::uniform_int_distribution<int>(0, 10)(rng);
    Problem p({n, 0, through + others});
    p.H = testing::random_spd(n, trial % 3 == 0 ? 1e6 : 10.0, rng);
    Eigen::VectorXd x_star(n);
    for (int i = 0; i < n; ++i) x_star[i] = normal(rng);
    Eigen::VectorXd y = Eigen::VectorXd::Zero(through + others);
    for (int r = 0; r < through + others; ++r) {
      for (int c = 0; c < n; ++c) p.A_in(r, c) = normal(rng);
      const double ax = p.A_in.row(r).dot(x_star);
      if (r < through) {
        p.lb_in[r] = ax;
        y[r] = unit(rng) < 0.3 ? 0.0 : unit(rng);
      } else {
        p.lb_in[r] = ax - 0.1 - unit(rng);
      }
    }
    // Half of the variables also sit on a bound.
    Eigen::VectorXd y_b = Eigen::VectorXd::Zero(n);
    for (int i = 0; i < n; i += 2) {
      p.ub[i] = x_star[i];
      y_b[i] = -unit(rng);
    }
    p.g = p.A_in.transpose() * y + y_b - p.H * x_star;
    expect_kkt(p, s, worst, trial);
    const double error = (s.x() - x_star).norm() / (1.0 + x_star.norm());
    worst_error = std::max(worst_error, error);
    EXPECT_LT(error, trial % 3 == 0 ? 1e-7 : 1e-10) << "trial " << trial;
  }
  worst.print("many active");
  std::printf("many active: worst |x - x*| / (1 + |x*|) = %.2e\n", worst_error);
}

}  // namespace
}  // namespace legd::qp
