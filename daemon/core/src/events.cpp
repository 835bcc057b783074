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
    default: return nullptr;
  }
}
}  // namespace

const char* event_source(const EventRecord& e) noexcept {
  if (e.code == EventCode::kControllerSwitched) return "daemon/controller";
  return fault_of_code(e.code) != nullptr ? "daemon/safety" : "daemon/mode";
}

std::string describe(const EventRecord& e) {
  char buf[256];
  if (const char* fault = fault_of_code(e.code)) {
    std::snprintf(buf, sizeof buf, "fault: %s (joint %d, detail %d): %s -> %s", fault,
                  static_cast<int>(e.joint), static_cast<int>(e.detail), state_name(e.from),
                  state_name(e.to));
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
