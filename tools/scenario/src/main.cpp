// legd-scenario <scenario.yaml> [--short] [--out DIR] [--plugin FILE]
// Runs one scenario (docs/scenarios.md): the controller plugin, loaded through
// legd::controller_loader, on legd::sim::SimRobot at 400 Hz. The controller sees the true
// base state and the true joint states (the state estimator comes with the daemon issue).
// Writes <out>/<scenario>.csv and, with gnuplot, <out>/<scenario>.png; prints
// `FIGURE <scenario>.<metric> <value> <unit>` lines; exits 1 if a criterion fails.

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "legd/config/config.hpp"
#include "legd/controller/loader.hpp"
#include "legd/sim/sim_robot.hpp"
#include "scenario.hpp"

#ifndef LEGD_SCENARIO_DEFAULT_PLUGIN
#define LEGD_SCENARIO_DEFAULT_PLUGIN ""
#endif
#ifndef LEGD_SOURCE_DIR
#define LEGD_SOURCE_DIR "."
#endif

namespace {

using legd::scenario::Scenario;
constexpr double kPeriod = 0.0025;  // [s] 400 Hz
constexpr double kPi = 3.14159265358979323846;
constexpr double kFallHeight = 0.25;  // [m] base origin below this: fallen

struct Sample {
  double t = 0.0;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();  // base position, world
  double yaw = 0.0;
  double yaw_cmd_integral = 0.0;  // integral of the commanded yaw rate
  std::array<double, 3> e_p{}, e_o{};  // e = x - x_d (paper eq. 10), world
  double kz_ez = 0.0;
  std::array<double, 6> fhat{};
  int qp_status = 0;
  int update_status = 0;
  double qp_cost = 0.0;
  unsigned long long qp_active = 0;  // active_set[0]: bit 5 f + r foot rows, bit 20 + j torque bounds
  std::array<int, 4> contact_planned{}, contact_true{};
  Eigen::Vector3d v = Eigen::Vector3d::Zero();  // base linear velocity, world
  double omega_z = 0.0;
  int walk = 0;
  double vx_cmd = 0.0;
  int compensation = 0;
  double payload = 0.0;
  double push_fz = 0.0;
  int fallen = 0;
};

double yaw_of(const Eigen::Vector4d& q) {  // (w, x, y, z)
  return std::atan2(2.0 * (q[0] * q[3] + q[1] * q[2]), 1.0 - 2.0 * (q[2] * q[2] + q[3] * q[3]));
}

double wrap(double a) { return std::remainder(a, 2.0 * kPi); }

template <class Event>
const Event* active(const std::vector<Event>& events, double t) {
  const Event* last = nullptr;
  for (const auto& e : events)
    if (e.t <= t + 1e-9) last = &e;
  return last;
}

struct Figure {
  double value = 0.0;
  std::string unit;
  bool ok = true;
  std::string error;
};

Figure fig(double value, const char* unit) {
  Figure f;
  f.value = value;
  f.unit = unit;
  return f;
}

Figure compute(const legd::scenario::Metric& m, const std::vector<Sample>& s, double end) {
  Figure f;
  const double to = std::min(m.to, end);
  std::vector<const Sample*> w;
  for (const auto& x : s)
    if (x.t >= m.from - 1e-9 && x.t <= to + 1e-9) w.push_back(&x);
  if (w.size() < 2) {
    f.ok = false;
    f.error = "window [" + std::to_string(m.from) + ", " + std::to_string(to) + "] s is empty";
    return f;
  }
  const double n = static_cast<double>(w.size());
  auto mean = [&](auto fn) {
    double a = 0.0;
    for (const auto* x : w) a += fn(*x);
    return a / n;
  };
  auto sq3 = [](const std::array<double, 3>& a) { return a[0] * a[0] + a[1] * a[1] + a[2] * a[2]; };
  if (m.kind == "position_error_rms") {
    f = fig(1e3 * std::sqrt(mean([&](const Sample& x) { return sq3(x.e_p); })), "mm");
  } else if (m.kind == "orientation_error_rms") {
    f = fig(180.0 / kPi * std::sqrt(mean([&](const Sample& x) { return sq3(x.e_o); })), "deg");
  } else if (m.kind == "ez_mean") {
    f = fig(1e3 * mean([](const Sample& x) { return x.e_p[2]; }), "mm");
  } else if (m.kind == "abs_ez_mean") {
    f = fig(1e3 * mean([](const Sample& x) { return std::abs(x.e_p[2]); }), "mm");
  } else if (m.kind == "ez_rms") {
    f = fig(1e3 * std::sqrt(mean([](const Sample& x) { return x.e_p[2] * x.e_p[2]; })), "mm");
  } else if (m.kind == "kz_ez_mean") {
    f = fig(mean([](const Sample& x) { return x.kz_ez; }), "N");
  } else if (m.kind == "fhat_z_mean") {
    f = fig(mean([](const Sample& x) { return x.fhat[2]; }), "N");
  } else if (m.kind == "speed") {
    const auto& a = *w.front();
    const auto& b = *w.back();
    f = fig((b.p - a.p).head<2>().norm() / (b.t - a.t), "m/s");
  } else if (m.kind == "heading_drift") {
    const auto& a = *w.front();
    const auto& b = *w.back();
    f = fig(180.0 / kPi * std::abs(wrap(b.yaw - a.yaw - (b.yaw_cmd_integral - a.yaw_cmd_integral))), "deg");
  } else if (m.kind == "fall") {
    double any = 0.0;
    for (const auto* x : w) any = std::max(any, static_cast<double>(x->fallen));
    f = fig(any, "bool");
  } else if (m.kind == "qp_failures") {
    double c = 0.0;
    for (const auto* x : w) c += (x->qp_status != 0 || x->update_status != LEGD_STATUS_OK) ? 1.0 : 0.0;
    f = fig(c, "ticks");
  } else {
    f.ok = false;
    f.error = "unknown metric kind '" + m.kind + "'";
  }
  return f;
}

void write_csv(const std::filesystem::path& file, const std::vector<Sample>& s) {
  std::ofstream o(file);
  o << "t,px,py,pz,yaw,e_x,e_y,e_z,eo_x,eo_y,eo_z,kz_ez,fhat_x,fhat_y,fhat_z,fhat_rx,fhat_ry,fhat_rz,"
       "qp_status,update_status,qp_cost,plan_LF,plan_RF,plan_LH,plan_RH,touch_LF,touch_RF,touch_LH,"
       "touch_RH,vx,vy,vz,omega_z,walk,vx_cmd,compensation,payload_kg,push_fz,fallen,qp_active\n";
  char line[1024];
  for (const auto& x : s) {
    std::snprintf(line, sizeof line,
                  "%.4f,%.6f,%.6f,%.6f,%.6f,%.6e,%.6e,%.6e,%.6e,%.6e,%.6e,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,"
                  "%d,%d,%.6e,%d,%d,%d,%d,%d,%d,%d,%d,%.5f,%.5f,%.5f,%.5f,%d,%.3f,%d,%.2f,%.2f,%d,0x%llx\n",
                  x.t, x.p.x(), x.p.y(), x.p.z(), x.yaw, x.e_p[0], x.e_p[1], x.e_p[2], x.e_o[0], x.e_o[1],
                  x.e_o[2], x.kz_ez, x.fhat[0], x.fhat[1], x.fhat[2], x.fhat[3], x.fhat[4], x.fhat[5],
                  x.qp_status, x.update_status, x.qp_cost, x.contact_planned[0], x.contact_planned[1],
                  x.contact_planned[2], x.contact_planned[3], x.contact_true[0], x.contact_true[1],
                  x.contact_true[2], x.contact_true[3], x.v.x(), x.v.y(), x.v.z(), x.omega_z, x.walk,
                  x.vx_cmd, x.compensation, x.payload, x.push_fz, x.fallen, x.qp_active);
    o << line;
  }
}

void plot(const std::filesystem::path& csv, const std::filesystem::path& png, const std::string& title) {
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) {
    std::printf("note: gnuplot not found, no PNG written (install gnuplot-nox, tools/install-deps.sh)\n");
    return;
  }
  const auto gp = std::filesystem::path(png).replace_extension(".gp");
  {
    std::ofstream o(gp);
    o << "set terminal pngcairo size 1200,1000 noenhanced\n"
      << "set output '" << png.string() << "'\n"
      << "set datafile separator ','\n"
      << "set key autotitle columnhead\nset grid\nset xlabel 't [s]'\n"
      << "set multiplot layout 4,1 title '" << title << "'\n"
      << "set ylabel 'mm'\nplot '" << csv.string()
      << "' u 1:($8*1000) w l t 'e_z', '' u 1:($6*1000) w l t 'e_x', '' u 1:($7*1000) w l t 'e_y'\n"
      << "set ylabel 'N'\nplot '" << csv.string()
      << "' u 1:12 w l t 'K_z e_z', '' u 1:15 w l t 'F_hat_z', '' u 1:38 w l t 'push f_z'\n"
      << "set ylabel 'm/s, m'\nplot '" << csv.string()
      << "' u 1:30 w l t 'v_x', '' u 1:35 w l t 'v_x cmd', '' u 1:2 w l t 'x'\n"
      << "set ylabel 'contact (planned)'\nset yrange [-0.5:8]\nplot '" << csv.string()
      << "' u 1:22 w l t 'LF', '' u 1:($23+2) w l t 'RF', '' u 1:($24+4) w l t 'LH', '' u 1:($25+6) w l t 'RH'\n"
      << "unset multiplot\n";
  }
  const std::string cmd = "gnuplot '" + gp.string() + "'";
  if (std::system(cmd.c_str()) != 0)
    std::printf("note: gnuplot failed, no PNG (%s)\n", cmd.c_str());
  else
    std::printf("plot: %s\n", png.string().c_str());
}

