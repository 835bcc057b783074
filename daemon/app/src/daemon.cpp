#include "legd/daemon/app/daemon.hpp"

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include "legd/config/config.hpp"
#include "legd/drivers/protocol/messages.hpp"

namespace legd::daemon {
namespace {

namespace proto = drivers::protocol;

// config/src/read_daemon.cpp names the drive status bits in this order.
static_assert(proto::drive_status::kOverTemperature == 1U << 0);
static_assert(proto::drive_status::kOverCurrent == 1U << 1);
static_assert(proto::drive_status::kSupplyVoltage == 1U << 2);
static_assert(proto::drive_status::kEncoderFault == 1U << 3);
static_assert(proto::drive_status::kWatchdogTripped == 1U << 4);
static_assert(proto::drive_status::kCommandRejected == 1U << 5);
static_assert(proto::drive_status::kPositionLimit == 1U << 6);
static_assert(proto::drive_status::kSaturated == 1U << 7);
static_assert(static_cast<int>(DriveMode::kJointImpedance) == static_cast<int>(proto::Mode::kJointImpedance));
static_assert(static_cast<int>(DriveMode::kTorque) == static_cast<int>(proto::Mode::kTorque));

SafetyConfig safety_config(const config::Config& c) {
  return make_safety_config(c, c.daemon.stand_posture, c.daemon.stand_up_duration,
                            c.daemon.sit_down_duration);
}

std::uint64_t ticks_of(double seconds, double period) {
  return static_cast<std::uint64_t>(std::ceil(seconds / period - 1e-9));
}

IntakeLimits intake_limits(const config::Config& c) {
  IntakeLimits l;
  l.max_age_us = c.daemon.requests.max_age.count();
  l.max_future_us = c.daemon.requests.max_future.count();
  l.max_vx = c.daemon.requests.max_vx;
  l.max_vy = c.daemon.requests.max_vy;
  l.max_yaw_rate = c.daemon.requests.max_yaw_rate;
  return l;
}

}  // namespace

legd_robot_info robot_info_from(const config::Config& config) {
  std::vector<double> tl, vl, lo, up;
  for (const auto& l : config.drives.limits) {
    tl.push_back(l.torque);
    vl.push_back(l.velocity);
    lo.push_back(l.position_lower);
    up.push_back(l.position_upper);
  }
  const double period = static_cast<double>(config.loop.period().count()) * 1e-9;
  return controller::make_robot_info(config.robot.urdf, config.robot.joint_order, tl, vl, lo, up, period);
}

estimator::EstimatorParams estimator_params_from(const config::Config& config,
                                                 const dynamics::Model& model) {
  return estimator::params_from(config.estimator.values, model);
}

DaemonCore::DaemonCore(const config::Config& config, drivers::RobotInterface& robot,
                       const dynamics::Model& model,
                       std::unique_ptr<controller::ControllerInstance> controller,
                       const CoreOptions& options)
    : joints_(static_cast<std::uint32_t>(config.num_joints())),
      period_s_(static_cast<double>(config.loop.period().count()) * 1e-9),
      robot_(robot),
      estimator_(model, estimator_params_from(config, model)),
      safety_(safety_config(config), &events_),
      validator_(make_validator_limits(config)),
      bus_health_(config.can.buses.size(), BusHealthPolicy{}),
      hold_(ticks_of(config.daemon.command_timeout, period_s_)),
      intake_limits_(intake_limits(config)),
      runner_(options.plugin_budget_us > 0 ? options.plugin_budget_us : config.controller.update_budget.count(),
              options.plugin_wait_us),
      controller_(std::move(controller)) {
  if (joints_ != estimator::kNumJoints) {
    throw std::invalid_argument("legd: the daemon's estimator needs 12 joints, the config has " +
                                std::to_string(joints_));
  }
  fault_limits_.max_reply_age_ticks = static_cast<std::uint32_t>(config.daemon.max_reply_age_ticks);
  fault_limits_.fault_status_bits = config.daemon.fault_status_bits;
  fault_limits_.overrun_limit = static_cast<std::uint32_t>(config.loop.overrun_limit);
  fault_limits_.check_joint_limits = true;
  for (std::size_t j = 0; j < config.drives.limits.size() && j < kScanMaxJoints; ++j) {
    fault_limits_.position_lower[j] = config.drives.limits[j].position_lower;
    fault_limits_.position_upper[j] = config.drives.limits[j].position_upper;
    fault_limits_.velocity[j] = config.drives.limits[j].velocity;
  }

  // Parameters: the daemon's own, then the controller's ("controller/<name>").
  params_.add({"daemon/height_offset", "m", -0.1, 0.1, 0, ParamOwner::kDaemon,
               static_cast<std::uint32_t>(DaemonParam::kHeightOffset)});
  param_defaults_.push_back(0.0);
  param_initial_.push_back(0.0);
  param_descriptions_.push_back("torso height offset added to the controller's nominal height");
  params_.add({"daemon/command_timeout", "s", period_s_, 10.0, 0, ParamOwner::kDaemon,
               static_cast<std::uint32_t>(DaemonParam::kCommandTimeout)});
  param_defaults_.push_back(config.daemon.command_timeout);
  param_initial_.push_back(config.daemon.command_timeout);
  param_descriptions_.push_back("a velocity command not renewed within this means stand still");
  if (controller_) {
    controller_name_ = controller_->plugin().name();
    params_.add_controller_params(controller_->params(), "controller/");
    for (const auto& p : controller_->params()) {
      double v = p.default_value;
      (void)controller_->get_param(p.index, v);
      param_defaults_.push_back(p.default_value);
      param_initial_.push_back(v);
      param_descriptions_.push_back(p.description);
      (void)envelope_.set(p.name, v);  // envelope.* (read-only): docs/plugin-api.md
    }
    if (!envelope_.valid()) envelope_ = {};
  }

  plugin_state_.period = period_s_;
  plugin_state_.joint_count = joints_;
  record_.num_joints = joints_;
  est_in_.dt = period_s_;
}

DaemonCore::~DaemonCore() {
  // A crashed or hung plugin: its instance (and so its library) must stay as it is, the
  // worker may still be in its code. Leaked on purpose; the process is about to end.
  if (runner_.busy()) (void)controller_.release();
  // Switches still in flight (the threads have stopped): delete what the rings hold.
  controller::ControllerInstance* c = nullptr;
  while (offered_.try_pop(c)) delete c;
  while (retired_.try_pop(c)) delete c;
}

std::string DaemonCore::replacement_problem(const controller::ControllerInstance& next) const {
  if (next.state() != controller::Lifecycle::kConfigured) {
    return std::string("the new controller is ") + controller::lifecycle_name(next.state()) +
           ", not configured";
  }
  std::vector<const ParamSpec*> running;
  for (const ParamSpec& p : params_.all()) {
    if (p.owner == ParamOwner::kController) running.push_back(&p);
  }
  const auto offered = next.params();
  const std::string who = "controller '" + next.plugin().name() + "' (" + next.plugin().path().string() + ")";
  const std::string restart = "; a different parameter table needs a restart of legd";
  if (offered.size() != running.size()) {
    return who + " declares " + std::to_string(offered.size()) + " parameters, the running one " +
           std::to_string(running.size()) + restart;
  }
  for (std::size_t i = 0; i < offered.size(); ++i) {
    const controller::ParamInfo& a = offered[i];
    const ParamSpec& b = *running[i];
    const std::string name = "controller/" + a.name;
    std::string what;
    if (name != b.name) {
      what = "is '" + name + "' where the running table has '" + b.name + "'";
    } else if (a.unit != b.unit) {
      what = "has unit '" + a.unit + "', the running one '" + b.unit + "'";
    } else if (a.min != b.min || a.max != b.max) {
      what = "has range [" + std::to_string(a.min) + ", " + std::to_string(a.max) + "], the running one [" +
             std::to_string(b.min) + ", " + std::to_string(b.max) + "]";
    } else if (a.flags != b.flags || a.index != b.index) {
      what = "has other flags or another index";
    }
    if (!what.empty()) return who + ": parameter " + std::to_string(i) + " " + what + restart;
  }
  return "";
}

bool DaemonCore::offer_controller(std::unique_ptr<controller::ControllerInstance>& next) {
  if (!next) throw std::invalid_argument("offer_controller: no controller");
  if (const std::string why = replacement_problem(*next); !why.empty()) throw std::invalid_argument(why);
  if (in_flight_ != nullptr) return false;
  controller::ControllerInstance* raw = next.get();
  if (!offered_.try_push(raw)) return false;  // cannot happen with one switch in flight
  in_flight_ = raw;
  (void)next.release();
  return true;
}

std::unique_ptr<controller::ControllerInstance> DaemonCore::take_retired() {
  controller::ControllerInstance* old = nullptr;
  if (in_flight_ == nullptr || !retired_.try_pop(old)) return nullptr;
  controller_name_ = in_flight_->plugin().name();
  in_flight_ = nullptr;
  return std::unique_ptr<controller::ControllerInstance>(old);
}

bool DaemonCore::maybe_switch_controller(std::uint64_t tick) noexcept {
  if (offered_.empty() || runner_.busy()) return false;
  const State state = safety_.state();
  const bool active = controller_ && controller_->state() == controller::Lifecycle::kActive;
  if (state == State::kControl && active) {
    // Standing still by the running controller's own plan: four feet down, no walking
    // command (a gait that is finishing its last step still plans a swing).
    if (plugin_state_.command.mode != LEGD_MODE_STAND || !have_plan_) return false;
    for (std::size_t f = 0; f < LEGD_NUM_FEET; ++f) {
      if (planned_stance_[f] == 0) return false;
    }
  }
  controller::ControllerInstance* next = nullptr;
  if (!offered_.try_pop(next)) return false;
  if (active) (void)call_plugin(PluginCall::kDeactivate, *controller_, /*quiet=*/true);
  controller::ControllerInstance* old = controller_.release();
  controller_.reset(next);
  (void)retired_.try_push(old);  // room: one switch in flight, the main thread drains
  ++totals_.controller_switches;
  EventRecord e;
  e.code = EventCode::kControllerSwitched;
  e.detail = static_cast<std::int32_t>(totals_.controller_switches);
  e.from = state;
  e.to = state;
  safety_.record(e);
  // The telemetry's copy of the parameter values: the new instance's, in table order.
  const auto specs = params_.all();
  for (std::uint32_t i = 0; i < specs.size(); ++i) {
    if (specs[i].owner != ParamOwner::kController) continue;
    AckRecord a;
    a.tick = tick;
    a.utime_us = record_.utime_us;
    a.refresh = true;
    a.table_index = i;
    const PluginCallResult g = call_plugin(PluginCall::kGetParam, *controller_, true, specs[i].index);
    a.ok = g.ok();
    a.value = g.value;
    if (!acks_.try_push(a)) ++totals_.acks_dropped;
  }
  return state == State::kControl && active;
}

PluginCallResult DaemonCore::call_plugin(PluginCall kind, controller::ControllerInstance& c, bool quiet,
                                         std::uint32_t index, double value) noexcept {
  PluginCallResult r = runner_.call(kind, c, &plugin_state_, &out_, index, value);
  if (r.ok() || quiet) return r;
  // A parameter the plugin refuses is the ack's business, not a fault; a parameter call
  // that overran, crashed or threw is one.
  const bool param_call = kind == PluginCall::kSetParam || kind == PluginCall::kGetParam;
  if (param_call && r.outcome == PluginOutcome::kOk && r.status != controller::kStatusThrew) return r;
  const auto us = static_cast<std::int32_t>(std::min<std::int64_t>(r.elapsed_us, 2'000'000'000));
  if (r.outcome == PluginOutcome::kCrashed || (r.outcome == PluginOutcome::kBusy && r.signal != 0)) {
    ++totals_.plugin_crashes;
    safety_.fault(Fault::kPluginCrashed, -1, r.signal);
  } else if (r.outcome != PluginOutcome::kOk) {  // over its budget, or still not back
    ++totals_.plugin_overruns;
    safety_.fault(Fault::kPluginOverrun, -1, us);
  } else if (r.status == controller::kStatusThrew) {
    ++totals_.plugin_throws;
    safety_.fault(Fault::kPluginThrew, -1, 0);
  } else {
    ++totals_.plugin_failures;
    safety_.fault(Fault::kPluginError, -1, r.status);
  }
  return r;
}

void DaemonCore::begin_tick(const LoopTick& /*t*/, std::int64_t utime_us) noexcept {
  record_.utime_us = utime_us;
  robot_.begin_tick();
}

void DaemonCore::collect() noexcept { robot_.collect(); }

bool DaemonCore::replies_complete() const noexcept {
  const drivers::RobotState& s = robot_.state();
  for (std::uint32_t j = 0; j < joints_ && j < LEGD_MAX_JOINTS; ++j) {
    if (s.joints[j].age_ticks != 0) return false;
  }
  return s.imu.age_ticks == 0;
}

void DaemonCore::read_inputs(std::uint64_t /*tick*/) noexcept {
  const drivers::RobotState& s = robot_.state();
  for (std::uint32_t j = 0; j < joints_ && j < LEGD_MAX_JOINTS; ++j) {
    const drivers::JointSignal& js = s.joints[j];
    q_[j] = js.age_ticks == drivers::kNeverReceived ? std::nan("") : js.state.position;
    dq_[j] = js.state.velocity;
    tau_[j] = js.state.torque;
    ages_[j] = js.age_ticks;
    status_[j] = js.state.status;
    if (js.age_ticks != 0) ++totals_.replies_missing;
    record_.q[j] = q_[j];
    record_.dq[j] = dq_[j];
    record_.tau[j] = tau_[j];
    record_.temperature[j] = js.state.temperature;
    record_.drive_status[j] = js.state.status;
    record_.drive_mode[j] = static_cast<std::uint8_t>(js.state.mode);
    record_.age_ticks[j] = js.age_ticks;
  }
  if (s.imu.age_ticks != 0) ++totals_.replies_missing;
  for (int i = 0; i < 4; ++i) record_.imu_quat_WI[static_cast<std::size_t>(i)] = s.imu.state.quaternion[static_cast<std::size_t>(i)];
  record_.imu_omega_I = s.imu.state.angular_velocity;
  record_.imu_accel_I = s.imu.state.linear_acceleration;
  record_.imu_age_ticks = s.imu.age_ticks;
  record_.imu_status = s.imu.state.status;
  record_.replies_missing = totals_.replies_missing;
}

void DaemonCore::scan_buses(std::uint64_t tick, FaultScan& fs) noexcept {
  const std::size_t n = std::min(robot_.num_buses(), BusHealthMonitor::kMaxBuses);
  record_.num_buses = static_cast<std::uint32_t>(n);
  for (std::size_t b = 0; b < n; ++b) {
    const drivers::BusCounters& c = robot_.bus_counters(b);
    bus_samples_[b] = {static_cast<std::uint8_t>(c.controller_state), c.tx_no_buffer + c.tx_would_block + c.tx_errors,
                       c.rx_overflow + c.controller_overflow};
    BusHealthRecord& r = record_.buses[b];
    r.controller_state = static_cast<std::uint8_t>(c.controller_state);
    r.tx_frames = c.tx_frames;
    r.tx_dropped = c.tx_dropped;
    r.tx_no_buffer = c.tx_no_buffer;
    r.tx_would_block = c.tx_would_block;
    r.tx_errors = c.tx_errors;
    r.rx_frames = c.rx_frames;
    r.rx_overflow = c.rx_overflow;
    r.rx_error_frames = c.rx_error_frames;
    r.rx_bad_frames = c.rx_bad_frames;
    r.rx_errors = c.rx_errors;
    r.bus_off = c.bus_off;
    r.error_passive = c.error_passive;
    r.error_warning = c.error_warning;
    r.controller_overflow = c.controller_overflow;
  }
  std::span<const std::int16_t> recovered;
  for (const BusWarning& w : bus_health_.update(tick, {bus_samples_.data(), n}, fs.faults, fs.details, recovered)) {
    EventRecord e;
    e.code = EventCode::kBusWarning;
    e.severity = Severity::kWarning;
    e.from = e.to = safety_.state();
    e.joint = w.bus;
    e.detail = static_cast<std::int32_t>(w.count);
    e.aux = w.kind;
    safety_.record(e);
  }
  for (const std::int16_t b : recovered) {
    EventRecord e;
    e.code = EventCode::kBusRecovered;
    e.severity = Severity::kInfo;
    e.from = e.to = safety_.state();
    e.detail = b;
    safety_.record(e);
  }
  for (std::size_t b = 0; b < n; ++b) record_.buses[b].tx_fail_run = bus_health_.tx_fail_run(b);
}

void DaemonCore::run_estimator(std::uint64_t tick) noexcept {
  const drivers::RobotState& s = robot_.state();
  const bool imu_ok = s.imu.age_ticks == 0 &&
                      (s.imu.state.status & proto::imu_status::kOrientationInvalid) == 0;
  bool joints_ok = true;
  for (std::uint32_t j = 0; j < joints_ && j < LEGD_MAX_JOINTS; ++j) {
    joints_ok = joints_ok && s.joints[j].age_ticks != drivers::kNeverReceived;
    est_in_.q[j] = q_[j];
    est_in_.dq[j] = dq_[j];
    tau12_[j] = tau_[j];
  }
  const auto& iq = s.imu.state.quaternion;
  est_in_.quat_WI = Eigen::Vector4d(iq[0], iq[1], iq[2], iq[3]);
  est_in_.omega_I = Eigen::Vector3d(s.imu.state.angular_velocity[0], s.imu.state.angular_velocity[1],
                                    s.imu.state.angular_velocity[2]);
  est_in_.accel_I = Eigen::Vector3d(s.imu.state.linear_acceleration[0],
                                    s.imu.state.linear_acceleration[1],
                                    s.imu.state.linear_acceleration[2]);
  if (!imu_ok || !joints_ok) {
    ++totals_.estimator_rejected;
    return;  // nothing new to fuse; the estimate stays (and ages)
  }
  // Contact: in CONTROL the controller's plan of the previous tick, outside CONTROL the
  // detector (lying, standing up, sitting down: feet come and go with the load).
  if (estimator_.update(est_in_, tau12_, have_plan_ ? planned_stance_.data() : nullptr, tick, period_s_) ==
      estimator::HostEstimator::Result::kRefused) {
    ++totals_.estimator_rejected;
  }
}

void DaemonCore::fill_plugin_state(std::uint64_t tick) noexcept {
  legd_robot_state& st = plugin_state_;
  const drivers::RobotState& s = robot_.state();
  st.tick = tick;
  for (std::uint32_t j = 0; j < joints_ && j < LEGD_MAX_JOINTS; ++j) {
    st.q[j] = std::isfinite(q_[j]) ? q_[j] : 0.0;
    st.dq[j] = dq_[j];
    st.tau[j] = tau_[j];
    st.joint_age_ticks[j] = ages_[j];
    st.joint_valid[j] = ages_[j] <= fault_limits_.max_reply_age_ticks ? 1 : 0;
  }
  for (std::size_t i = 0; i < 4; ++i) st.imu.q_WI[i] = s.imu.state.quaternion[i];
  for (std::size_t i = 0; i < 3; ++i) {
    st.imu.omega_I[i] = s.imu.state.angular_velocity[i];
    st.imu.a_I[i] = s.imu.state.linear_acceleration[i];
  }
  st.imu.age_ticks = s.imu.age_ticks;
  // Usable: replied in time (as a joint must), and the IMU vouches for its readings.
  st.imu.valid = (s.imu.age_ticks <= fault_limits_.max_reply_age_ticks &&
                  (s.imu.state.status & (proto::imu_status::kOrientationInvalid | proto::imu_status::kSensorFault)) == 0)
                     ? 1
                     : 0;

  estimator_.fill(st.base, st.contact);
  st.contact.schedule_valid = 0;
  const estimator::EstimatorOutput& e = estimator_.estimator().output();

  const VelocityCommand v = hold_.get(tick);
  st.command.v_x = v.vx;
  st.command.v_y = v.vy;
  st.command.yaw_rate = v.yaw_rate;
  st.command.height_offset = height_offset_;
  st.command.mode = hold_.fresh(tick) && (v.vx != 0.0 || v.vy != 0.0 || v.yaw_rate != 0.0)
                        ? LEGD_MODE_WALK
                        : LEGD_MODE_STAND;

  // Telemetry copy of the estimate.
  record_.base_valid = st.base.valid != 0;
  for (std::size_t i = 0; i < 3; ++i) {
    record_.p_WB[i] = e.p_WB[static_cast<Eigen::Index>(i)];
    record_.v_WB[i] = e.v_WB[static_cast<Eigen::Index>(i)];
    record_.omega_B[i] = e.omega_B[static_cast<Eigen::Index>(i)];
    record_.covariance_diag[i] = e.covariance_diagonal[static_cast<Eigen::Index>(i)];
    record_.covariance_diag[6 + i] = e.covariance_diagonal[static_cast<Eigen::Index>(3 + i)];
    record_.covariance_diag[3 + i] = 0.0;  // orientation comes from the IMU: not filtered here
  }
  for (std::size_t i = 0; i < 4; ++i) record_.quat_WB[i] = e.quat_WB[static_cast<Eigen::Index>(i)];
  for (std::size_t f = 0; f < LEGD_NUM_FEET; ++f) {
    record_.contact[f] = est_in_.stance[f] >= 0.5 ? 1 : 0;
    record_.contact_probability[f] = static_cast<float>(est_in_.stance[f]);
  }
}

void DaemonCore::apply_param(const IntakeRequest& r, std::uint64_t tick) noexcept {
  AckRecord a;
  a.tick = tick;
  a.utime_us = record_.utime_us;
  a.request_id = r.request_id;
  a.request_utime = r.utime;
  a.is_set = r.kind == IntakeKind::kParamSet;
  a.all_params = r.all_params;
  const auto specs = params_.all();
  std::uint32_t table_index = 0;
  bool found = r.all_params;
  for (std::uint32_t i = 0; i < specs.size() && !found; ++i) {
    if (specs[i].owner == r.owner && specs[i].index == r.param_index) {
      table_index = i;
      found = true;
    }
  }
  a.table_index = table_index;
  const State now = safety_.state();
  if (found && a.is_set && !params_settable_in(now)) {
    // Gains change only where nothing is interpolating or latched (docs/daemon.md).
    a.ok = false;
    a.status = LEGD_STATUS_BAD_STATE;
    a.refused_in_state = true;
    a.state = now;
    if (r.owner == ParamOwner::kDaemon) {
      a.value = static_cast<DaemonParam>(r.param_index) == DaemonParam::kHeightOffset
                    ? height_offset_ : static_cast<double>(hold_.timeout()) * period_s_;
    } else if (controller_ && !runner_.busy()) {
      a.value = call_plugin(PluginCall::kGetParam, *controller_, true, r.param_index).value;
    }
  } else if (!found) {
    a.ok = false;
    a.status = LEGD_STATUS_INVALID_ARGUMENT;
  } else if (r.all_params) {
    a.ok = true;
  } else if (r.owner == ParamOwner::kDaemon) {
    const auto which = static_cast<DaemonParam>(r.param_index);
    if (a.is_set) {
      if (which == DaemonParam::kHeightOffset) height_offset_ = r.value;
      if (which == DaemonParam::kCommandTimeout) hold_.set_timeout(ticks_of(r.value, period_s_));
    }
    a.value = which == DaemonParam::kHeightOffset ? height_offset_
                                                   : static_cast<double>(hold_.timeout()) * period_s_;
    a.ok = true;
  } else if (controller_ && !runner_.busy()) {
    controller::Status st = LEGD_STATUS_OK;
    if (a.is_set) {
      const PluginCallResult c = call_plugin(PluginCall::kSetParam, *controller_, false, r.param_index, r.value);
      st = c.outcome == PluginOutcome::kOk ? c.status : LEGD_STATUS_FAILED;
    }
    const PluginCallResult g = call_plugin(PluginCall::kGetParam, *controller_, false, r.param_index);
    a.value = g.value;
    a.ok = st == LEGD_STATUS_OK && g.outcome == PluginOutcome::kOk;
    a.status = st;
  } else {
    a.ok = false;
    a.status = LEGD_STATUS_BAD_STATE;
  }
  if (!acks_.try_push(a)) ++totals_.acks_dropped;
}

void DaemonCore::apply_request(const IntakeRequest& r, std::uint64_t tick) noexcept {
  if (r.kind == IntakeKind::kMode) {
    const Refusal why = safety_.request_raw(r.mode, r.request_id);
    // MODE_CONTROL carries the walking velocity, also when already in CONTROL.
    if (r.mode == static_cast<std::uint8_t>(Request::kControl) &&
        (why == Refusal::kNone || why == Refusal::kAlreadyInState)) {
      VelocityCommand v{r.vx, r.vy, r.yaw_rate};
      if (envelope_.valid()) clamp_command(v, r.request_id, tick);
      hold_.set(v, tick);
    } else if (why == Refusal::kNone) {
      hold_.clear();  // any other accepted transition forgets the velocity
    }
    if (why == Refusal::kNone && r.mode == static_cast<std::uint8_t>(Request::kStandUp)) {
      arming_ = true;  // the operator's decision to move: the drives may be re-armed
      arm_until_ = tick + kArmTicks;
    }
  } else {
    apply_param(r, tick);
  }
}

void DaemonCore::clamp_command(VelocityCommand& v, std::int64_t request_id, std::uint64_t tick) noexcept {
  const double n = controller::clamp_to_envelope(envelope_, v.vx, v.vy, v.yaw_rate);
  if (n <= 1.0) {
    clamping_ = false;
    return;
  }
  const bool onset = !clamping_;
  const bool changed = std::abs(n - clamp_reported_n_) > 0.1 * clamp_reported_n_ &&
                       tick - clamp_reported_tick_ >= static_cast<std::uint64_t>(1.0 / period_s_);
  clamping_ = true;
  if (!onset && !changed) return;
  clamp_reported_n_ = n;
  clamp_reported_tick_ = tick;
  ++totals_.commands_clamped;
  EventRecord e;
  e.code = EventCode::kCommandClamped;
  e.severity = Severity::kWarning;
  e.request = Request::kControl;
  e.request_id = request_id;
  e.from = e.to = safety_.state();
  e.detail = static_cast<std::int32_t>(std::lround(std::min(n, 2.0e6) * 1000.0));
  safety_.record(e);
}

void DaemonCore::apply_requests(std::uint64_t tick) noexcept {
  for (const IntakeRequest& r : scripted_) apply_request(r, tick);
  scripted_ = {};
  IntakeRequest r;
  while (intake_.try_pop(r)) apply_request(r, tick);
}

void DaemonCore::choose_commands() noexcept {
  const SafetyOutput& o = safety_.output();
  if (o.state == State::kControl && record_.controller_ran) {
    for (std::uint32_t j = 0; j < joints_ && j < LEGD_MAX_JOINTS; ++j) {
      drivers::JointCommand& c = commands_[j];
      // The validator let a solver's rounding at the limit through (1e-9 relative); the
      // drivers take the limit exactly, so that rounding is snapped to it. Nothing
      // further over the limit gets here.
      const double limit = validator_.limits().torque_limit[j];
      if (std::abs(out_.tau[j]) > limit) out_.tau[j] = std::copysign(limit, out_.tau[j]);
      if (out_.joint_mode[j] == LEGD_JOINT_MODE_IMPEDANCE) {
        c = {proto::Mode::kJointImpedance, out_.tau[j], out_.q_des[j], out_.dq_des[j], out_.kp[j], out_.kd[j], arming_};
      } else {
        c = {proto::Mode::kTorque, out_.tau[j], 0.0, 0.0, 0.0, 0.0, arming_};
      }
    }
    return;
  }
  for (std::uint32_t j = 0; j < joints_ && j < LEGD_MAX_JOINTS; ++j) {
    const JointSetpoint& s = o.joints[j];
    commands_[j] = {static_cast<proto::Mode>(s.mode), s.torque, s.position, s.velocity, s.kp, s.kd, arming_};
  }
}

void DaemonCore::send_and_record(std::uint64_t tick) noexcept {
  choose_commands();
  drivers::CommandResult res = robot_.send_commands({commands_.data(), joints_});
  if (!res.ok() && safety_.state() == State::kControl) {
    // The plugin's output passed our checks but not the drivers' (e.g. a q_des beyond
    // the position limits): nothing went out; damp from this very tick.
    ++totals_.commands_refused;
    safety_.fault(Fault::kValidationFailed, static_cast<std::int16_t>(res.joint),
                  1000 + static_cast<std::int32_t>(res.error));
    record_.controller_ran = false;
    choose_commands();
    res = robot_.send_commands({commands_.data(), joints_});
  }
  if (!res.ok()) ++totals_.commands_refused;
  // A set the buses did not all take (ENOBUFS, ...) was not sent, whatever was validated.
  if (res.ok() && res.frames_sent < robot_.command_frames()) {
    totals_.command_frames_not_sent += robot_.command_frames() - res.frames_sent;
  }
  record_.commands_sent = res.ok() && res.frames_sent == robot_.command_frames();
  record_.command_frames_not_sent = totals_.command_frames_not_sent;
  const auto sent = robot_.last_commands();
  for (std::uint32_t j = 0; j < joints_ && j < sent.size(); ++j) {
    record_.cmd_mode[j] = static_cast<std::uint8_t>(sent[j].mode);
    record_.cmd_tau[j] = sent[j].torque;
    record_.cmd_q[j] = sent[j].position;
    record_.cmd_dq[j] = sent[j].velocity;
    record_.cmd_kp[j] = sent[j].kp;
    record_.cmd_kd[j] = sent[j].kd;
  }
  record_.tick = tick;
  record_.state = safety_.state();
  record_.armed = safety_.armed();
  record_.events_dropped = safety_.events_dropped();
  record_.estimator_rejected = totals_.estimator_rejected;
  record_.telemetry_dropped = totals_.telemetry_dropped;
  if (!telemetry_.try_push(record_)) ++totals_.telemetry_dropped;
}

void DaemonCore::end_tick(const LoopTick& t, std::uint32_t consecutive_overruns) noexcept {
  const std::uint64_t tick = t.tick;
  ++totals_.ticks;
  record_.skipped_periods += t.skipped;
  read_inputs(tick);

  FaultScanExtra extra;
  extra.q = {q_.data(), joints_};
  extra.dq = {dq_.data(), joints_};
  extra.imu_age_ticks = robot_.state().imu.age_ticks;
  extra.check_imu = true;
  FaultScan scan = scan_faults({ages_.data(), joints_}, {status_.data(), joints_},
                               consecutive_overruns, extra, fault_limits_);
  scan_buses(tick, scan);
  // A drive that is not armed where it must follow (its watchdog tripped, the latch
  // holds: docs/can-protocol.md, "Re-arm") is a drive fault, outside the arming window.
  bool all_armed = true;
  for (std::uint32_t j = 0; j < joints_; ++j) {
    if (ages_[j] > fault_limits_.max_reply_age_ticks) continue;
    if ((status_[j] & proto::drive_status::kWatchdogTripped) == 0) continue;
    all_armed = false;
    const State st = safety_.state();
    const bool follows = st == State::kStandUp || st == State::kControl || st == State::kSitDown;
    constexpr std::size_t b = fault_bit(Fault::kDriveFault);
    if (follows && !arming_ && (scan.faults & mask(Fault::kDriveFault)) == 0) {
      scan.faults |= mask(Fault::kDriveFault);
      scan.details[b] = {static_cast<std::int16_t>(j), static_cast<std::int32_t>(status_[j])};
    }
  }
  if (arming_ && (all_armed || tick > arm_until_)) arming_ = false;
  const State before = safety_.state();
  safety_.begin_tick(tick, {q_.data(), joints_}, scan.faults, scan.details);
  safety_.set_controller_usable(!runner_.busy());  // a late call may have come back since
  apply_requests(tick);
  if (safety_.state() == State::kStandUp && before != State::kStandUp) {
    estimator_.restart();  // a fresh start from the feet, not from lying
  }
  if (safety_.state() != State::kControl) have_plan_ = false;
  run_estimator(tick);
  fill_plugin_state(tick);

  const bool activate_switched = maybe_switch_controller(tick);

  record_.controller_ran = false;
  record_.fault_levels = scan.faults;
  const SafetyOutput& o = safety_.output();
  if (o.run_controller) {
    bool ok = false;
    if (!controller_) {
      ++totals_.plugin_failures;
      safety_.fault(Fault::kPluginError, -1, LEGD_STATUS_BAD_STATE);
    } else {
      ok = true;
      if (o.activate_controller) {
        validator_.reset({tau_.data(), joints_});
        if (!runner_.busy() && controller_->state() == controller::Lifecycle::kActive)
          (void)call_plugin(PluginCall::kDeactivate, *controller_, true);
        ok = call_plugin(PluginCall::kActivate, *controller_).ok();
      } else if (activate_switched) {
        ok = call_plugin(PluginCall::kActivate, *controller_).ok();  // the validator keeps its history
      }
      if (ok) ok = call_plugin(PluginCall::kUpdate, *controller_).ok();
    }
    if (!ok) {
      // the fault is raised (call_plugin): DAMPING's commands go out this tick
    } else {
      const ValidationResult vr = validator_.validate(out_, {q_.data(), joints_}, {dq_.data(), joints_});
      if (!vr.ok()) {
        ++totals_.validation_failures;
        safety_.fault(Fault::kValidationFailed, static_cast<std::int16_t>(vr.joint), vr.code());
      } else {
        record_.controller_ran = true;
        record_.status = out_.status;
        for (std::size_t f = 0; f < LEGD_NUM_FEET; ++f) planned_stance_[f] = out_.status.contact[f];
        have_plan_ = true;
        ++totals_.control_ticks;
        const double* e = out_.status.torso_position_error;
        totals_.torso_position_error_sq += e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
        totals_.torso_height_error_sq += e[2] * e[2];
        const double* r = out_.status.torso_orientation_error;
        totals_.torso_orientation_error_sq += r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
      }
    }
  }
  if (safety_.state() != State::kControl && controller_ && !runner_.busy() &&
      controller_->state() == controller::Lifecycle::kActive) {
    (void)call_plugin(PluginCall::kDeactivate, *controller_, true);
  }
  safety_.set_controller_usable(!runner_.busy());
  send_and_record(tick);
}

}  // namespace legd::daemon
