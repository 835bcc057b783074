// legd::qp on WBC-sized problems: 12 variables, 20 inequality rows, 24 bounds.
//
//   wbc:    a standing quadruped's contact-force distribution (friction pyramid mu = 0.6,
//           10 N minimum normal force, |f| <= 400 N per component) under a desired wrench
//           that sways slowly and asks for more lateral force than friction allows part of
//           the time, plus per-tick noise: a 2,000-tick sequence.
//   random: random strictly convex problems (condition 1e2) of the same size, built around
//           a feasible point with many rows through it: 100 sequences of 20 ticks, each
//           tick a small random perturbation of the previous one.
//
// Cold: every problem from scratch. Warm: the problems in sequence order, each started from
// the previous tick's active set. Google Benchmark reports means; then every solve is timed
// on its own (steady_clock around one solve, many passes over the sequence) and the median
// and 99th percentile printed as FIGURE lines.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <vector>

#include "legd/qp/solver.hpp"
#include "qp_sequences.hpp"

namespace {

using legd::qp::Problem;
using legd::qp::Solver;
using legd::qp::Start;
using legd::qp::Status;
namespace qt = legd::qp::testing;

const legd::qp::Dimensions kDims{12, 0, 20};

using legd::qp::bench::random_sequence;
using legd::qp::bench::wbc_sequence;

const std::vector<Problem>& problems(bool wbc) {
  static const std::vector<Problem> w = wbc_sequence();
  static const std::vector<Problem> r = random_sequence();
  return wbc ? w : r;
}

void run(benchmark::State& state, bool wbc, Start start) {
  const std::vector<Problem>& ps = problems(wbc);
  Solver solver(kDims);
  std::size_t i = 0;
  long iterations = 0;
  for (auto _ : state) {
    const Status s = solver.solve(ps[i], start);
    benchmark::DoNotOptimize(s);
    iterations += solver.iterations();
    i = i + 1 == ps.size() ? 0 : i + 1;
  }
  state.counters["iterations/solve"] =
      benchmark::Counter(static_cast<double>(iterations), benchmark::Counter::kAvgIterations);
}

void BM_WbcCold(benchmark::State& s) { run(s, true, Start::kCold); }
void BM_WbcWarm(benchmark::State& s) { run(s, true, Start::kWarm); }
void BM_RandomCold(benchmark::State& s) { run(s, false, Start::kCold); }
void BM_RandomWarm(benchmark::State& s) { run(s, false, Start::kWarm); }
BENCHMARK(BM_WbcCold);
BENCHMARK(BM_WbcWarm);
BENCHMARK(BM_RandomCold);
BENCHMARK(BM_RandomWarm);

struct Percentiles {
  double median_us = 0.0;
  double p99_us = 0.0;
  // The same over the problems, each problem's time the best of its passes: the cost of
  // the problems themselves with preemption and cache noise of a shared machine removed.
  double best_median_us = 0.0;
  double best_p99_us = 0.0;
  double mean_iterations = 0.0;
  double mean_active = 0.0;
  int failures = 0;
};

Percentiles measure(bool wbc, Start start, int passes) {
  using Clock = std::chrono::steady_clock;
  const std::vector<Problem>& ps = problems(wbc);
  Solver solver(kDims);
  std::vector<double> samples;
  samples.reserve(ps.size() * static_cast<std::size_t>(passes));
  std::vector<double> best(ps.size(), 1e300);
  Percentiles out;
  long iterations = 0;
  long active = 0;
  for (int pass = 0; pass < passes; ++pass) {
    for (std::size_t k = 0; k < ps.size(); ++k) {
      const Problem& p = ps[k];
      const auto t0 = Clock::now();
      const Status s = solver.solve(p, start);
      const auto t1 = Clock::now();
      benchmark::DoNotOptimize(s);
      out.failures += s == Status::kOptimal ? 0 : 1;
      iterations += solver.iterations();
      active += solver.num_active();
      samples.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      best[k] = std::min(best[k], samples.back());
    }
  }
  std::sort(samples.begin(), samples.end());
  out.median_us = samples[samples.size() / 2];
  out.p99_us = samples[samples.size() * 99 / 100];
  std::sort(best.begin(), best.end());
  out.best_median_us = best[best.size() / 2];
  out.best_p99_us = best[best.size() * 99 / 100];
  out.mean_iterations = static_cast<double>(iterations) / static_cast<double>(samples.size());
  out.mean_active = static_cast<double>(active) / static_cast<double>(samples.size());
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();

  struct Case {
    const char* name;
    bool wbc;
    Start start;
  };
  const Case cases[] = {{"wbc.cold", true, Start::kCold},
                        {"wbc.warm", true, Start::kWarm},
                        {"random.cold", false, Start::kCold},
                        {"random.warm", false, Start::kWarm}};
  constexpr int kPasses = 25;
  for (const Case& c : cases) measure(c.wbc, c.start, 2);  // warm caches and clocks
  for (const Case& c : cases) {
    const Percentiles r = measure(c.wbc, c.start, kPasses);
    std::printf("# qp.%s: %.2f iterations and %.2f active constraints per solve, %d failures; "
                "per-problem best of %d passes: median %.3f us, p99 %.3f us\n",
                c.name, r.mean_iterations, r.mean_active, r.failures, kPasses,
                r.best_median_us, r.best_p99_us);
    std::printf("FIGURE qp.%s.median %.3f us\n", c.name, r.median_us);
    std::printf("FIGURE qp.%s.p99 %.3f us\n", c.name, r.p99_us);
  }
  return 0;
}
