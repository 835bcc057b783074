// Table 1 of Xin et al. 2020 for our implementation: the time of one controller tick split
// into tau_m (everything before the QP: dynamics terms M, h, Jacobians and drifts; P, Mc;
// the torso and swing-foot impedance; tau_m) and the QP (contact-force map, constraint rows,
// Goldfarb-Idnani solve, warm-started from the previous tick), in the stance phase (four
// feet) and the swing phase (LF in the air, COM inside the triangle of the other three).
//
// Each phase replays 2,000 states (the paper's sample count) around the nominal stance:
// joints +-0.02 rad, base +-1 cm, velocities +-0.05, a slowly moving torso target and, in
// swing, a moving swing-foot target. Each part is timed with steady_clock around the call;
// 5 passes after a warm-up pass; median and 99th percentile over all samples.
//
//   bench_controllers [config/robot/anymal_b.urdf]
#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "legd/dynamics/urdf.hpp"
#include "legd/impedance_qp/controller.hpp"

namespace {

using namespace legd::impedance_qp;
using Vec19 = Eigen::Matrix<double, 19, 1>;
using Clock = std::chrono::steady_clock;

constexpr std::array<double, kNj> kStance = {0.0, 0.4, -0.8, 0.0, 0.4, -0.8, 0.0, -0.4, 0.8, 0.0, -0.4, 0.8};

struct Sample {
  Vec19 q;
  Vec18 v;
  Targets t;
};

double us(Clock::duration d) { return std::chrono::duration<double, std::micro>(d).count(); }

double percentile(std::vector<double> x, double p) {
  std::sort(x.begin(), x.end());
  const std::size_t i = std::min(x.size() - 1, static_cast<std::size_t>(p * static_cast<double>(x.size())));
  return x[i];
}

std::vector<Sample> samples(WholeBodyController& c, bool swing) {
  std::mt19937_64 rng(swing ? 2 : 1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Vec19 q0 = Vec19::Zero();
  q0[2] = 0.5;
  q0[3] = 1.0;
  for (int i = 0; i < kNj; ++i) q0[7 + i] = kStance[static_cast<std::size_t>(i)];
  if (swing) {  // right legs' HAA inward: the COM lies inside the triangle RF, LH, RH
    q0[7 + 3] = 0.25;
    q0[7 + 9] = 0.25;
  }
  c.set_state(q0, Vec18::Zero());
  double z = 0.0;
  for (int f = 0; f < kFeet; ++f) z += c.p_foot(f).z() / kFeet;
  q0[2] -= z;
  c.set_state(q0, Vec18::Zero());
  const Vec3 p0 = c.p_WB();
  const Vec3 foot0 = c.p_foot(0);
  std::vector<Sample> out(2000);
  for (std::size_t k = 0; k < out.size(); ++k) {
    Sample& s = out[k];
    s.q = q0;
    for (int i = 0; i < 3; ++i) s.q[i] += 0.01 * u(rng);
    const Eigen::Quaterniond quat(Eigen::AngleAxisd(0.02 * u(rng), Vec3(u(rng), u(rng), u(rng)).normalized()));
    s.q.segment<4>(3) << quat.w(), quat.x(), quat.y(), quat.z();
    for (int i = 0; i < kNj; ++i) s.q[7 + i] += 0.02 * u(rng);
    for (int i = 0; i < kNv; ++i) s.v[i] = 0.05 * u(rng);
    const double phase = 0.005 * static_cast<double>(k);
    s.t.stance = swing ? 0xEu : kAllStance;
    s.t.p_WB = p0 + Vec3(0.02 * std::sin(phase), 0.01 * std::cos(phase), 0.005 * std::sin(2 * phase));
    s.t.v_WB = Vec3(0.02 * std::cos(phase), -0.01 * std::sin(phase), 0.0) * 0.005 / 0.0025;
    for (int f = 0; f < kFeet; ++f) s.t.foot[static_cast<std::size_t>(f)] = foot0;
    s.t.foot[0] = foot0 + Vec3(0.05 * std::sin(phase), 0.0, 0.04 * (1.0 + std::sin(3 * phase)));
  }
  return out;
}

struct Times {
  std::vector<double> dynamics, tau_m, qp, total;
  int qp_failures = 0;
  double iterations = 0.0;
};

Times run(WholeBodyController& c, const std::vector<Sample>& ss, int passes) {
  Times t;
  for (int pass = 0; pass < passes + 1; ++pass) {
    for (const Sample& s : ss) {
      const auto t0 = Clock::now();
      c.set_state(s.q, s.v);
      const auto t1 = Clock::now();
      const bool ok = c.compute_motion_torque(s.t);
      c.update_estimate(0.0025);
      const auto t2 = Clock::now();
      const ContactQpResult& r = c.solve_qp();
      const auto t3 = Clock::now();
      if (pass == 0) continue;  // warm-up
      if (!ok || r.status != legd::qp::Status::kOptimal) ++t.qp_failures;
      t.iterations += r.iterations;
      t.dynamics.push_back(us(t1 - t0));
      t.tau_m.push_back(us(t2 - t0));
      t.qp.push_back(us(t3 - t2));
      t.total.push_back(us(t3 - t0));
    }
  }
  t.iterations /= static_cast<double>(t.total.size());
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string urdf = argc > 1 ? argv[1] : std::string(LEGD_SOURCE_DIR) + "/config/robot/anymal_b.urdf";
  WholeBodyController c(legd::dynamics::model_from_urdf_file(urdf), ControllerSettings{});
  std::printf("# Table 1 layout (Xin et al. 2020: P.C. stance tau_m 0.203 ms, QP 0.064 ms, total 0.267 ms;\n"
              "# swing 0.147 / 0.095 / 0.242 ms on an i7-4600U). tau_m here includes the dynamics terms.\n");
  for (const bool swing : {false, true}) {
    const char* phase = swing ? "swing" : "stance";
    const std::vector<Sample> ss = samples(c, swing);
    const Times t = run(c, ss, 5);
    std::printf("# %s: %zu samples, QP not optimal in %d, mean QP iterations %.2f\n", phase, t.total.size(),
                t.qp_failures, t.iterations);
    const struct {
      const char* name;
      const std::vector<double>* x;
    } parts[] = {{"dynamics", &t.dynamics}, {"tau_m", &t.tau_m}, {"qp", &t.qp}, {"total", &t.total}};
    for (const auto& p : parts) {
      std::printf("FIGURE table1.%s.%s.median %.2f us\n", phase, p.name, percentile(*p.x, 0.5));
      std::printf("FIGURE table1.%s.%s.p99 %.2f us\n", phase, p.name, percentile(*p.x, 0.99));
    }
  }
  return 0;
}
