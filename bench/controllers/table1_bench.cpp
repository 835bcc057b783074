// Table 1 of Xin et al. 2020, both controllers side by side in one run: the time of one
// tick of the proposed controller (impedance_qp: tau_m, QP) and of the HQP baseline
// (controllers/hqp: QP_1, N_1, QP_2, N_2, QP_3 [, N_3, QP_4]) on the same states.
//
// The states are recorded from a simulated static walk: impedance_qp walks the crawl at
// 0.1 m/s in MuJoCo (legd::sim, config/legd.yaml, true state; walk_recorder.hpp), and every
// tick's state and gait targets are kept. From the ticks after the first crawl cycle, the
// first 2,000 with four feet down (stance phase) and the first 2,000 with one leg in the air
// (swing phase) are the samples, as the paper's 2,000 per phase. Each phase is replayed in
// tick order (the QPs warm-start from the previous tick as in the daemon), both controllers
// on each sample in turn (interleaved, so both see the same machine load), one warm-up pass
// and then `passes` timed passes (default 5).
//
// Parts, timed with steady_clock around each call (about 25 ns per reading):
//   dynamics   M, h, Jacobians, drifts, contact points (set_state; the same code for both)
//   P.C.:  tau_m  projection, torso and swing impedance, F_hat (eq. 3-18, 25-26)
//          qp     contact-force map, rows, Goldfarb-Idnani solve (eq. 30-37)
//   HQP:   setup  level-1 constraint rows and the tasks from the terms
//          QP_i, N_i as in controllers/hqp (hierarchy.hpp); finish: torques and K_d e
//   total  everything of the tick, dynamics included, for both
// Statistics per part over all timed samples: mean (the paper's statistic), median and
// 99th percentile, and best_mean: the mean over the 2,000 samples of each sample's fastest
// pass. The paper timed on the robot's own computer; on a shared, loaded machine the plain
// mean is dominated by other tenants' time slices (a preempted tick costs milliseconds),
// best_mean is the paper's mean with those removed. The ratio P.C. / HQP (the paper: 0.267
// / 0.428 = 0.62 stance, 0.242 / 0.45 = 0.54 swing) is printed of the best means
// (table1.ratio.<phase>), of the plain means and of the medians.
//
//   bench_controllers [--passes N] [--robot config/legd.yaml]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <numeric>
#include <string>
#include <vector>

#include "legd/dynamics/urdf.hpp"
#include "legd/hqp/controller.hpp"
#include "legd/impedance_qp/controller.hpp"
#include "walk_recorder.hpp"

namespace {

using namespace legd;
using Clock = std::chrono::steady_clock;

double us(Clock::duration d) { return std::chrono::duration<double, std::micro>(d).count(); }

struct Stats {
  double mean = 0.0, median = 0.0, p99 = 0.0;
  double best_mean = 0.0;  // mean over the samples of each sample's fastest pass
};

/// x: `passes` passes over the same samples, pass after pass.
Stats stats(std::vector<double> x, int passes) {
  Stats s;
  if (x.empty()) return s;
  s.mean = std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(x.size());
  const std::size_t n = x.size() / static_cast<std::size_t>(passes);
  double best_sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    double b = x[i];
    for (std::size_t p = 1; p < static_cast<std::size_t>(passes); ++p) b = std::min(b, x[p * n + i]);
    best_sum += b;
  }
  s.best_mean = best_sum / static_cast<double>(n);
  std::sort(x.begin(), x.end());
  auto at = [&](double p) { return x[std::min(x.size() - 1, static_cast<std::size_t>(p * static_cast<double>(x.size())))]; };
  s.median = at(0.5);
  s.p99 = at(0.99);
  return s;
}

// Column indices.
enum Part { kDynamics, kTauM, kQp, kPcTotal, kSetup, kQp1, kN1, kQp2, kN2, kQp3, kN3, kQp4, kFinish, kHqpTotal, kParts };
const char* const kNames[kParts] = {"dynamics", "tau_m", "qp",  "total", "setup", "qp1", "n1",
                                    "qp2",      "n2",    "qp3", "n3",    "qp4",   "finish", "total"};
bool is_hqp(int p) { return p >= kSetup; }

