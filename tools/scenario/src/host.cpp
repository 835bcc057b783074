#include "host.hpp"

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstring>
#include <numbers>
#include <stdexcept>

#include "envelope.hpp"
#include "events.hpp"
#include "legd/config/config.hpp"
#include "legd/controller/loader.hpp"
#include "legd/dynamics/urdf.hpp"
#include "legd/estimator/host_estimator.hpp"
#include "legd/sim/sim_robot.hpp"

namespace legd::scenario {
namespace {

constexpr double kPeriod = 0.0025;  // [s] 400 Hz
constexpr double kG = 9.81;

std::string fmt(double v, const char* f = "%.4g") {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

legd_robot_info robot_info(const config::Config& cfg) {
  const std::size_t nj = cfg.num_joints();
  std::vector<double> tl(nj), vl(nj), lo(nj), up(nj);
  for (std::size_t i = 0; i < nj; ++i) {
    tl[i] = cfg.drives.limits[i].torque;
    vl[i] = cfg.drives.limits[i].velocity;
    lo[i] = cfg.drives.limits[i].position_lower;
    up[i] = cfg.drives.limits[i].position_upper;
  }
  return controller::make_robot_info(cfg.robot.urdf, cfg.robot.joint_order, tl, vl, lo, up, kPeriod);
}

// What happened to the simulated robot's inertia, in one line.
std::string describe_model_error(const sim::SimRobot& robot) {
  const auto& errors = robot.model_error();
  if (errors.empty()) return "none";
  double mass = 0.0;
  for (const auto& e : errors) mass += e.mass;
  const auto& base = errors.front();  // the root body comes first
  return "mass " + fmt(mass, "%.3f") + " kg (URDF " + fmt(robot.nominal_mass(), "%.3f") + " kg), base mass x" +
         fmt(base.mass / base.mass_nominal, "%.3f") + ", base COM offset (" + fmt(1e3 * base.com_offset[0], "%.1f") +
         ", " + fmt(1e3 * base.com_offset[1], "%.1f") + ", " + fmt(1e3 * base.com_offset[2], "%.1f") +
         ") mm, base inertia x" + fmt(base.inertia_factor, "%.3f");
}

// Gait-phase and time triggers: fired once, in file order, on the first tick at or
// after their time.
template <class Event>
struct Pending {
  const Event* event;
  bool fired = false;
};

template <class Event>
std::vector<Pending<Event>> pending(const std::vector<Event>& events) {
  std::vector<Pending<Event>> out;
  for (const auto& e : events) out.push_back({&e});
  return out;
}

template <class Event, class Fire>
void fire_due(std::vector<Pending<Event>>& list, double t, const FootEvents& feet, Fire&& fire) {
  for (auto& p : list) {
    if (p.fired) continue;
    const auto when = fire_time(p.event->at, feet);
    if (when && *when <= t + 1e-9) {
      p.fired = true;
      fire(*p.event);
    }
  }
}

}  // namespace

RunResult run(const Scenario& sc, const RunOptions& opt) {
  RunResult result;
  auto note = [&](std::string text) {
    std::fprintf(opt.log, "note: %s\n", text.c_str());
    result.notes.push_back(std::move(text));
  };
  const double duration = opt.short_run ? sc.short_duration : sc.duration;

  // The simulated robot: the config's URDF and limits, the scenario's ground and model error.
  const config::Config cfg = config::load_config(sc.robot_config);
  sim::SimConfig sim_cfg = sim::sim_config_from(cfg);
  sim_cfg.seed = sc.seed;
  sim_cfg.model.ground = sc.ground;
  sim_cfg.model_error = sc.model_error;
  sim::SimRobot robot(sim_cfg);
  robot.reset(robot.standing_state());
  const Eigen::Matrix3d R_WG = Eigen::AngleAxisd(sc.ground.slope, sc.ground.slope_axis).toRotationMatrix();

  // The controller, through the real loader; everything plugin-specific is optional.
  const std::size_t nj = cfg.num_joints();
  const auto info = robot_info(cfg);
  const auto yaml = opt.controller_config.empty() ? sc.controller_config : opt.controller_config;
  auto ctrl = controller::make_controller(opt.plugin, yaml, info);
  const std::string plugin = ctrl->plugin().name();
  for (const auto& [name, value] : sc.controller_params) {
    const auto r = ctrl->set_param(name, value);
    if (!r.ok()) throw std::runtime_error(sc.file + ": controller_params: plugin '" + plugin + "': " + r.reason);
  }
  std::vector<ParamEvent> param_events;  // those the plugin can take
  for (const auto& p : sc.params) {
    if (ctrl->find_param(p.name)) {
      param_events.push_back(p);
    } else if (p.skip_if_absent) {
      note(p.where + ": plugin '" + plugin + "' has no parameter '" + p.name + "': nothing to switch off");
    } else {
      throw std::runtime_error(sc.file + ": " + p.where + ": plugin '" + plugin + "' has no parameter '" + p.name +
                               "'");
    }
  }
  result.context.plugin = plugin;
  result.plugin_version = ctrl->plugin().version();
  if (const auto r = ctrl->get_param("torso.kp_z"); r.ok()) result.context.kp_z = r.value;
  const auto envelope = envelope_of(*ctrl);

  // The estimator as the daemon wires it; it runs in both modes (contact.measured, and
  // its error against the truth), and feeds the controller with state: estimated.
  const dynamics::Model model = dynamics::model_from_urdf_file(cfg.robot.urdf.string());
  std::map<std::string, double> est_values = cfg.estimator.values;
  for (const auto& [k, v] : sc.estimator) est_values[k] = v;
  estimator::HostEstimator est(model, estimator::params_from(est_values, model));

  const bool estimated = sc.state == StateSource::kEstimated;
  std::fprintf(
      opt.log, "scenario %s (%s, %.1f s), plugin %s %s, state: %s, model error: %s, ground: slope %.1f deg, mu %.3g\n",
      sc.name.c_str(), opt.short_run ? "short" : "full", duration, plugin.c_str(), result.plugin_version.c_str(),
      estimated ? "estimated (legd::estimator on the simulator's noisy encoders and IMU)" : "simulator truth",
      describe_model_error(robot).c_str(), sc.ground.slope * 180.0 / std::numbers::pi, sc.ground.friction);
  if (!envelope) note("plugin '" + plugin + "' declares no envelope: commands are sent as written");

  legd_robot_state st;
  std::memset(&st, 0, sizeof st);
  st.period = kPeriod;
  st.joint_count = static_cast<std::uint32_t>(nj);
  legd_controller_output o;
  std::memset(&o, 0, sizeof o);

  auto commands = pending(sc.commands);
  auto pushes = pending(sc.pushes);
  auto payloads = pending(sc.payloads);
  auto params = pending(param_events);
  FootEvents feet;
  const CommandEvent* command = nullptr;
  std::vector<const CommandEvent*> clamp_noted;
  Command sent;
  Eigen::Vector3d push = Eigen::Vector3d::Zero();
  double push_until = -1.0, payload = 0.0, yaw_cmd = 0.0, yaw = 0.0, yaw_raw_prev = 0.0;
  bool active = false, have_yaw = false;
  std::uint8_t plan[LEGD_NUM_FEET] = {1, 1, 1, 1};  // the robot starts on its four feet
  estimator::EstimatorInput in;
  estimator::Vector12d tau = estimator::Vector12d::Zero();

  const auto ticks = static_cast<std::uint64_t>(std::llround(duration / kPeriod));
  result.samples.reserve(ticks);
  result.context.end = duration;
  result.context.short_run = opt.short_run;
  result.context.stopped_at = duration;
  for (std::uint64_t k = 0; k < ticks; ++k) {
    const double t = static_cast<double>(k) * kPeriod;  // the state below is the state at t

    // Events due now.
    fire_due(commands, t, feet, [&](const CommandEvent& c) { command = &c; });
    fire_due(pushes, t, feet, [&](const PushEvent& p) {
      robot.set_base_wrench(p.force, p.torque, p.duration);
      push = p.force;
      push_until = t + p.duration;
    });
    if (t >= push_until - 1e-9) push.setZero();
    fire_due(payloads, t, feet, [&](const PayloadEvent& p) {
      robot.set_payload(p.mass, p.p_B);
      payload = p.mass;
    });
    fire_due(params, t, feet, [&](const ParamEvent& p) {
      const auto r = ctrl->set_param(p.name, p.value);
      if (!r.ok()) throw std::runtime_error(sc.file + ": " + p.where + ": " + r.reason);
    });

    // The command, clamped into the plugin's envelope as the daemon does.
    const bool walk = command != nullptr && command->walk;
    sent = walk ? Command{command->vx, command->vy, command->yaw_rate} : Command{};
    if (walk && envelope) {
      double n = 0.0;
      const Command clamped = clamp(*envelope, sent, n);
      if (n > 1.0 && std::find(clamp_noted.begin(), clamp_noted.end(), command) == clamp_noted.end()) {
        clamp_noted.push_back(command);
        note("t " + fmt(t, "%.3f") + " s: command (" + fmt(sent.vx) + ", " + fmt(sent.vy) + ", " + fmt(sent.yaw_rate) +
             ") is outside the envelope (n = " + fmt(n, "%.3f") + "): sent as (" + fmt(clamped.vx) + ", " +
             fmt(clamped.vy) + ", " + fmt(clamped.yaw_rate) + ")");
      }
      sent = clamped;
    }
    st.command.mode = walk ? LEGD_MODE_WALK : LEGD_MODE_STAND;
    st.command.v_x = sent.vx;
    st.command.v_y = sent.vy;
    st.command.yaw_rate = sent.yaw_rate;

    // The plugin's state: sensors through the estimator, or the truth.
    const sim::Sensors& s = robot.sensors();
    const sim::Truth& tr = robot.truth();
    for (std::size_t j = 0; j < nj; ++j) {
      in.q[static_cast<Eigen::Index>(j)] = s.q[j];
      in.dq[static_cast<Eigen::Index>(j)] = s.dq[j];
      tau[static_cast<Eigen::Index>(j)] = s.tau[j];
    }
    in.quat_WI = s.quat_WI;
    in.omega_I = s.omega_I;
    in.accel_I = s.accel_I;
    (void)est.update(in, tau, plan, k, kPeriod);
    est.fill(st.base, st.contact);
    st.tick = k;
    for (std::size_t j = 0; j < nj; ++j) {
      st.q[j] = estimated ? s.q[j] : tr.q[j];
      st.dq[j] = estimated ? s.dq[j] : tr.dq[j];
      st.tau[j] = estimated ? s.tau[j] : tr.tau[j];
      st.joint_valid[j] = 1;
      st.joint_age_ticks[j] = 0;
    }
    for (int i = 0; i < 4; ++i) st.imu.q_WI[i] = s.quat_WI[i];
    for (int i = 0; i < 3; ++i) {
      st.imu.omega_I[i] = s.omega_I[i];
      st.imu.a_I[i] = s.accel_I[i];
    }
    st.imu.valid = 1;
    st.imu.age_ticks = 0;
    if (!estimated) {
      for (int i = 0; i < 3; ++i) {
        st.base.p_WB[i] = tr.p_WB[i];
        st.base.v_WB[i] = tr.v_WB[i];
        st.base.omega_B[i] = tr.omega_B[i];
      }
      for (int i = 0; i < 4; ++i) st.base.q_WB[i] = tr.quat_WB[i];
      st.base.valid = 1;
    }
    st.contact.schedule_valid = 0;

    // The controller: activated on the first tick with a valid base state (with the
    // estimator the second tick: its first input only initialises the filter).
    int r = -1;
    if (!active && st.base.valid) {
      if (const auto a = ctrl->activate(st); a != LEGD_STATUS_OK)
        throw std::runtime_error("plugin '" + plugin + "': activate: " + controller::status_name(a));
      active = true;
    }
    if (active) {
      r = ctrl->update(st, o);
      feet.observe(t, o.status.contact);
      std::memcpy(plan, o.status.contact, sizeof plan);
    } else {
      std::memset(&o, 0, sizeof o);
      o.status.qp_status = LEGD_QP_NOT_RUN;
    }
    std::array<sim::JointCommand, sim::kNumJoints> jc{};
    for (std::size_t j = 0; j < jc.size(); ++j) {
      jc[j].mode = sim::DriveMode::kTorque;
      if (r != LEGD_STATUS_OK) continue;  // zero torque
      jc[j].tau_ff = o.tau[j];
      if (o.joint_mode[j] == LEGD_JOINT_MODE_IMPEDANCE) {
        jc[j] = {sim::DriveMode::kImpedance, o.tau[j], o.q_des[j], o.dq_des[j], o.kp[j], o.kd[j]};
      }
    }
    robot.set_commands(jc);
    if (walk) yaw_cmd += sent.yaw_rate * kPeriod;
    robot.step(kPeriod);

    // What happened.
    const sim::Truth& a = robot.truth();
    Sample x;
    x.t = t + kPeriod;
    x.p = a.p_WB;
    x.p_G = R_WG.transpose() * a.p_WB;
    const Eigen::Quaterniond q_WB(a.quat_WB[0], a.quat_WB[1], a.quat_WB[2], a.quat_WB[3]);
    const Eigen::Vector3d x_G = R_WG.transpose() * (q_WB * Eigen::Vector3d::UnitX());
    const double yaw_raw = std::atan2(x_G.y(), x_G.x());
    yaw = have_yaw ? yaw + std::remainder(yaw_raw - yaw_raw_prev, 2.0 * std::numbers::pi) : yaw_raw;
    yaw_raw_prev = yaw_raw;
    have_yaw = true;
    x.yaw = yaw;
    x.yaw_cmd = yaw_cmd;
    x.v = a.v_WB;
    x.omega_z = a.omega_B.z();
    for (int i = 0; i < 3; ++i) {
      // The telemetry reports desired minus actual; e = x - x_d as in the paper's eq. (10).
      x.e_p[static_cast<std::size_t>(i)] = -o.status.torso_position_error[i];
      x.e_o[static_cast<std::size_t>(i)] = -o.status.torso_orientation_error[i];
    }
    for (int i = 0; i < 6; ++i) x.fhat[static_cast<std::size_t>(i)] = o.status.disturbance_wrench[i];
    x.qp_cost = o.status.qp_cost;
    x.qp_status = o.status.qp_status;
    x.update_status = r;
    x.qp_iterations = o.status.qp_iterations;
    x.qp_active = o.status.active_set[0];
    x.plugin_status = o.status.plugin_status;
    for (std::size_t f = 0; f < 4; ++f) {
      x.planned[f] = active ? o.status.contact[f] : 1;
      x.touch[f] = a.foot_contact[f] ? 1 : 0;
      x.measured[f] = st.contact.measured[f];
      x.slip[f] = a.foot_slip_velocity[f];
      x.p_foot[f] = a.p_WF[f];
    }
    x.walk = walk ? 1 : 0;
    x.cmd_vx = sent.vx;
    x.cmd_vy = sent.vy;
    x.cmd_yaw = sent.yaw_rate;
    x.compensation = o.status.compensation_enabled;
    x.payload = payload;
    x.push = push;
    x.fallen = (a.base_contact ? kFallBase : 0) | (a.leg_contact ? kFallLegs : 0) |
               (x.p_G.z() < kFallHeightLimit ? kFallHeight : 0);
    x.unknown_weight = -(a.mass - robot.nominal_mass()) * kG;
    x.p_est = est.estimator().output().p_WB;
    x.v_est = est.estimator().output().v_WB;
    result.samples.push_back(x);
    if (sc.stop_on_fall && x.fallen) {
      result.context.stopped_at = x.t;
      note("fallen at " + fmt(x.t, "%.3f") + " s: run stopped (stop_on_fall)");
      break;
    }
  }
  if (active) {
    ctrl->deactivate();
  } else {
    note("the plugin was never activated: no tick had a valid base state");
  }
  return result;
}

std::vector<NamedFigure> figures_of(const Scenario& sc, const RunResult& run) {
  std::vector<NamedFigure> out;
  for (const Metric& m : sc.metrics) out.push_back({m.name, compute(m, run.samples, run.context)});
  return out;
}

}  // namespace legd::scenario
