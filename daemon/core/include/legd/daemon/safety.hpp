#pragma once
// SafetyMachine: the daemon's mode and safety state machine. Pure logic, driven by the
// tick; it decides, every tick, which drive mode and set-points go to every joint, or
// that the controller plugin's (validated) output goes instead.
//
//   IDLE (drives off) --DAMPING--> DAMPING --STAND_UP--> STAND_UP --(done)--> CONTROL
//   CONTROL --SIT_DOWN--> SIT_DOWN --(done)--> DAMPING --IDLE--> IDLE
//   any state --ESTOP--> ESTOP (latched) --CLEAR_ESTOP--> DAMPING
//   any fault --> DAMPING (in ESTOP: stays ESTOP, the fault is recorded)
//
// The full table of (state, request) -> result is in docs/daemon.md and is what
// tests/daemon/core/safety_test.cpp checks, pair by pair.
//
// Choices, documented:
// - ESTOP commands joint damping (the same set-points as DAMPING), not drives off: a
//   standing robot whose drives switch off falls; damped joints let it sink slowly.
//   ESTOP is latched: it leaves only on CLEAR_ESTOP, into DAMPING, never straight back
//   into motion; faults do not release it.
// - DAMPING is built in (never a plugin) and leaves only on an explicit request (IDLE or
//   STAND_UP); STAND_UP is refused while a fault condition is still present.
// - Faults are levels (a drive stays stale until it replies again); a fault *onset* (the
//   bit rising) forces the transition, so a persisting fault does not flood events and
//   does not stop the operator from switching the drives off (DAMPING -> IDLE). Faults
//   reported with fault() (plugin error, validation failure: one per occurrence) act
//   every time they are reported.
// - STAND_UP interpolates in joint space from the posture measured when it starts to the
//   configured stand posture, with a minimum-jerk (quintic) profile and the stand-up
//   gains, then goes to CONTROL by itself (mode_command_t: "scripted stand-up, then
//   MODE_CONTROL"). SIT_DOWN interpolates from the posture measured when it starts back
//   to the lying posture latched at the start of the last STAND_UP, then goes to DAMPING.
//
// One tick, in this order (the daemon's loop):
//   machine.begin_tick(tick, q, faults, joint)   // fault onsets, completed interpolations
//   machine.request(r, id)                       // requests queued for this tick boundary
//   const SafetyOutput& o = machine.output();    // what to send
//   if (o.run_controller) {
//     if (o.activate_controller) ...activate; non-OK: machine.fault(kPluginError, ...)
//     ...update; non-OK: machine.fault(kPluginError, -1, status)
//     ...validate; failure: machine.fault(kValidationFailed, joint, code)
//     (after a fault, machine.output() is the DAMPING output for this very tick)
//   }
//
// Real-time safe: begin_tick, request, fault, output, the accessors. They never allocate,
// lock, log, throw or make a system call; events go into the EventRing given at
// construction (a full ring drops the event and counts it; sequence numbers show gaps).
// Not real-time safe: the constructor and make_safety_config (they validate and throw).

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "legd/controller/plugin_api.h"
#include "legd/daemon/events.hpp"

namespace legd::config {
struct Config;
}

