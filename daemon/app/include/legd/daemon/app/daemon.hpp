#pragma once
// DaemonCore: one tick of the legd daemon, without the clock and without LCM. It owns
// the estimator, the safety machine, the validator, the controller instance and the
// rings to the other threads; the drivers' RobotInterface is given. The program
// (daemon/app/src/main.cpp) calls it from the real-time thread:
//
//   const LoopTick t = loop.wait();
//   core.begin_tick(t, utime_us);        // SYNC on every bus
//   do core.collect(); while (!core.replies_complete() && before the reply deadline);
//   core.end_tick(t);                    // faults, requests, estimator, plugin, checks,
//                                        // commands out, telemetry record
//
// Tests and the tick benchmark drive the same calls with an in-memory bus and the
// simulated robot in one process (no clock at all), so the daemon is deterministic
// given its inputs: the controller's only clock is the tick.
//
// Switching the controller (legd reloads it on SIGHUP): the main thread loads and
// configures a new instance, checks it with replacement_problem() and hands it over
// with offer_controller(); end_tick takes it at a tick boundary (see offer_controller)
// and hands the replaced instance back through take_retired(), to be destroyed off the
// real-time thread. One switch is in flight at a time.
//
// Real-time safe: begin_tick, collect, replies_complete, end_tick (the switch itself
// happens inside it: two pointer moves through SPSC rings), the accessors. They never
// allocate, lock, log, throw or block (the buses' send/receive are non-blocking system
// calls). Not real-time safe: construction (loads nothing itself, but allocates and
// throws), replacement_problem, offer_controller, take_retired.
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "legd/controller/envelope.hpp"
#include "legd/controller/loader.hpp"
#include "legd/daemon/app/plugin_runner.hpp"
#include "legd/daemon/app/records.hpp"
#include "legd/daemon/bus_health.hpp"
#include "legd/daemon/command_hold.hpp"
#include "legd/daemon/fault_scan.hpp"
#include "legd/daemon/intake.hpp"
#include "legd/daemon/safety.hpp"
#include "legd/daemon/validator.hpp"
#include "legd/drivers/robot_interface.hpp"
#include "legd/dynamics/model.hpp"
#include "legd/estimator/host_estimator.hpp"

namespace legd::config {
struct Config;
}

namespace legd::daemon {

/// The daemon's own parameters (owner kDaemon in the ParamTable), by index.
enum class DaemonParam : std::uint32_t {
  kHeightOffset = 0,    ///< "daemon/height_offset" [m] legd_command.height_offset
  kCommandTimeout = 1,  ///< "daemon/command_timeout" [s] velocity command hold
};
inline constexpr std::uint32_t kDaemonParamCount = 2;

/// Estimator parameters from the config's estimator section (defaults where absent),
/// the IMU mounting from the URDF's imu_link frame. Throws std::invalid_argument.
estimator::EstimatorParams estimator_params_from(const config::Config& config,
                                                 const dynamics::Model& model);

/// The plugin's robot description from the config (URDF, joints, limits, period).
legd_robot_info robot_info_from(const config::Config& config);

/// What the program decides beyond the config (the defaults are the config's).
struct CoreOptions {
  /// [us] overrides controller.update_budget_us when > 0 (legd --lockstep: the lock-step
  /// wait, since timing inside user-mode Linux says nothing; tests).
  std::int64_t plugin_budget_us = 0;
  /// [us] how long the tick waits for a plugin call at most; 0: the budget.
  std::int64_t plugin_wait_us = 0;
};

/// Whether parameter sets are accepted in `s`: IDLE, DAMPING and CONTROL; not while an
/// interpolation runs (STAND_UP, SIT_DOWN) nor in a latched ESTOP. Real-time safe.
[[nodiscard]] constexpr bool params_settable_in(State s) noexcept {
  return s == State::kIdle || s == State::kDamping || s == State::kControl;
}

/// Run-long sums for the summary printed at exit (RT thread writes, read after join).
struct RunTotals {
  std::uint64_t ticks = 0;
  std::uint64_t control_ticks = 0;
  double torso_position_error_sq = 0.0;     ///< [m^2] sum over CONTROL ticks of |e_p|^2
  double torso_height_error_sq = 0.0;       ///< [m^2] of e_z^2
  double torso_orientation_error_sq = 0.0;  ///< [rad^2]
  std::uint64_t plugin_failures = 0;
  std::uint64_t validation_failures = 0;
  std::uint64_t commands_refused = 0;
  std::uint64_t replies_missing = 0;
  std::uint64_t estimator_rejected = 0;
  std::uint64_t telemetry_dropped = 0;
  std::uint64_t acks_dropped = 0;
  std::uint64_t controller_switches = 0;
  std::uint64_t plugin_overruns = 0;
  std::uint64_t plugin_crashes = 0;
  std::uint64_t plugin_throws = 0;
  std::uint64_t command_frames_not_sent = 0;  ///< command frames the buses did not take
  std::uint64_t commands_clamped = 0;         ///< clamp reports (not every clamped command)
};

class DaemonCore {
 public:
  /// `robot` must outlive the core. `controller` is configured (not active), or null
  /// (CONTROL is then refused by the plugin error path: DAMPING). Builds the parameter
  /// table from the daemon's and the controller's parameters. Throws on a bad config.
  DaemonCore(const config::Config& config, drivers::RobotInterface& robot,
             const dynamics::Model& model,
             std::unique_ptr<controller::ControllerInstance> controller,
             const CoreOptions& options = {});
  ~DaemonCore();
  DaemonCore(const DaemonCore&) = delete;
  DaemonCore& operator=(const DaemonCore&) = delete;

