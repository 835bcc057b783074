// legd-sim-demo: stands the simulated robot with a joint-impedance hold at the nominal
// stance and prints what it measured as FIGURE lines.
//
//   legd-sim-demo [--config FILE] [--duration S] [--kp NM/RAD] [--kd NMS/RAD]
//                 [--no-feedforward] [--timestep S] [--seed N] [--mjcf FILE]
//
// By default the hold adds the static joint torques of the nominal stance (weight shared
// by the four feet), so the springs do not sag; --no-feedforward holds on stiffness alone.

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <stdexcept>
#include <numbers>
#include <string>
#include <optional>
#include <string_view>

#include <time.h>

#include "legd/common/cli.hpp"
#include "legd/common/paths.hpp"
#include "legd/config/config.hpp"
#include "legd/sim/sim_robot.hpp"


namespace {

struct Options {
  std::string config = legd::paths::default_config().string();
  double seconds = 10.0;
  double kp = 200.0;
  double kd = 4.0;
  bool feedforward = true;
  double timestep = 0.0005;
  std::uint64_t seed = 1;
  std::string mjcf;  // write the generated MJCF here when set
};

/// The command line (docs/cli.md); nullopt with `status` when the program exits now.
std::optional<Options> parse(int argc, char** argv, int& status) {
  Options o;
  CLI::App app;
  legd::cli::setup(app, "legd-sim-demo",
                   "Stands the simulated robot with a joint-impedance hold at the nominal stance and prints "
                   "what it measured (real-time factor, step time, base height error) as FIGURE lines. "
                   "docs/simulation.md.");
  legd::cli::add_config(app, o.config);
  legd::cli::add_duration(app, o.seconds, "simulated seconds (default 10)");
  app.add_option("--kp", o.kp, "joint stiffness (default 200)")
      ->type_name("NM/RAD")
      ->check(legd::cli::real(0, 1e4));
  app.add_option("--kd", o.kd, "joint damping (default 4)")
      ->type_name("NMS/RAD")
      ->check(legd::cli::real(0, 1e3));
  bool no_feedforward = false;
  app.add_flag("--no-feedforward", no_feedforward, "hold on stiffness alone (no static stance torques)");
  app.add_option("--timestep", o.timestep, "physics step (default 0.0005)")
      ->type_name("S")
      ->check(legd::cli::positive(0.01));
  app.add_option("--seed", o.seed, "noise seed (default 1)")
      ->type_name("N")
      ->check(legd::cli::whole(0, UINT64_MAX));
  app.add_option("--mjcf", o.mjcf, "write the generated MJCF model here")->type_name("FILE");
  if (const auto done = legd::cli::parse(app, argc, argv)) {
    status = *done;
    return std::nullopt;
  }
  o.feedforward = !no_feedforward;
  return o;
}

double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

}  // namespace

int main(int argc, char** argv) {
  int status = 0;
  const auto parsed = parse(argc, argv, status);
  if (!parsed) return status;
  const Options& opt = *parsed;
  try {
    legd::sim::SimConfig config = legd::sim::sim_config_from(legd::config::load_config(opt.config));
    config.model.timestep = opt.timestep;
    config.seed = opt.seed;
    if (!opt.mjcf.empty()) {
      std::ofstream out(opt.mjcf);
      out << legd::sim::build_model(config.model).mjcf;
      if (!out) throw std::runtime_error("cannot write " + opt.mjcf);
    }
    legd::sim::SimRobot robot(config);
    robot.reset(robot.standing_state());

    std::array<legd::sim::JointCommand, legd::sim::kNumJoints> commands{};
    const auto q0 = legd::sim::nominal_joint_positions();
    std::array<double, legd::sim::kNumJoints> tau_ff{};
    if (opt.feedforward) tau_ff = robot.stance_feedforward();
    for (std::size_t j = 0; j < commands.size(); ++j) {
      commands[j] = {legd::sim::DriveMode::kImpedance, tau_ff[j], q0[j], 0.0, opt.kp, opt.kd};
    }
    robot.set_commands(commands);

    const double tick = 0.0025;  // 400 Hz, the daemon's rate
    const auto ticks = static_cast<long>(std::llround(opt.seconds / tick));
    const double settle = std::min(1.0, 0.5 * opt.seconds);  // not counted in the errors
    const double h0 = robot.standing_height();
    const double weight = robot.truth().mass * 9.81;
    double sum_sq_height = 0.0;
    double sum_height = 0.0;
    double sum_sq_tilt = 0.0;
    double sum_force_ratio = 0.0;
    long samples = 0;
    const auto start = std::chrono::steady_clock::now();
    const double cpu_start = cpu_seconds();
    for (long k = 0; k < ticks; ++k) {
      robot.step(tick);
      const auto& t = robot.truth();
      if (t.time < settle) continue;
      const double e = t.p_WB.z() - h0;
      sum_sq_height += e * e;
      sum_height += t.p_WB.z();
      // Tilt: angle between z_B and z_W, from the quaternion.
      const double x = t.quat_WB[1], y = t.quat_WB[2];
      const double zz = 1.0 - 2.0 * (x * x + y * y);  // (R_WB)_zz
      const double tilt = std::acos(std::clamp(zz, -1.0, 1.0));
      sum_sq_tilt += tilt * tilt;
      double fz = 0.0;
      for (const auto& f : t.f_WF) fz += f.z();
      sum_force_ratio += fz / weight;
      ++samples;
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double cpu = cpu_seconds() - cpu_start;
    const double simulated = robot.time();
    const double physics_steps = simulated / robot.timestep();
    const double n = static_cast<double>(std::max(samples, 1L));

    std::printf("FIGURE sim.realtime_factor %.1f ratio\n", simulated / wall);
    std::printf("FIGURE sim.realtime_factor_cpu %.1f ratio\n", simulated / cpu);
    std::printf("FIGURE sim.physics_step_time %.2f us\n", 1e6 * wall / physics_steps);
    std::printf("FIGURE sim.physics_step_time_cpu %.2f us\n", 1e6 * cpu / physics_steps);
    std::printf("FIGURE sim.stand.base_height_nominal %.4f m\n", h0);
    std::printf("FIGURE sim.stand.base_height_mean %.4f m\n", sum_height / n);
    std::printf("FIGURE sim.stand.base_height_error_rms %.4f m\n", std::sqrt(sum_sq_height / n));
    std::printf("FIGURE sim.stand.tilt_rms %.3f deg\n",
                std::sqrt(sum_sq_tilt / n) * 180.0 / std::numbers::pi);
    std::printf("FIGURE sim.stand.contact_force_over_weight %.4f ratio\n", sum_force_ratio / n);
    std::printf("FIGURE sim.stand.simulated_time %.2f s\n", simulated);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "legd-sim-demo: error: %s\n", e.what());
    return 1;
  }
}