namespace legd::daemon {

inline constexpr std::size_t kMaxJoints = LEGD_MAX_JOINTS;

/// Drive modes. The numbers are those of legd_msgs::joint_command_t::MODE_* and of
/// legd::drivers::protocol::Mode, so the daemon converts with a static_cast.
enum class DriveMode : std::uint8_t {
  kOff = 0,
  kFreeze = 1,
  kDamping = 2,         ///< tau = -kd dq
  kTorque = 3,          ///< tau = torque
  kJointImpedance = 4,  ///< tau = torque + kp (position - q) + kd (velocity - dq)
};

/// One joint's command (the fields of legd::drivers::JointCommand).
struct JointSetpoint {
  DriveMode mode = DriveMode::kOff;
  double torque = 0.0;    ///< [Nm] feed-forward
  double position = 0.0;  ///< [rad] q_des
  double velocity = 0.0;  ///< [rad/s] dq_des
  double kp = 0.0;        ///< [Nm/rad]
  double kd = 0.0;        ///< [Nm s/rad]
};

/// What to do this tick.
struct SafetyOutput {
  State state = State::kIdle;
  /// CONTROL: run the plugin and send its validated output (not `joints`).
  bool run_controller = false;
  /// First tick of a CONTROL episode: call the plugin's activate before update.
  bool activate_controller = false;
  /// STAND_UP / SIT_DOWN: interpolation progress in [0, 1]; 1 in CONTROL; 0 otherwise.
  double progress = 0.0;
  std::uint32_t joint_count = 0;
  /// Per joint, joint order: the commands to send when !run_controller. In CONTROL they
  /// hold the stand posture (not meant to be sent: a failing plugin means DAMPING).
  std::array<JointSetpoint, kMaxJoints> joints{};
};

/// Everything the machine needs, fixed at construction.
struct SafetyConfig {
  std::uint32_t joint_count = 0;
  double period = 0.0;  ///< [s] tick period (> 0), for the interpolation's velocities
  std::array<double, kMaxJoints> stand_posture{};  ///< [rad] STAND_UP target, joint order
  std::array<double, kMaxJoints> stand_kp{};       ///< [Nm/rad] STAND_UP, SIT_DOWN
  std::array<double, kMaxJoints> stand_kd{};       ///< [Nm s/rad] STAND_UP, SIT_DOWN
  std::array<double, kMaxJoints> damping_kd{};     ///< [Nm s/rad] DAMPING, ESTOP
  std::uint64_t stand_up_ticks = 0;  ///< [ticks] duration of the STAND_UP interpolation, >= 1
  std::uint64_t sit_down_ticks = 0;  ///< [ticks] duration of the SIT_DOWN interpolation, >= 1
};

/// SafetyConfig from legd.yaml (joint count, gains.stand_up, gains.damping, loop rate)
/// and what legd.yaml does not have yet: the stand posture [rad] (one per joint) and the
/// two durations [s] (> 0; rounded up to whole ticks). Not real-time safe; throws
/// std::invalid_argument on a size mismatch or a non-finite / non-positive value.
SafetyConfig make_safety_config(const config::Config& config, std::span<const double> stand_posture,
                                double stand_up_duration_s, double sit_down_duration_s);

class SafetyMachine {
 public:
  /// Starts in IDLE. `events` (may be null: events are then only counted) must outlive
  /// the machine; the machine is its only producer. Not real-time safe: throws
  /// std::invalid_argument for a joint count of 0 or above kMaxJoints, zero durations,
  /// a period that is not > 0,
  /// negative or non-finite gains or a non-finite stand posture.
  SafetyMachine(const SafetyConfig& config, EventRing* events);

  /// Starts tick `tick` (non-decreasing): stores the measured positions (joint_count
  /// entries [rad]; fewer are treated as non-finite), acts on fault onsets in `faults`
  /// (bits that were clear at the previous begin_tick), then completes a finished
  /// interpolation. `joint`/`detail` go into the fault events. Real-time safe.
  void begin_tick(std::uint64_t tick, std::span<const double> q_measured, FaultMask faults,
                  std::int16_t fault_joint = -1, std::int32_t fault_detail = 0) noexcept;
  /// As above with each fault's own joint and detail (`details[b]` for bit b). Real-time safe.
  void begin_tick(std::uint64_t tick, std::span<const double> q_measured, FaultMask faults,
                  const std::array<FaultInfo, kFaultCount>& details) noexcept;

