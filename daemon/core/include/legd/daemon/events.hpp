#pragma once
// Event records: what the real-time tick tells the world about discrete happenings
// (mode transitions, refused requests, faults). The tick writes fixed-size records into
// an EventRing; a non-real-time thread drains it and publishes legd_msgs::event_t on
// LEGD_EVENT (code = EventRecord::code, text = describe(record)).
//
// Real-time safe: the record types, the ring, and the *_name() functions (they return
// string literals). Not real-time safe: describe() (builds a std::string).

#include <cstdint>
#include <string>

#include "legd/daemon/spsc_ring.hpp"

namespace legd::daemon {

/// The daemon's modes. The numbers are those of legd_msgs::mode_command_t::MODE_* (and of
/// robot_state_t.daemon_mode), so a mode can be copied into a message as is.
enum class State : std::uint8_t {
  kIdle = 0,     ///< drives off
  kDamping = 1,  ///< every joint in joint damping (the built-in safe state)
  kStandUp = 2,  ///< joint-space interpolation from the lying posture to the stand posture
  kControl = 3,  ///< the controller plugin runs
  kSitDown = 4,  ///< joint-space interpolation back to the lying posture, then damping
  kEstop = 5,    ///< latched emergency stop (damping); leaves only on kClearEstop
};
inline constexpr std::size_t kStateCount = 6;

/// Operator requests. The numbers are those of mode_command_t::MODE_* (requested_mode).
enum class Request : std::uint8_t {
  kIdle = 0,
  kDamping = 1,
  kStandUp = 2,
  kControl = 3,
  kSitDown = 4,
  kEstop = 5,
  kClearEstop = 6,
};
inline constexpr std::size_t kRequestCount = 7;

/// Faults the daemon detects; each one forces DAMPING (see safety.hpp). Bit values, so a
/// tick's faults are one FaultMask.
enum class Fault : std::uint32_t {
  kDriveStale = 1U << 0,        ///< a drive did not reply in time (age above the limit)
  kOverruns = 1U << 1,          ///< K consecutive tick overruns (loop.overrun_limit)
  kPluginError = 1U << 2,       ///< the plugin's activate/update returned non-OK
  kValidationFailed = 1U << 3,  ///< the plugin's output failed the OutputValidator
  kDriveFault = 1U << 4,        ///< a drive reports a fault bit
  kPluginOverrun = 1U << 5,     ///< a plugin call over its time budget, or not back at all
  kPluginCrashed = 1U << 6,     ///< a fatal signal in the plugin (its worker is parked)
  kPluginThrew = 1U << 7,       ///< an exception crossed the plugin's C ABI
  kImuStale = 1U << 8,          ///< the IMU did not reply in time (age above the limit)
  kPositionLimit = 1U << 9,     ///< a measured joint position outside drives.limits.position
  kVelocityLimit = 1U << 10,    ///< a measured |joint velocity| above drives.limits.velocity
  kBusOff = 1U << 11,           ///< a CAN controller reported bus-off
  kBusErrorPassive = 1U << 12,  ///< a CAN controller error-passive for longer than allowed
  kBusTxFull = 1U << 13,        ///< commands not sent (ENOBUFS/EAGAIN) k ticks in a row
};
inline constexpr std::size_t kFaultCount = 14;
using FaultMask = std::uint32_t;
[[nodiscard]] constexpr FaultMask mask(Fault f) noexcept { return static_cast<FaultMask>(f); }
inline constexpr FaultMask kAllFaults = (1U << kFaultCount) - 1;

/// Why a request was refused.
enum class Refusal : std::uint8_t {
  kNone = 0,
  kAlreadyInState,  ///< the request asks for the current state
  kWrongState,      ///< not allowed from the current state (see the transition table)
  kEstopLatched,    ///< in ESTOP only kClearEstop is accepted
  kNotInEstop,      ///< kClearEstop outside ESTOP
  kFaultActive,     ///< STAND_UP refused while a fault condition is still present
  kInvalidPosture,  ///< STAND_UP refused: a measured joint position is not finite
  kUnknownRequest,  ///< a request number outside the enumeration
  kNotArmed,        ///< the daemon may not arm the drives (real-time set-up failed): IDLE only
  kPluginUnusable,  ///< STAND_UP refused: the controller plugin crashed or still runs a call
};

/// Where a fault was found: the joint (or -1) and a detail whose meaning depends on the
/// fault (docs/daemon.md, "Faults": an age in ticks, status bits, microseconds, a signal,
/// a position in mrad, a bus index, ...).
struct FaultInfo {
  std::int16_t joint = -1;
  std::int32_t detail = 0;
};

/// Stable event codes (event_t.code). Kept as a catalogue: never renumber.
enum class EventCode : std::int32_t {
  kRequestAccepted = 100,  ///< a transition asked for by the operator
  kStandUpComplete = 101,  ///< STAND_UP -> CONTROL at the end of the interpolation
  kSitDownComplete = 102,  ///< SIT_DOWN -> DAMPING at the end of the interpolation
  kControllerSwitched = 103,  ///< a reloaded controller took over (detail: switch count)
  kCommandClamped = 104,      ///< a velocity command outside the controller's envelope, scaled into it (detail: n x 1000)
  kFaultDriveStale = 200,  ///< + to_state DAMPING (or ESTOP/DAMPING kept)
  kFaultOverruns = 201,
  kFaultPluginError = 202,
  kFaultValidation = 203,
  kFaultDriveFault = 204,
  kFaultPluginOverrun = 205,
  kFaultPluginCrashed = 206,
  kFaultPluginThrew = 207,
  kFaultImuStale = 208,
  kFaultPositionLimit = 209,
  kFaultVelocityLimit = 210,
  kFaultBusOff = 211,
  kFaultBusErrorPassive = 212,
  kFaultBusTxFull = 213,
  kBusWarning = 250,      ///< a bus condition that is reported, not a fault (detail: bus)
  kBusRecovered = 251,    ///< a bus fault condition cleared (detail: bus)
  kRequestRefused = 300,  ///< `refusal` says why
};

/// event_t.severity values (legd_msgs::event_t::SEVERITY_*).
enum class Severity : std::int8_t { kDebug = 0, kInfo = 1, kWarning = 2, kError = 3, kFatal = 4 };

/// One event, as the real-time tick records it. Trivially copyable.
struct EventRecord {
  std::uint64_t sequence = 0;    ///< +1 per event recorded by its producer (gap: ring full)
  std::uint64_t tick = 0;        ///< tick at which it happened
  std::int64_t request_id = -1;  ///< mode_command_t.request_id, -1 if not a request
  EventCode code = EventCode::kRequestAccepted;
  std::int32_t detail = 0;  ///< fault detail (validator code, plugin status), else 0
  Severity severity = Severity::kInfo;
  State from = State::kIdle;         ///< state before
  State to = State::kIdle;           ///< state after (== from for a refusal or a fault kept)
  Request request = Request::kIdle;  ///< the request (kRequestAccepted / kRequestRefused)
  Refusal refusal = Refusal::kNone;
  std::int16_t joint = -1;  ///< joint index the fault concerns, -1 if none
  /// kBusWarning: which condition (BusWarning), else 0.
  std::uint8_t aux = 0;
};

/// Bus conditions reported as kBusWarning (EventRecord::aux); joint = the bus index,
/// detail = how often it happened since the last report.
inline constexpr std::uint8_t kBusWarnRxOverflow = 1;
inline constexpr std::uint8_t kBusWarnErrorWarning = 2;
inline constexpr std::uint8_t kBusWarnErrorPassive = 3;
inline constexpr std::uint8_t kBusWarnTxDropped = 4;
inline constexpr std::uint8_t kBusWarnRestartFailed = 5;
[[nodiscard]] const char* bus_warning_name(std::uint8_t w) noexcept;

/// Events from the real-time tick to the telemetry thread.
using EventRing = SpscRing<EventRecord, 256>;

/// Upper-case names as in the .lcm files ("IDLE", "STAND_UP", ...). Real-time safe.
[[nodiscard]] const char* state_name(State s) noexcept;
[[nodiscard]] const char* request_name(Request r) noexcept;
[[nodiscard]] const char* fault_name(Fault f) noexcept;      ///< e.g. "drive stale"
[[nodiscard]] const char* refusal_name(Refusal r) noexcept;  ///< e.g. "wrong state"

/// One line for event_t.text, e.g. "fault: drive stale (joint 4, detail 0): CONTROL ->
/// DAMPING". Not real-time safe.
[[nodiscard]] std::string describe(const EventRecord& e);
/// "daemon/mode" for transitions and refusals, "daemon/safety" for faults.
[[nodiscard]] const char* event_source(const EventRecord& e) noexcept;

}  // namespace legd::daemon
