#pragma once
// The problem sequences of bench_qp, shared with qp_outputs (the equivalence check).
//   wbc_sequence():    2,000 ticks of a standing quadruped's contact-force distribution.
//   random_sequence(): 100 sequences of 20 perturbed random problems (12 x 20 rows, 24 bounds).
#include <cmath>
#include <random>
#include <vector>

#include "legd/qp/solver.hpp"
#include "qp_test_util.hpp"

namespace legd::qp::bench {

namespace qt = legd::qp::testing;

inline std::vector<legd::qp::Problem> wbc_sequence() {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> normal;
  const qt::WbcSpec spec;
  std::vector<legd::qp::Problem> problems;
  Eigen::Matrix<double, 6, 1> wrench;
  for (int tick = 0; tick < 2000; ++tick) {
    const double phase = 0.01 * tick;
    wrench << 250.0 * std::sin(phase), 120.0 * std::cos(0.7 * phase), spec.mass * 9.81,
        15.0 * std::sin(1.3 * phase), 20.0 * std::cos(phase), 5.0 * std::sin(0.3 * phase);
    for (int i = 0; i < 6; ++i) wrench[i] += 2.0 * normal(rng);
    problems.push_back(qt::wbc_force_distribution(spec, wrench, qt::standing_feet()));
  }
  return problems;
}

inline std::vector<legd::qp::Problem> random_sequence() {
  std::mt19937_64 rng(2);
  std::normal_distribution<double> normal;
  std::vector<legd::qp::Problem> problems;
  for (int sequence = 0; sequence < 100; ++sequence) {
    qt::RandomSpec spec;
    spec.n = 12;
    spec.n_eq = 0;
    spec.n_in = 20;
    spec.bound_probability = 1.0;  // 24 finite bounds
    spec.two_sided_probability = 0.0;
    legd::qp::Problem p = qt::random_feasible(spec, rng);
    for (int tick = 0; tick < 20; ++tick) {
      for (int i = 0; i < spec.n; ++i) p.g[i] += 0.05 * normal(rng);
      for (int i = 0; i < spec.n_in; ++i) {
        const double shift = 0.005 * normal(rng);
        p.lb_in[i] += shift;
        p.ub_in[i] += shift;
      }
      problems.push_back(p);
    }
  }
  return problems;
}

}  // namespace legd::qp::bench