  /// An operator request, applied at once (call between begin_tick and output). Returns
  /// kNone when accepted (a transition and its event), else the reason (and a refusal
  /// event, except for kAlreadyInState: a request repeated for the state we are in, such
  /// as MODE_CONTROL sent at 20 Hz to carry velocities, is not news). Real-time safe.
  Refusal request(Request r, std::int64_t request_id = -1) noexcept;
  /// As above, for a raw mode_command_t.requested_mode (kUnknownRequest if outside).
  Refusal request_raw(std::int32_t requested_mode, std::int64_t request_id = -1) noexcept;

  /// Whether the drives may be armed (default true). When false every request that
  /// would leave IDLE (or stay out of it) is refused with kNotArmed: the daemon sets it
  /// when the real-time set-up failed outside a development run. Real-time safe.
  void set_armed(bool armed) noexcept { armed_ = armed; }
  [[nodiscard]] bool armed() const noexcept { return armed_; }
  /// Whether the controller plugin can be used (false once it crashed or while a call of
  /// it has not come back): STAND_UP is then refused with kPluginUnusable. Real-time safe.
  void set_controller_usable(bool usable) noexcept { controller_usable_ = usable; }

  /// A fault found during the tick (plugin error, validation failure, or any other):
  /// always acts (DAMPING; in ESTOP, DAMPING and IDLE the state stays: IDLE's drives are
  /// off and a fault never switches them on) and records an event.
  /// Real-time safe.
  void fault(Fault f, std::int16_t joint = -1, std::int32_t detail = 0) noexcept;

  /// The commands for the current tick and state. Real-time safe.
  [[nodiscard]] const SafetyOutput& output() noexcept;

  [[nodiscard]] State state() const noexcept { return state_; }
  [[nodiscard]] std::uint64_t tick() const noexcept { return tick_; }
  /// Fault levels given to the last begin_tick.
  [[nodiscard]] FaultMask fault_levels() const noexcept { return fault_levels_; }
  /// Events recorded (sequence of the next one) and events the full ring dropped.
  [[nodiscard]] std::uint64_t events_recorded() const noexcept { return sequence_; }
  [[nodiscard]] std::uint64_t events_dropped() const noexcept { return events_dropped_; }
  /// The lying posture latched at the start of the last STAND_UP [rad].
  [[nodiscard]] std::span<const double> lying_posture() const noexcept {
    return {lying_.data(), config_.joint_count};
  }
  [[nodiscard]] const SafetyConfig& config() const noexcept { return config_; }

  /// The table (pure): the state a request leads to from `from`, or the refusal. Does not
  /// check the conditions that depend on the tick (faults, posture). Real-time safe.
  struct TableEntry {
    Refusal refusal = Refusal::kNone;
    State to = State::kIdle;
  };
  [[nodiscard]] static TableEntry table(State from, Request r) noexcept;

  /// Records an event that is not a transition of this machine (e.g. a controller
  /// switch), in the same numbered sequence; sequence and tick are filled in. Real-time safe.
  void record(const EventRecord& e) noexcept;

 private:
  void enter(State to, EventCode code, Request r, std::int64_t request_id, std::int16_t joint,
             std::int32_t detail, Severity severity) noexcept;
  void fill_interpolation(const std::array<double, kMaxJoints>& from,
                          const std::array<double, kMaxJoints>& to,
                          std::uint64_t duration) noexcept;
  [[nodiscard]] bool measured_posture_finite() const noexcept;

  SafetyConfig config_;
  EventRing* events_;
  State state_ = State::kIdle;
  bool armed_ = true;
  bool controller_usable_ = true;
  std::uint64_t tick_ = 0;
  std::uint64_t entry_tick_ = 0;  // tick at which state_ was entered
  FaultMask fault_levels_ = 0;
  std::array<double, kMaxJoints> q_{};      // measured this tick
  std::array<double, kMaxJoints> start_{};  // interpolation start (measured at entry)
  std::array<double, kMaxJoints> lying_{};  // latched at STAND_UP entry
  std::uint64_t sequence_ = 0;
  std::uint64_t events_dropped_ = 0;
  SafetyOutput out_;
};

}  // namespace legd::daemon
