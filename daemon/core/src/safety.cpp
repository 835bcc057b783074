// SafetyMachine (safety.hpp): transition table, fault handling, interpolated set-points.
#include "legd/daemon/safety.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "legd/config/config.hpp"

namespace legd::daemon {

namespace {

EventCode code_of(Fault f) noexcept {
  switch (f) {
    case Fault::kDriveStale: return EventCode::kFaultDriveStale;
    case Fault::kOverruns: return EventCode::kFaultOverruns;
    case Fault::kPluginError: return EventCode::kFaultPluginError;
    case Fault::kValidationFailed: return EventCode::kFaultValidation;
    case Fault::kDriveFault: return EventCode::kFaultDriveFault;
    case Fault::kPluginOverrun: return EventCode::kFaultPluginOverrun;
    case Fault::kPluginCrashed: return EventCode::kFaultPluginCrashed;
    case Fault::kPluginThrew: return EventCode::kFaultPluginThrew;
    case Fault::kImuStale: return EventCode::kFaultImuStale;
    case Fault::kPositionLimit: return EventCode::kFaultPositionLimit;
    case Fault::kVelocityLimit: return EventCode::kFaultVelocityLimit;
    case Fault::kBusOff: return EventCode::kFaultBusOff;
    case Fault::kBusErrorPassive: return EventCode::kFaultBusErrorPassive;
    case Fault::kBusTxFull: return EventCode::kFaultBusTxFull;
  }
  return EventCode::kFaultPluginError;
}

// Minimum-jerk profile s(x) = 10x^3 - 15x^4 + 6x^5 on x in [0, 1] and its derivative.
double min_jerk(double x) noexcept { return x * x * x * (10.0 + x * (-15.0 + 6.0 * x)); }
double min_jerk_rate(double x) noexcept { return 30.0 * x * x * (1.0 - x) * (1.0 - x); }

void check_gains(const std::array<double, kMaxJoints>& g, std::uint32_t n, const char* what) {
  for (std::uint32_t i = 0; i < n; ++i) {
    if (!std::isfinite(g[i]) || g[i] < 0.0) {
      throw std::invalid_argument(std::string("SafetyConfig: ") + what + "[" + std::to_string(i) +
                                  "] must be finite and >= 0, is " + std::to_string(g[i]));
    }
  }
}

}  // namespace

SafetyMachine::TableEntry SafetyMachine::table(State from, Request r) noexcept {
  using S = State;
  using R = Request;
  if (static_cast<std::size_t>(r) >= kRequestCount) return {Refusal::kUnknownRequest, from};
  if (from == S::kEstop) {
    if (r == R::kClearEstop) return {Refusal::kNone, S::kDamping};
    if (r == R::kEstop) return {Refusal::kAlreadyInState, from};
    return {Refusal::kEstopLatched, from};
  }
  // Requests that ask for the state we are in.
  if (static_cast<std::uint8_t>(r) == static_cast<std::uint8_t>(from)) {
    return {Refusal::kAlreadyInState, from};
  }
  switch (r) {
    case R::kEstop: return {Refusal::kNone, S::kEstop};  // from every state
    case R::kClearEstop: return {Refusal::kNotInEstop, from};
    case R::kDamping: return {Refusal::kNone, S::kDamping};  // from every (non-estop) state
    case R::kIdle:  // drives off only from DAMPING: never drop a standing robot
      return from == S::kDamping ? TableEntry{Refusal::kNone, S::kIdle}
                                 : TableEntry{Refusal::kWrongState, from};
    case R::kStandUp:
      return from == S::kDamping ? TableEntry{Refusal::kNone, S::kStandUp}
                                 : TableEntry{Refusal::kWrongState, from};
    case R::kControl:  // CONTROL is entered only at the end of STAND_UP
      return {Refusal::kWrongState, from};
    case R::kSitDown:
      return (from == S::kStandUp || from == S::kControl) ? TableEntry{Refusal::kNone, S::kSitDown}
                                                          : TableEntry{Refusal::kWrongState, from};
  }
  return {Refusal::kUnknownRequest, from};
}

SafetyConfig make_safety_config(const config::Config& config, std::span<const double> stand_posture,
                                double stand_up_duration_s, double sit_down_duration_s) {
  const std::size_t n = config.num_joints();
  if (n == 0 || n > kMaxJoints) {
    throw std::invalid_argument("make_safety_config: " + std::to_string(n) + " joints (1.." +
                                std::to_string(kMaxJoints) + " supported)");
  }
  if (stand_posture.size() != n || config.gains.stand_up.kp.size() != n ||
      config.gains.stand_up.kd.size() != n || config.gains.damping.kd.size() != n) {
    throw std::invalid_argument("make_safety_config: stand posture or gains do not have " +
                                std::to_string(n) + " entries");
  }
  if (!(stand_up_duration_s > 0.0) || !(sit_down_duration_s > 0.0) ||
      !std::isfinite(stand_up_duration_s) || !std::isfinite(sit_down_duration_s)) {
    throw std::invalid_argument("make_safety_config: durations must be finite and > 0 s");
  }
  if (config.loop.rate_hz <= 0)
    throw std::invalid_argument("make_safety_config: loop.rate_hz <= 0");
  SafetyConfig c;
  c.joint_count = static_cast<std::uint32_t>(n);
  c.period = 1.0 / static_cast<double>(config.loop.rate_hz);
  for (std::size_t i = 0; i < n; ++i) {
    c.stand_posture[i] = stand_posture[i];
    c.stand_kp[i] = config.gains.stand_up.kp[i];
    c.stand_kd[i] = config.gains.stand_up.kd[i];
    c.damping_kd[i] = config.gains.damping.kd[i];
  }
  const double rate = config.loop.rate_hz;
  c.stand_up_ticks = static_cast<std::uint64_t>(std::ceil(stand_up_duration_s * rate - 1e-9));
  c.sit_down_ticks = static_cast<std::uint64_t>(std::ceil(sit_down_duration_s * rate - 1e-9));
  if (c.stand_up_ticks == 0) c.stand_up_ticks = 1;
  if (c.sit_down_ticks == 0) c.sit_down_ticks = 1;
  return c;
}

SafetyMachine::SafetyMachine(const SafetyConfig& config, EventRing* events)
    : config_(config), events_(events) {
  const std::uint32_t n = config.joint_count;
  if (n == 0 || n > kMaxJoints) {
    throw std::invalid_argument("SafetyConfig: joint_count " + std::to_string(n) + " outside 1.." +
                                std::to_string(kMaxJoints));
  }
  if (!(config.period > 0.0) || !std::isfinite(config.period)) {
    throw std::invalid_argument("SafetyConfig: period must be finite and > 0 s");
  }
  if (config.stand_up_ticks == 0 || config.sit_down_ticks == 0) {
    throw std::invalid_argument("SafetyConfig: stand_up_ticks and sit_down_ticks must be >= 1");
  }
  for (std::uint32_t i = 0; i < n; ++i) {
    if (!std::isfinite(config.stand_posture[i])) {
      throw std::invalid_argument("SafetyConfig: stand_posture[" + std::to_string(i) +
                                  "] is not finite");
    }
  }
  check_gains(config.stand_kp, n, "stand_kp");
  check_gains(config.stand_kd, n, "stand_kd");
  check_gains(config.damping_kd, n, "damping_kd");
  out_.joint_count = n;
}

void SafetyMachine::record(const EventRecord& e) noexcept {
  EventRecord r = e;
  r.sequence = sequence_++;
  r.tick = tick_;
  if (events_ == nullptr || !events_->try_push(r)) ++events_dropped_;
}

void SafetyMachine::enter(State to, EventCode code, Request r, std::int64_t request_id,
                          std::int16_t joint, std::int32_t detail, Severity severity) noexcept {
  EventRecord e;
  e.request_id = request_id;
  e.code = code;
  e.detail = detail;
  e.severity = severity;
  e.from = state_;
  e.to = to;
  e.request = r;
  e.joint = joint;
  record(e);
  if (to == state_) return;  // a fault kept in DAMPING/ESTOP: recorded, nothing else
  if (to == State::kStandUp) {
    lying_ = q_;
    start_ = q_;
  } else if (to == State::kSitDown) {
    start_ = q_;
  }
  state_ = to;
  entry_tick_ = tick_;
}

bool SafetyMachine::measured_posture_finite() const noexcept {
  for (std::uint32_t i = 0; i < config_.joint_count; ++i) {
    if (!std::isfinite(q_[i])) return false;
  }
  return true;
}

void SafetyMachine::begin_tick(std::uint64_t tick, std::span<const double> q_measured,
                               FaultMask faults, std::int16_t fault_joint,
                               std::int32_t fault_detail) noexcept {
  std::array<FaultInfo, kFaultCount> details;
  details.fill(FaultInfo{fault_joint, fault_detail});
  begin_tick(tick, q_measured, faults, details);
}

void SafetyMachine::begin_tick(std::uint64_t tick, std::span<const double> q_measured,
                               FaultMask faults,
                               const std::array<FaultInfo, kFaultCount>& details) noexcept {
  tick_ = tick;
  for (std::uint32_t i = 0; i < config_.joint_count; ++i) {
    q_[i] = i < q_measured.size() ? q_measured[i] : std::nan("");
  }
  faults &= kAllFaults;
  const FaultMask onsets = faults & ~fault_levels_;
  fault_levels_ = faults;
  for (std::size_t b = 0; b < kFaultCount; ++b) {
    if ((onsets & (1U << b)) != 0) fault(static_cast<Fault>(1U << b), details[b].joint, details[b].detail);
  }
  // An interpolation that output progress 1 last tick is done.
  if (state_ == State::kStandUp && tick_ - entry_tick_ > config_.stand_up_ticks) {
    enter(State::kControl, EventCode::kStandUpComplete, Request::kControl, -1, -1, 0,
          Severity::kInfo);
  } else if (state_ == State::kSitDown && tick_ - entry_tick_ > config_.sit_down_ticks) {
    enter(State::kDamping, EventCode::kSitDownComplete, Request::kDamping, -1, -1, 0,
          Severity::kInfo);
  }
}

Refusal SafetyMachine::request(Request r, std::int64_t request_id) noexcept {
  TableEntry t = table(state_, r);
  if (!armed_ && t.refusal == Refusal::kNone && t.to != State::kIdle) {
    t.refusal = Refusal::kNotArmed;  // drives stay off: real-time set-up failed
  }
  if (t.refusal == Refusal::kNone && t.to == State::kStandUp) {
    if ((fault_levels_ & kAllFaults) != 0) {
      t.refusal = Refusal::kFaultActive;
    } else if (!measured_posture_finite()) {
      t.refusal = Refusal::kInvalidPosture;
    } else if (!controller_usable_) {
      t.refusal = Refusal::kPluginUnusable;
    }
  }
  if (t.refusal == Refusal::kAlreadyInState) {
    return t.refusal;  // a repeated request (MODE_CONTROL at 20 Hz with velocities): no event
  }
  if (t.refusal != Refusal::kNone) {
    EventRecord e;
    e.request_id = request_id;
    e.code = EventCode::kRequestRefused;
    e.severity = Severity::kWarning;
    e.from = state_;
    e.to = state_;
    e.request = r;
    e.refusal = t.refusal;
    record(e);
    return t.refusal;
  }
  enter(t.to, EventCode::kRequestAccepted, r, request_id, -1, 0,
        t.to == State::kEstop ? Severity::kError : Severity::kInfo);
  return Refusal::kNone;
}

Refusal SafetyMachine::request_raw(std::int32_t requested_mode, std::int64_t request_id) noexcept {
  if (requested_mode < 0 || requested_mode >= static_cast<std::int32_t>(kRequestCount)) {
    EventRecord e;
    e.request_id = request_id;
    e.code = EventCode::kRequestRefused;
    e.severity = Severity::kWarning;
    e.from = state_;
    e.to = state_;
    e.refusal = Refusal::kUnknownRequest;
    e.detail = requested_mode;
    record(e);
    return Refusal::kUnknownRequest;
  }
  return request(static_cast<Request>(requested_mode), request_id);
}

void SafetyMachine::fault(Fault f, std::int16_t joint, std::int32_t detail) noexcept {
  // ESTOP is latched and already damps; DAMPING stays DAMPING; IDLE keeps its drives
  // off (a fault never switches them on, armed or not). All record the fault.
  const State to = (state_ == State::kEstop || state_ == State::kIdle) ? state_ : State::kDamping;
  enter(to, code_of(f), Request::kDamping, -1, joint, detail, Severity::kError);
}

void SafetyMachine::fill_interpolation(const std::array<double, kMaxJoints>& from,
                                       const std::array<double, kMaxJoints>& to,
                                       std::uint64_t duration) noexcept {
  const std::uint64_t elapsed = tick_ - entry_tick_;
  const double x =
      elapsed >= duration ? 1.0 : static_cast<double>(elapsed) / static_cast<double>(duration);
  const double s = min_jerk(x);
  const double ds_dt =  // [1/s]
      x >= 1.0 ? 0.0 : min_jerk_rate(x) / (static_cast<double>(duration) * config_.period);
  out_.progress = x;
  for (std::uint32_t i = 0; i < config_.joint_count; ++i) {
    JointSetpoint& j = out_.joints[i];
    j.mode = DriveMode::kJointImpedance;
    j.torque = 0.0;
    j.position = from[i] + (to[i] - from[i]) * s;
    j.velocity = (to[i] - from[i]) * ds_dt;
    j.kp = config_.stand_kp[i];
    j.kd = config_.stand_kd[i];
  }
}

const SafetyOutput& SafetyMachine::output() noexcept {
  out_.state = state_;
  out_.run_controller = false;
  out_.activate_controller = false;
  out_.progress = 0.0;
  out_.joint_count = config_.joint_count;
  out_.joints = {};
  switch (state_) {
    case State::kIdle: break;  // every joint kOff, zero set-points
    case State::kDamping:
    case State::kEstop:
      for (std::uint32_t i = 0; i < config_.joint_count; ++i) {
        out_.joints[i].mode = DriveMode::kDamping;
        out_.joints[i].kd = config_.damping_kd[i];
      }
      break;
    case State::kStandUp:
      fill_interpolation(start_, config_.stand_posture, config_.stand_up_ticks);
      break;
    case State::kSitDown: fill_interpolation(start_, lying_, config_.sit_down_ticks); break;
    case State::kControl:
      out_.run_controller = true;
      out_.activate_controller = (tick_ == entry_tick_);
      out_.progress = 1.0;
      fill_interpolation(start_, config_.stand_posture, 0);  // hold the stand posture
      out_.progress = 1.0;
      break;
  }
  return out_;
}

}  // namespace legd::daemon
