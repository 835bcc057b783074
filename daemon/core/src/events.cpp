// Names and one-line descriptions of events (events.hpp).
#include "legd/daemon/events.hpp"

#include <cstdio>

namespace legd::daemon {

const char* state_name(State s) noexcept {
  switch (s) {
    case State::kIdle: return "IDLE";
    case State::kDamping: return "DAMPING";
    case State::kStandUp: return "STAND_UP";
    case State::kControl: return "CONTROL";
    case State::kSitDown: return "SIT_DOWN";
    case State::kEstop: return "ESTOP";
  }
  return "UNKNOWN";
}

const char* request_name(Request r) noexcept {
  switch (r) {
    case Request::kIdle: return "IDLE";
    case Request::kDamping: return "DAMPING";
    case Request::kStandUp: return "STAND_UP";
    case Request::kControl: return "CONTROL";
    case Request::kSitDown: return "SIT_DOWN";
    case Request::kEstop: return "ESTOP";
    case Request::kClearEstop: return "CLEAR_ESTOP";
  }
  return "UNKNOWN";
}

const char* fault_name(Fault f) noexcept {
  switch (f) {
    case Fault::kDriveStale: return "drive stale";
    case Fault::kOverruns: return "consecutive overruns";
    case Fault::kPluginError: return "plugin error";
    case Fault::kValidationFailed: return "output validation failed";
    case Fault::kDriveFault: return "drive fault";
    case Fault::kPluginOverrun: return "plugin overrun";
    case Fault::kPluginCrashed: return "plugin crashed";
    case Fault::kPluginThrew: return "plugin threw";
    case Fault::kImuStale: return "IMU stale";
    case Fault::kPositionLimit: return "joint position limit";
    case Fault::kVelocityLimit: return "joint velocity limit";
    case Fault::kBusOff: return "CAN bus-off";
    case Fault::kBusErrorPassive: return "CAN error-passive";
    case Fault::kBusTxFull: return "CAN transmit queue full";
  }
  return "unknown fault";
}

const char* refusal_name(Refusal r) noexcept {
  switch (r) {
    case Refusal::kNone: return "accepted";
    case Refusal::kAlreadyInState: return "already in that state";
    case Refusal::kWrongState: return "not allowed from the current state";
    case Refusal::kEstopLatched: return "estop latched (only CLEAR_ESTOP)";
    case Refusal::kNotInEstop: return "not in estop";
    case Refusal::kFaultActive: return "a fault is still present";
    case Refusal::kInvalidPosture: return "measured joint positions not finite";
    case Refusal::kUnknownRequest: return "unknown request";
    case Refusal::kNotArmed: return "not armed (real-time set-up failed, not a development run)";
    case Refusal::kPluginUnusable:
      return "the controller plugin crashed or still runs a call (restart legd)";
  }
  return "unknown refusal";
}

namespace {
const char* fault_of_code(EventCode c) noexcept {
  switch (c) {
    case EventCode::kFaultDriveStale: return fault_name(Fault::kDriveStale);
    case EventCode::kFaultOverruns: return fault_name(Fault::kOverruns);
    case EventCode::kFaultPluginError: return fault_name(Fault::kPluginError);
    case EventCode::kFaultValidation: return fault_name(Fault::kValidationFailed);
    case EventCode::kFaultDriveFault: return fault_name(Fault::kDriveFault);
    case EventCode::kFaultPluginOverrun: return fault_name(Fault::kPluginOverrun);
    case EventCode::kFaultPluginCrashed: return fault_name(Fault::kPluginCrashed);
    case EventCode::kFaultPluginThrew: return fault_name(Fault::kPluginThrew);
    case EventCode::kFaultImuStale: return fault_name(Fault::kImuStale);
    case EventCode::kFaultPositionLimit: return fault_name(Fault::kPositionLimit);
    case EventCode::kFaultVelocityLimit: return fault_name(Fault::kVelocityLimit);
    case EventCode::kFaultBusOff: return fault_name(Fault::kBusOff);
    case EventCode::kFaultBusErrorPassive: return fault_name(Fault::kBusErrorPassive);
    case EventCode::kFaultBusTxFull: return fault_name(Fault::kBusTxFull);
    default: return nullptr;
  }
}

// What a fault's detail means, for the event text: "reply age 3 ticks", ...
void fault_detail(const EventRecord& e, char* buf, std::size_t n) {
  const int d = static_cast<int>(e.detail);
  switch (e.code) {
    case EventCode::kFaultDriveStale:
      std::snprintf(buf, n, "joint %d, last reply %d ticks ago", e.joint, d);
      break;
    case EventCode::kFaultDriveFault:
      std::snprintf(buf, n, "joint %d, status bits 0x%04x%s", e.joint, static_cast<unsigned>(d),
                    (d & 0x10) != 0 ? ": watchdog tripped, not armed (STAND_UP re-arms)" : "");
      break;
    case EventCode::kFaultOverruns: std::snprintf(buf, n, "%d consecutive tick overruns", d); break;
    case EventCode::kFaultPluginOverrun:
      std::snprintf(buf, n, "the call took %d us or more, over its budget", d);
      break;
    case EventCode::kFaultPluginCrashed:
      std::snprintf(buf, n, "signal %d; the plugin is never called again, restart legd", d);
      break;
    case EventCode::kFaultPluginThrew: std::snprintf(buf, n, "an exception crossed the C ABI"); break;
    case EventCode::kFaultImuStale: std::snprintf(buf, n, "last IMU reply %d ticks ago", d); break;
    case EventCode::kFaultPositionLimit:
      std::snprintf(buf, n, "joint %d at %.3f rad", e.joint, d * 1e-3);
      break;
    case EventCode::kFaultVelocityLimit:
      std::snprintf(buf, n, "joint %d at %.3f rad/s", e.joint, d * 1e-3);
      break;
    case EventCode::kFaultBusOff:
    case EventCode::kFaultBusErrorPassive:
    case EventCode::kFaultBusTxFull: std::snprintf(buf, n, "bus %d", d); break;
    default: std::snprintf(buf, n, "joint %d, detail %d", e.joint, d); break;
  }
}
}  // namespace

const char* bus_warning_name(std::uint8_t w) noexcept {
  switch (w) {
    case kBusWarnRxOverflow: return "receive queue overflow (frames lost)";
    case kBusWarnErrorWarning: return "error counters at the warning level";
    case kBusWarnErrorPassive: return "error-passive";
    case kBusWarnTxDropped: return "commands not sent (transmit queue full)";
    case kBusWarnRestartFailed: return "bus-off restart refused by the kernel";
    default: return "bus condition";
  }
}

const char* event_source(const EventRecord& e) noexcept {
  if (e.code == EventCode::kControllerSwitched) return "daemon/controller";
  if (e.code == EventCode::kCommandClamped) return "daemon/command";
  if (e.code == EventCode::kBusWarning || e.code == EventCode::kBusRecovered) return "daemon/can";
  return fault_of_code(e.code) != nullptr ? "daemon/safety" : "daemon/mode";
}

std::string describe(const EventRecord& e) {
  char buf[256];
  if (const char* fault = fault_of_code(e.code)) {
    char what[160];
    fault_detail(e, what, sizeof what);
    std::snprintf(buf, sizeof buf, "fault: %s (%s): %s -> %s", fault, what, state_name(e.from),
                  state_name(e.to));
  } else if (e.code == EventCode::kBusWarning) {
    std::snprintf(buf, sizeof buf, "CAN bus %d: %s (%d times since the last report)",
                  static_cast<int>(e.joint), bus_warning_name(e.aux), static_cast<int>(e.detail));
  } else if (e.code == EventCode::kCommandClamped) {
    std::snprintf(buf, sizeof buf,
                  "velocity command (request %lld) outside the controller's envelope (n = %.2f): "
                  "scaled by %.2f into it",
                  static_cast<long long>(e.request_id), e.detail * 1e-3, e.detail > 0 ? 1000.0 / e.detail : 1.0);
  } else if (e.code == EventCode::kBusRecovered) {
    std::snprintf(buf, sizeof buf, "CAN bus %d: the fault condition cleared (%s stays %s until a request)",
                  static_cast<int>(e.detail), state_name(e.from), state_name(e.from));
  } else if (e.code == EventCode::kRequestRefused) {
    std::snprintf(buf, sizeof buf, "request %s (id %lld) refused in %s: %s",
                  request_name(e.request), static_cast<long long>(e.request_id), state_name(e.from),
                  refusal_name(e.refusal));
  } else if (e.code == EventCode::kRequestAccepted) {
    std::snprintf(buf, sizeof buf, "request %s (id %lld): %s -> %s", request_name(e.request),
                  static_cast<long long>(e.request_id), state_name(e.from), state_name(e.to));
  } else if (e.code == EventCode::kControllerSwitched) {
    std::snprintf(buf, sizeof buf, "controller switched (switch %d) in %s%s", static_cast<int>(e.detail),
                  state_name(e.from), e.from == State::kControl ? ", activated from the measured state" : "");
  } else {
    std::snprintf(buf, sizeof buf, "%s complete: %s -> %s",
                  e.code == EventCode::kStandUpComplete ? "stand-up" : "sit-down",
                  state_name(e.from), state_name(e.to));
  }
  return buf;
}

}  // namespace legd::daemon