  /// Starts the plugin's worker thread (PluginRunner::start): call it from the real-time
  /// thread after its set-up, so the worker takes its CPUs and a priority one below it.
  /// Until then every plugin call runs on the caller's thread, uncontained (tests that
  /// need no containment). Not real-time safe.
  void start_plugin_worker() { runner_.start(); }
  /// The plugin crashed or a call of it has not come back: it can be neither called nor
  /// destroyed; the program must end with std::_Exit (legd does). Any thread.
  [[nodiscard]] bool plugin_unusable() const noexcept { return runner_.busy(); }
  [[nodiscard]] PluginRunner& plugin_runner() noexcept { return runner_; }

  /// Drives may be armed (false after a failed real-time set-up outside a development run).
  void set_armed(bool armed) noexcept { safety_.set_armed(armed); }

  // ---- the tick (RT thread) ----
  /// SYNC on every bus. `utime_us`: CLOCK_MONOTONIC [us] for the telemetry.
  void begin_tick(const LoopTick& t, std::int64_t utime_us) noexcept;
  /// Decodes what has arrived. Call until replies_complete() or the deadline.
  void collect() noexcept;
  /// Every joint and the IMU answered this tick's SYNC.
  [[nodiscard]] bool replies_complete() const noexcept;
  /// The rest of the tick. `consecutive_overruns`: the loop's run of overruns so far
  /// (PeriodicLoop::consecutive_overruns), for the K-in-a-row fault.
  void end_tick(const LoopTick& t, std::uint32_t consecutive_overruns = 0) noexcept;
  /// Requests for the coming end_tick besides the LCM ones (applied first, in order):
  /// a scripted run (legd --requests). The span must stay valid until end_tick returns.
  void set_scripted(std::span<const IntakeRequest> requests) noexcept { scripted_ = requests; }
  /// Asks for DAMPING (as an operator request would), e.g. when the daemon stops.
  void request_damping() noexcept { safety_.request(Request::kDamping, -1); }

  // ---- the other threads' ends ----
  IntakeRing& intake() noexcept { return intake_; }         ///< LCM thread pushes
  TelemetryRing& telemetry() noexcept { return telemetry_; }  ///< telemetry thread pops
  EventRing& events() noexcept { return events_; }
  AckRing& acks() noexcept { return acks_; }
  TimingRing& timing() noexcept { return timing_; }  ///< the loop pushes a window per second
  /// The parameters requests may name (immutable; any thread).
  [[nodiscard]] const ParamTable& params() const noexcept { return params_; }
  /// Default value of table entry i (any thread) and the value at construction.
  [[nodiscard]] double param_default(std::size_t i) const noexcept { return param_defaults_[i]; }
  [[nodiscard]] double param_initial(std::size_t i) const noexcept { return param_initial_[i]; }
  [[nodiscard]] const std::string& param_description(std::size_t i) const noexcept {
    return param_descriptions_[i];
  }
  /// Name of the loaded controller plugin ("" if none); after a switch, once
  /// take_retired() has returned the replaced instance. Main thread.
  [[nodiscard]] const std::string& controller_name() const noexcept { return controller_name_; }

  // ---- switching the controller (main thread) ----
  /// Why `next` cannot replace the running controller, "" if it can: it must be
  /// configured (not active) and declare exactly the running table of parameters (name,
  /// unit, range, flags, index), since requests are checked against the table built at
  /// start-up on the LCM thread, by index. A new table needs a restart.
  [[nodiscard]] std::string replacement_problem(const controller::ControllerInstance& next) const;
  /// Hands `next` to the real-time thread. end_tick switches to it at the first tick
  /// boundary at which the robot is not in CONTROL, or is in CONTROL standing on four
  /// feet by the running controller's plan with no walking command (never mid-stride).
  /// In CONTROL the old instance is deactivated and the new one activated from that
  /// tick's measured state; the validator's rate limit keeps its history, so a new
  /// controller whose first torques jump is stopped there (DAMPING). Elsewhere the new
  /// instance is activated when CONTROL starts, as at start-up. Returns false, leaving
  /// `next` untouched, while a switch is in flight (offered, its retired instance not yet
  /// taken back). Throws std::invalid_argument with replacement_problem().
  bool offer_controller(std::unique_ptr<controller::ControllerInstance>& next);
  /// Whether an offered controller has been switched in and the one it replaced can be
  /// destroyed: returns that one (null before; null also when nothing was running).
  /// Completes the switch: the name is the new one's from then on.
  [[nodiscard]] std::unique_ptr<controller::ControllerInstance> take_retired();
  [[nodiscard]] bool switch_in_flight() const noexcept { return in_flight_ != nullptr; }