int usage() {
  std::fprintf(stderr, "usage: legd-scenario <scenario.yaml> [--short] [--out DIR] [--plugin FILE]\n");
  return 2;
}

int run(int argc, char** argv) {
  std::filesystem::path file, out = ".", plugin = LEGD_SCENARIO_DEFAULT_PLUGIN;
  bool short_run = false;
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    if (a == "--short") {
      short_run = true;
    } else if (a == "--out" && i + 1 < argc) {
      out = argv[++i];
    } else if (a == "--plugin" && i + 1 < argc) {
      plugin = argv[++i];
    } else if (!a.empty() && a[0] != '-' && file.empty()) {
      file = a;
    } else {
      return usage();
    }
  }
  if (file.empty() || plugin.empty()) return usage();
  const char* src_env = std::getenv("LEGD_SOURCE_DIR");
  const std::filesystem::path source_root = src_env ? src_env : LEGD_SOURCE_DIR;
  const Scenario sc = legd::scenario::load_scenario(file, source_root);
  const double duration = short_run ? sc.short_duration : sc.duration;
  std::filesystem::create_directories(out);

  // Robot and simulator.
  const auto cfg = legd::config::load_config(sc.robot_config);
  auto sim_cfg = legd::sim::sim_config_from(cfg);
  sim_cfg.seed = sc.seed;
  legd::sim::SimRobot robot(sim_cfg);
  robot.reset(robot.standing_state());

  // Controller, through the real loader.
  const std::size_t nj = cfg.num_joints();
  std::vector<double> tl(nj), vl(nj), lo(nj), up(nj);
  for (std::size_t i = 0; i < nj; ++i) {
    tl[i] = cfg.drives.limits[i].torque;
    vl[i] = cfg.drives.limits[i].velocity;
    lo[i] = cfg.drives.limits[i].position_lower;
    up[i] = cfg.drives.limits[i].position_upper;
  }
  const auto info = legd::controller::make_robot_info(cfg.robot.urdf, cfg.robot.joint_order, tl, vl, lo, up, kPeriod);
  auto ctrl = legd::controller::make_controller(plugin, sc.controller_config, info);
  const auto comp_idx = ctrl->find_param("compensation.enabled");
  const auto kz_res = ctrl->get_param("torso.kp_z");
  if (!kz_res.ok()) throw std::runtime_error("torso.kp_z: " + kz_res.reason);
  const double kz = kz_res.value;
  if (!sc.compensation.empty() && !comp_idx) throw std::runtime_error("plugin has no compensation.enabled");

  std::printf("scenario %s (%s, %.1f s), plugin %s %s, base state: simulator truth\n", sc.name.c_str(),
              short_run ? "short" : "full", duration, ctrl->plugin().name().c_str(),
              ctrl->plugin().version().c_str());

  legd_robot_state st;
  std::memset(&st, 0, sizeof st);
  st.period = kPeriod;
  st.joint_count = static_cast<std::uint32_t>(nj);
  auto fill = [&](std::uint64_t tick) {
    const auto& t = robot.truth();
    st.tick = tick;
    for (std::size_t i = 0; i < nj; ++i) {
      st.q[i] = t.q[i];
      st.dq[i] = t.dq[i];
      st.joint_valid[i] = 1;
    }
    for (int i = 0; i < 3; ++i) {
      st.base.p_WB[i] = t.p_WB[i];
      st.base.v_WB[i] = t.v_WB[i];
      st.base.omega_B[i] = t.omega_B[i];
    }
    for (int i = 0; i < 4; ++i) st.base.q_WB[i] = t.quat_WB[i];
    st.base.valid = 1;
  };
  fill(0);
  if (const auto r = ctrl->activate(st); r != LEGD_STATUS_OK)
    throw std::runtime_error(std::string("activate: ") + legd::controller::status_name(r));

  const auto ticks = static_cast<std::uint64_t>(std::llround(duration / kPeriod));
  std::vector<Sample> samples;
  samples.reserve(ticks);
  legd_controller_output o;
  double yaw_int = 0.0, push_fz = 0.0, push_until = -1.0, payload = 0.0;
  const legd::scenario::CompensationEvent* last_comp = nullptr;
  std::size_t next_push = 0, next_payload = 0;
  for (std::uint64_t tick = 1; tick <= ticks; ++tick) {
    const double t = static_cast<double>(tick) * kPeriod;
    const auto* cmd = active(sc.commands, t);
    st.command.mode = cmd && cmd->walk ? LEGD_MODE_WALK : LEGD_MODE_STAND;
    st.command.v_x = cmd ? cmd->vx : 0.0;
    st.command.v_y = cmd ? cmd->vy : 0.0;
    st.command.yaw_rate = cmd ? cmd->yaw_rate : 0.0;
    if (st.command.mode == LEGD_MODE_WALK) yaw_int += st.command.yaw_rate * kPeriod;
    while (next_push < sc.pushes.size() && sc.pushes[next_push].t <= t + 1e-9) {
      const auto& p = sc.pushes[next_push++];
      robot.set_base_wrench(p.force, p.torque, p.duration);
      push_fz = p.force.z();
      push_until = p.t + p.duration;
    }
    if (t > push_until + 1e-9) push_fz = 0.0;
    while (next_payload < sc.payloads.size() && sc.payloads[next_payload].t <= t + 1e-9) {
      const auto& p = sc.payloads[next_payload++];
      robot.set_payload(p.mass, p.p_B);
      payload = p.mass;
    }
    if (const auto* c = active(sc.compensation, t); c && c != last_comp) {
      last_comp = c;
      if (ctrl->set_param(*comp_idx, c->enabled ? 1.0 : 0.0) != LEGD_STATUS_OK)
        throw std::runtime_error("set_param compensation.enabled failed");
    }
    fill(tick);
    const int r = ctrl->update(st, o);
    std::array<legd::sim::JointCommand, legd::sim::kNumJoints> jc{};
    for (std::size_t i = 0; i < jc.size(); ++i) {
      jc[i].mode = legd::sim::DriveMode::kTorque;
      jc[i].tau_ff = r == LEGD_STATUS_OK ? o.tau[i] : 0.0;
    }
    robot.set_commands(jc);
    robot.step(kPeriod);

    const auto& tr = robot.truth();
    Sample x;
    x.t = t;
    x.p = tr.p_WB;
    x.yaw = yaw_of(tr.quat_WB);
    x.yaw_cmd_integral = yaw_int;
    for (int i = 0; i < 3; ++i) {
      // The telemetry reports desired minus actual; e = x - x_d as in the paper's eq. (10).
      x.e_p[i] = -o.status.torso_position_error[i];
      x.e_o[i] = -o.status.torso_orientation_error[i];
    }
    x.kz_ez = kz * x.e_p[2];
    for (int i = 0; i < 6; ++i) x.fhat[i] = o.status.disturbance_wrench[i];
    x.qp_status = o.status.qp_status;
    x.update_status = r;
    x.qp_cost = o.status.qp_cost;
    x.qp_active = static_cast<unsigned long long>(o.status.active_set[0]);
    for (int i = 0; i < 4; ++i) {
      x.contact_planned[i] = o.status.contact[i];
      x.contact_true[i] = tr.foot_contact[i] ? 1 : 0;
    }
    x.v = tr.v_WB;
    x.omega_z = tr.omega_B.z();
    x.walk = st.command.mode == LEGD_MODE_WALK;
    x.vx_cmd = st.command.v_x;
    x.compensation = o.status.compensation_enabled;
    x.payload = payload;
    x.push_fz = push_fz;
    x.fallen = (tr.base_contact || tr.leg_contact || tr.p_WB.z() < kFallHeight) ? 1 : 0;
    samples.push_back(x);
  }
  ctrl->deactivate();

  const std::string tag = sc.name + (short_run ? "_short" : "");
  const auto csv = std::filesystem::absolute(out / (tag + ".csv"));
  write_csv(csv, samples);
  std::printf("csv: %s\n", csv.string().c_str());
  plot(csv, std::filesystem::absolute(out / (tag + ".png")), sc.name + (short_run ? " (short)" : ""));

  std::vector<std::pair<std::string, Figure>> figs;
  bool pass = true;
  for (const auto& m : sc.metrics) {
    auto f = compute(m, samples, duration);
    if (!f.ok) {
      std::printf("FAIL %s: %s\n", m.name.c_str(), f.error.c_str());
      pass = false;
    }
    figs.emplace_back(m.name, f);
  }
  for (const auto& c : sc.criteria) {
    const Figure* f = nullptr;
    for (const auto& [n, v] : figs)
      if (n == c.metric) f = &v;
    if (!f || !f->ok) continue;
    const double v = f->value;
    if (c.max && !(v <= *c.max)) {
      std::printf("FAIL %s = %.4g %s > max %.4g (by %.4g)\n", c.metric.c_str(), v, f->unit.c_str(), *c.max, v - *c.max);
      pass = false;
    }
    if (c.min && !(v >= *c.min)) {
      std::printf("FAIL %s = %.4g %s < min %.4g (by %.4g)\n", c.metric.c_str(), v, f->unit.c_str(), *c.min, *c.min - v);
      pass = false;
    }
    if (c.target) {
      const double tol = *c.rel_tol * std::abs(*c.target);
      if (!(std::abs(v - *c.target) <= tol)) {
        std::printf("FAIL %s = %.4g %s not within %.4g of %.4g (off by %.4g)\n", c.metric.c_str(), v,
                    f->unit.c_str(), tol, *c.target, std::abs(v - *c.target));
        pass = false;
      }
    }
  }
  for (const auto& [n, f] : figs)
    if (f.ok) std::printf("FIGURE %s.%s %.4g %s\n", sc.name.c_str(), n.c_str(), f.value, f.unit.c_str());
  std::printf("%s %s\n", pass ? "PASS" : "FAIL", tag.c_str());
  return pass ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "legd-scenario: %s\n", e.what());
    return 2;
  }
}