struct Phase {
  const char* name;
  std::vector<bench::WalkTick> samples;
  std::vector<double> t[kParts];
  int pc_failures = 0, hqp_failures = 0, hqp_levels = 0;
  double pc_iterations = 0.0, hqp_iterations = 0.0;
};

void run(Phase& ph, impedance_qp::WholeBodyController& pc, hqp::HqpController& h, int passes) {
  constexpr double dt = 0.0025;
  for (int pass = 0; pass <= passes; ++pass) {
    for (const bench::WalkTick& w : ph.samples) {
      // The proposed controller.
      const auto a0 = Clock::now();
      pc.set_state(w.q, w.v);
      const auto a1 = Clock::now();
      const bool ok = pc.compute_motion_torque(w.targets);
      pc.update_estimate(dt);
      const auto a2 = Clock::now();
      const impedance_qp::ContactQpResult& r = pc.solve_qp();
      const auto a3 = Clock::now();
      // The HQP, each level timed.
      Clock::time_point b[12];
      int nb = 0;
      b[nb++] = Clock::now();
      h.set_state(w.q, w.v);
      b[nb++] = Clock::now();
      const bool hok = h.setup(w.targets);
      b[nb++] = Clock::now();
      const int L = h.level_count();
      for (int i = 0; i < L; ++i) {
        h.solve_level(i);
        b[nb++] = Clock::now();
        if (i + 1 < L) {
          h.project_level(i);
          b[nb++] = Clock::now();
        }
      }
      h.finish(dt);
      b[nb++] = Clock::now();
      if (pass == 0) continue;  // warm-up
      ph.pc_failures += (!ok || r.status != qp::Status::kOptimal) ? 1 : 0;
      ph.pc_iterations += r.iterations;
      ph.hqp_failures += (!hok || h.status() != qp::Status::kOptimal) ? 1 : 0;
      ph.hqp_iterations += h.iterations();
      ph.hqp_levels = std::max(ph.hqp_levels, L);
      ph.t[kDynamics].push_back(us(a1 - a0));
      ph.t[kTauM].push_back(us(a2 - a1));
      ph.t[kQp].push_back(us(a3 - a2));
      ph.t[kPcTotal].push_back(us(a3 - a0));
      ph.t[kSetup].push_back(us(b[2] - b[1]));
      // b[2..]: QP_1, N_1, QP_2, N_2, ... alternating, the last QP without an N after it.
      const int parts[] = {kQp1, kN1, kQp2, kN2, kQp3, kN3, kQp4};
      for (int k = 0; k + 4 < nb; ++k) ph.t[parts[k]].push_back(us(b[3 + k] - b[2 + k]));
      ph.t[kFinish].push_back(us(b[nb - 1] - b[nb - 2]));
      ph.t[kHqpTotal].push_back(us(b[nb - 1] - b[0]));
    }
  }
  const double n = static_cast<double>(ph.t[kPcTotal].size());
  ph.pc_iterations /= n;
  ph.hqp_iterations /= n;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string src = LEGD_SOURCE_DIR;
  int passes = 5;
  std::string robot = src + "/config/legd.yaml";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--passes" && i + 1 < argc) {
      passes = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--robot" && i + 1 < argc) {
      robot = argv[++i];
    } else {
      std::fprintf(stderr, "usage: bench_controllers [--passes N] [--robot config/legd.yaml]\n");
      return 2;
    }
  }
  const std::string urdf = src + "/config/robot/anymal_b.urdf";

  // The static walk: impedance_qp in MuJoCo, 1 s standing, 14 s crawl at 0.1 m/s.
  bench::WalkOptions wo;
  wo.robot_config = robot;
  wo.stand = 1.0;
  wo.walk = 14.0;
  auto walker = bench::make_walk_controller("impedance_qp", urdf);
  const bench::WalkResult walk = bench::record_walk(*walker, wo);
  if (walk.fell || walk.failures > 0) {
    std::fprintf(stderr, "bench_controllers: the recorded walk failed (fell %d, ticks without a command %d)\n",
                 walk.fell ? 1 : 0, walk.failures);
    return 1;
  }
  const double skip_until = wo.stand + 2.8;  // the first crawl cycle (start-up) is not sampled
  Phase phases[2] = {{"stance", {}, {}}, {"swing", {}, {}}};
  for (const bench::WalkTick& w : walk.ticks) {
    if (w.t < skip_until) continue;
    const int c = __builtin_popcount(w.targets.stance);
    Phase& p = phases[c == 4 ? 0 : 1];
    if ((c == 4 || c == 3) && p.samples.size() < 2000) p.samples.push_back(w);
  }
  std::printf("# states: a %.1f s crawl of impedance_qp in MuJoCo (%.2f m), ticks after %.1f s: %zu stance "
              "(four feet) and %zu swing (one leg up) samples, %d timed passes each\n",
              wo.walk, walk.distance, skip_until, phases[0].samples.size(), phases[1].samples.size(), passes);
  if (phases[0].samples.size() < 2000 || phases[1].samples.size() < 2000) {
    std::fprintf(stderr, "bench_controllers: fewer than 2,000 samples in a phase\n");
    return 1;
  }

  impedance_qp::WholeBodyController pc(dynamics::model_from_urdf_file(urdf), impedance_qp::ControllerSettings{});
  hqp::HqpController h(dynamics::model_from_urdf_file(urdf), hqp::HqpSettings{});
  for (Phase& p : phases) run(p, pc, h, passes);

  std::printf("# Xin et al. 2020, Table 1 (i7-4600U, means of 2,000 samples, ms):\n"
              "#   P.C. stance tau_m 0.203, QP 0.064, total 0.267; swing 0.147, 0.095, 0.242\n"
              "#   HQP stance QP1 0.09, N1 0.124, QP2 0.1, N2 0.024, QP3 0.09, total 0.428\n"
              "#   HQP swing QP1 0.075, N1 0.081, QP2 0.098, N2 0.02, QP3 0.072, N3 0.025, QP4 0.079, total 0.45\n"
              "# here (us; mean, best = mean of each sample's fastest pass, median, p99; totals include the\n"
              "# shared dynamics terms):\n");
  for (Phase& p : phases) {
    std::printf("# %s: P.C. QP not optimal %d, mean iterations %.2f; HQP %d QPs, a level not optimal %d, mean "
                "iterations (all levels) %.2f\n",
                p.name, p.pc_failures, p.pc_iterations, p.hqp_levels, p.hqp_failures, p.hqp_iterations);
    std::printf("#   %-8s", "");
    for (int k = 0; k < kParts; ++k)
      if (!p.t[k].empty()) std::printf(" %s%-8s", is_hqp(k) ? "H." : "", kNames[k]);
    std::printf("\n");
    for (int s = 0; s < 4; ++s) {
      std::printf("#   %-8s", s == 0 ? "mean" : s == 1 ? "best" : s == 2 ? "median" : "p99");
      for (int k = 0; k < kParts; ++k) {
        if (p.t[k].empty()) continue;
        const Stats st = stats(p.t[k], passes);
        std::printf(" %*.2f", is_hqp(k) ? 10 : 8,
                    s == 0 ? st.mean : s == 1 ? st.best_mean : s == 2 ? st.median : st.p99);
      }
      std::printf("\n");
    }
  }
  for (Phase& p : phases) {
    for (int k = 0; k < kParts; ++k) {
      if (p.t[k].empty()) continue;
      const Stats st = stats(p.t[k], passes);
      const std::string name = std::string("table1.") + p.name + (is_hqp(k) ? ".hqp." : ".") + kNames[k];
      std::printf("FIGURE %s.mean %.2f us\n", name.c_str(), st.mean);
      std::printf("FIGURE %s.best_mean %.2f us\n", name.c_str(), st.best_mean);
      std::printf("FIGURE %s.median %.2f us\n", name.c_str(), st.median);
      std::printf("FIGURE %s.p99 %.2f us\n", name.c_str(), st.p99);
    }
  }
  for (Phase& p : phases) {
    const Stats a = stats(p.t[kPcTotal], passes), b = stats(p.t[kHqpTotal], passes);
    std::printf("FIGURE table1.ratio.%s %.3f ratio\n", p.name, a.best_mean / b.best_mean);
    std::printf("FIGURE table1.ratio_mean.%s %.3f ratio\n", p.name, a.mean / b.mean);
    std::printf("FIGURE table1.ratio_median.%s %.3f ratio\n", p.name, a.median / b.median);
  }
  return 0;
}