  // ---- inspection (RT thread, or after it stopped) ----
  [[nodiscard]] const SafetyMachine& safety() const noexcept { return safety_; }
  [[nodiscard]] const RunTotals& totals() const noexcept { return totals_; }
  [[nodiscard]] const estimator::StateEstimator& estimator() const noexcept { return estimator_.estimator(); }
  [[nodiscard]] const TelemetryRecord& last_record() const noexcept { return record_; }
  [[nodiscard]] const legd_robot_state& plugin_input() const noexcept { return plugin_state_; }
  /// The controller's declared envelope (valid() false: none; the request limits apply).
  [[nodiscard]] const controller::Envelope& envelope() const noexcept { return envelope_; }

 private:
  void apply_requests(std::uint64_t tick) noexcept;
  void apply_request(const IntakeRequest& r, std::uint64_t tick) noexcept;
  void apply_param(const IntakeRequest& r, std::uint64_t tick) noexcept;
  /// Scales `v` into the envelope (valid) and reports it (kCommandClamped, see above).
  void clamp_command(VelocityCommand& v, std::int64_t request_id, std::uint64_t tick) noexcept;
  void read_inputs(std::uint64_t tick) noexcept;
  /// The buses' counters into the telemetry record and the health monitor's levels.
  void scan_buses(std::uint64_t tick, FaultScan& fs) noexcept;
  void run_estimator(std::uint64_t tick) noexcept;
  void fill_plugin_state(std::uint64_t tick) noexcept;
  /// The commands to send this tick (plugin output in CONTROL, else the machine's).
  void choose_commands() noexcept;
  void send_and_record(std::uint64_t tick) noexcept;
  /// Takes an offered controller if the robot is where a switch may happen; true if the
  /// new one must be activated this tick (it replaced an active one in CONTROL).
  bool maybe_switch_controller(std::uint64_t tick) noexcept;
  /// One call into the controller, through the runner; a failure is the matching plugin
  /// fault (DAMPING this tick) unless `quiet`. Returns the result.
  PluginCallResult call_plugin(PluginCall kind, controller::ControllerInstance& c, bool quiet = false,
                               std::uint32_t index = 0, double value = 0.0) noexcept;

  const std::uint32_t joints_;
  const double period_s_;
  drivers::RobotInterface& robot_;
  estimator::HostEstimator estimator_;  // with the contact detector and the start rule
  EventRing events_;
  SafetyMachine safety_;
  OutputValidator validator_;
  FaultScanLimits fault_limits_;
  BusHealthMonitor bus_health_;
  std::array<BusSample, BusHealthMonitor::kMaxBuses> bus_samples_{};
  CommandHold hold_;
  IntakeLimits intake_limits_;
  PluginRunner runner_;
  std::unique_ptr<controller::ControllerInstance> controller_;
  std::string controller_name_;
  // A switch: main thread -> RT (the new instance), RT -> main thread (the old one, or
  // null). Raw pointers in flight; owned by whoever holds them, deleted off the RT thread.
  SpscRing<controller::ControllerInstance*, 2> offered_;
  SpscRing<controller::ControllerInstance*, 2> retired_;
  const controller::ControllerInstance* in_flight_ = nullptr;  // main thread
  ParamTable params_;
  std::vector<double> param_defaults_;
  std::vector<double> param_initial_;
  std::vector<std::string> param_descriptions_;
  double height_offset_ = 0.0;

  IntakeRing intake_;
  std::span<const IntakeRequest> scripted_;
  TelemetryRing telemetry_;
  AckRing acks_;
  TimingRing timing_;

  // per-tick state (fixed size)
  std::array<double, LEGD_MAX_JOINTS> q_{}, dq_{}, tau_{};
  std::array<std::uint32_t, LEGD_MAX_JOINTS> ages_{};
  std::array<std::uint16_t, LEGD_MAX_JOINTS> status_{};
  estimator::EstimatorInput est_in_;
  estimator::Vector12d tau12_ = estimator::Vector12d::Zero();
  std::array<std::uint8_t, LEGD_NUM_FEET> planned_stance_{1, 1, 1, 1};
  bool have_plan_ = false;
  legd_robot_state plugin_state_{};
  legd_controller_output out_{};
  std::array<drivers::JointCommand, drivers::kMaxJoints> commands_{};
  TelemetryRecord record_{};
  RunTotals totals_;
  // Re-arm (docs/can-protocol.md): commands carry ARM only from an accepted STAND_UP
  // until every drive reports armed (at most kArmTicks); outside that window a drive
  // that reports "not armed" in STAND_UP, CONTROL or SIT_DOWN is a drive fault.
  static constexpr std::uint64_t kArmTicks = 40;
  bool arming_ = false;
  std::uint64_t arm_until_ = 0;
  // The envelope: commands outside it are scaled into it, and that is reported (on its
  // onset, then when n changes by more than 10 %, at most once per second).
  controller::Envelope envelope_;
  bool clamping_ = false;
  double clamp_reported_n_ = 0.0;
  std::uint64_t clamp_reported_tick_ = 0;
};

}  // namespace legd::daemon
