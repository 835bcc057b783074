// Agreement with brute force on small problems (n <= 4, at most 6 one-sided constraints
// counting bounds): every subset of constraints is tried as the active set, its
// equality-constrained KKT system solved directly, and the point kept that is primal and
// dual feasible. Strict convexity makes that point unique; if no subset yields one, the
// problem is infeasible (an optimum, when it exists, has a linearly independent active set).
#include <gtest/gtest.h>

#include <cstdio>
#include <optional>
#include <random>
#include <vector>

#include "legd/qp/solver.hpp"
#include "qp_test_util.hpp"

namespace legd::qp {
namespace {

struct Row {
  Eigen::VectorXd a;  // a'x >= b
  double b;
};

std::vector<Row> one_sided_rows(const Problem& p) {
  std::vector<Row> rows;
  const int n = static_cast<int>(p.H.rows());
  for (Eigen::Index i = 0; i < p.A_in.rows(); ++i) {
    if (std::isfinite(p.lb_in[i])) rows.push_back({p.A_in.row(i).transpose(), p.lb_in[i]});
    if (std::isfinite(p.ub_in[i])) rows.push_back({-p.A_in.row(i).transpose(), -p.ub_in[i]});
  }
  for (int i = 0; i < n; ++i) {
    const Eigen::VectorXd e = Eigen::VectorXd::Unit(n, i);
    if (std::isfinite(p.lb[i])) rows.push_back({e, p.lb[i]});
    if (std::isfinite(p.ub[i])) rows.push_back({-e, -p.ub[i]});
  }
  return rows;
}

std::optional<Eigen::VectorXd> brute_force(const Problem& p) {
  const int n = static_cast<int>(p.H.rows());
  const int n_eq = static_cast<int>(p.A_eq.rows());
  const std::vector<Row> rows = one_sided_rows(p);
  const int m = static_cast<int>(rows.size());
  std::optional<Eigen::VectorXd> best;
  for (unsigned mask = 0; mask < (1u << m); ++mask) {
    std::vector<int> set;
    for (int i = 0; i < m; ++i) {
      if ((mask & (1u << i)) != 0) set.push_back(i);
    }
    const int k = n_eq + static_cast<int>(set.size());
    if (k > n) continue;
    Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(n + k, n + k);
    Eigen::VectorXd rhs(n + k);
    kkt.topLeftCorner(n, n) = p.H;
    rhs.head(n) = -p.g;
    for (int r = 0; r < n_eq; ++r) {
      kkt.block(0, n + r, n, 1) = -p.A_eq.row(r).transpose();
      kkt.block(n + r, 0, 1, n) = p.A_eq.row(r);
      rhs[n + r] = p.b_eq[r];
    }
    for (int s = 0; s < static_cast<int>(set.size()); ++s) {
      const Row& row = rows[static_cast<std::size_t>(set[static_cast<std::size_t>(s)])];
      kkt.block(0, n + n_eq + s, n, 1) = -row.a;
      kkt.block(n + n_eq + s, 0, 1, n) = row.a.transpose();
      rhs[n + n_eq + s] = row.b;
    }
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(kkt);
    if (lu.rank() < n + k) continue;  // dependent normals: another subset covers it
    const Eigen::VectorXd sol = lu.solve(rhs);
    const Eigen::VectorXd x = sol.head(n);
    bool ok = true;
    for (int s = 0; s < static_cast<int>(set.size()) && ok; ++s) {
      ok = sol[n + n_eq + s] >= -1e-10;
    }
    for (const Row& row : rows) ok = ok && row.a.dot(x) >= row.b - 1e-10;
    if (n_eq > 0) ok = ok && (p.A_eq * x - p.b_eq).cwiseAbs().maxCoeff() < 1e-10;
    if (!ok) continue;
    if (best) {
      EXPECT_LT((*best - x).norm(), 1e-8) << "two distinct KKT points: brute force broken";
    } else {
      best = x;
    }
  }
  return best;
}

TEST(QpBruteForce, AgreesOnSmallRandomProblems) {
  std::mt19937_64 rng(4);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Solver s({4, 2, 6});
  int feasible = 0;
  int infeasible = 0;
  int max_active = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const int n = std::uniform_int_distribution<int>(1, 4)(rng);
    const int n_eq = std::uniform_int_distribution<int>(0, std::min(n - 1, 1))(rng);
    const int n_bounds = std::uniform_int_distribution<int>(0, std::min(n, 3))(rng);
    const int n_in = std::uniform_int_distribution<int>(0, 6 - n_bounds)(rng);
    Problem p({n, n_eq, n_in});
    p.H = testing::random_spd(n, trial % 4 == 0 ? 1e4 : 10.0, rng);
    for (int i = 0; i < n; ++i) p.g[i] = 3.0 * normal(rng);
    for (int r = 0; r < n_eq; ++r) {
      for (int c = 0; c < n; ++c) p.A_eq(r, c) = normal(rng);
      p.b_eq[r] = normal(rng);
    }
    // Random right-hand sides (not built around a feasible point): some are infeasible.
    for (int r = 0; r < n_in; ++r) {
      for (int c = 0; c < n; ++c) p.A_in(r, c) = normal(rng);
      if (unit(rng) < 0.5) {
        p.lb_in[r] = normal(rng);
      } else {
        p.ub_in[r] = normal(rng);
      }
    }
    for (int b = 0; b < n_bounds; ++b) {
      const int i = b % n;
      if (unit(rng) < 0.5 && std::isinf(p.lb[i])) {
        p.lb[i] = normal(rng);
      } else if (std::isinf(p.ub[i])) {
        p.ub[i] = std::isfinite(p.lb[i]) ? p.lb[i] + unit(rng) : normal(rng);
      }
    }
    const std::optional<Eigen::VectorXd> expected = brute_force(p);
    const Status status = s.solve(p);
    if (expected) {
      ++feasible;
      ASSERT_EQ(status, Status::kOptimal) << "trial " << trial;
      EXPECT_LT((s.x() - *expected).norm() / (1.0 + expected->norm()), 1e-9) << "trial " << trial;
      EXPECT_LT(testing::kkt_residuals(p, s).worst(), 1e-9) << "trial " << trial;
      max_active = std::max(max_active, s.num_active());
    } else {
      ++infeasible;
      EXPECT_EQ(status, Status::kInfeasible) << "trial " << trial;
    }
  }
  std::printf("brute force: %d feasible, %d infeasible, up to %d active\n", feasible, infeasible,
              max_active);
  EXPECT_GT(feasible, 1000);
  EXPECT_GT(infeasible, 100);  // both verdicts are exercised
}

}  // namespace
}  // namespace legd::qp
