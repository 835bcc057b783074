#pragma once
// legd's configuration (config/legd.yaml) as plain structs, and its loader.
//
// Units are SI (m, rad, s, N, Nm) unless a field's type or name says otherwise
// (std::chrono durations, `_hz`, bit/s for bitrates). Per-joint vectors are in joint order
// (`robot.joint_order`: LF, RF, LH, RH; per leg HAA, HFE, KFE) and have one entry per
// joint. config/README.md describes every key of the YAML file.
//
// Not real-time safe: load_config allocates, reads files and throws. Load at start-up and
// hand the resulting (immutable) Config to the real-time code.

#include "legd/config/error.hpp"

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace legd::config {

struct RobotConfig {
  std::filesystem::path urdf;            ///< absolute or relative to the working directory
  std::vector<std::string> joint_order;  ///< the actuated joints, in legd's order
};

/// A CAN bus (one SocketCAN interface).
struct CanBus {
  std::string name;                  ///< legd's name for it (the YAML key)
  std::string interface;             ///< SocketCAN network interface (default: name)
  bool fd = true;                    ///< CAN FD frames (false: classic CAN 2.0)
  std::uint32_t nominal_bitrate = 0; ///< [bit/s] arbitration phase
  std::uint32_t data_bitrate = 0;    ///< [bit/s] FD data phase; == nominal_bitrate if !fd
  std::vector<std::size_t> joints;   ///< indices (joint order) of the drives on this bus
  bool has_imu = false;              ///< the IMU is on this bus
};

/// A device's address on the CAN buses.
struct CanNode {
  std::size_t bus = 0;      ///< index into CanConfig::buses
  std::uint8_t node_id = 0; ///< [1, 127], unique on its bus
};

struct CanConfig {
  std::vector<CanBus> buses;    ///< in the order of the YAML file
  std::vector<CanNode> joints;  ///< per joint, in joint order
  CanNode imu;
};

/// Limits the daemon enforces on one joint.
struct JointLimits {
  double torque = 0.0;          ///< [Nm] |command torque| <= torque
  double velocity = 0.0;        ///< [rad/s] |velocity| <= velocity
  double position_lower = 0.0;  ///< [rad]
  double position_upper = 0.0;  ///< [rad]
};

struct DriveConfig {
  std::vector<JointLimits> limits;                ///< per joint, in joint order
  std::chrono::milliseconds watchdog_timeout{0};  ///< drive-side command watchdog
  double torque_rate_limit = 0.0;                 ///< [Nm/s] max |d tau_cmd / dt|
};

struct LoopConfig {
  int rate_hz = 0;                     ///< [Hz]
  int rt_priority = 0;                 ///< SCHED_FIFO priority, [1, 99]
  std::vector<int> cpu_affinity;       ///< CPU indices for the RT thread; empty: any
  bool development_run = false;        ///< run even if the RT set-up fails
  int overrun_limit = 0;               ///< [ticks] consecutive overruns before the safe stop
  std::chrono::microseconds reply_deadline{0};  ///< after a tick's start

  /// The tick period, 1 / rate_hz.
  std::chrono::nanoseconds period() const {
    return std::chrono::nanoseconds(1'000'000'000LL / rate_hz);
  }
};

struct ControllerConfig {
  /// The plugin's shared object. A bare file name (no '/') is left as is for dlopen to
  /// search; any other relative path was resolved against the YAML file's directory.
  std::filesystem::path plugin;
  /// The plugin's own configuration file (resolved like `plugin`; not read here), or
  /// empty when the YAML names none.
  std::filesystem::path config;
  /// A plugin call (update, activate, ...) that takes longer is a fault (DAMPING); the
  /// daemon waits this long for it at most (docs/daemon.md, "Plugin containment").
  std::chrono::microseconds update_budget{1000};
};

/// Joint-space PD gains, per joint in joint order.
struct JointGains {
  std::vector<double> kp;  ///< [Nm/rad]
  std::vector<double> kd;  ///< [Nm s/rad]
};

struct GainsConfig {
  JointGains stand_up;
  JointGains damping;  ///< kp is all zero
};

struct LcmConfig {
  std::string url;                      ///< LCM provider URL
  /// Accept commands and parameter requests from other hosts (false: only datagrams that
  /// arrived on lo reach the daemon's receive socket; docs/daemon.md, "Who may command").
  bool remote_commands = false;
  std::map<std::string, int> decimation; ///< channel -> publish every n-th tick [ticks]
};

/// Limits on requests from tools (LCM mode commands and parameter changes).
struct RequestLimits {
  std::chrono::microseconds max_age{500'000};   ///< older requests are refused as stale
  std::chrono::microseconds max_future{10'000}; ///< tolerated lead of a request's utime
  double max_vx = 1.5;        ///< [m/s] |forward velocity| accepted
  double max_vy = 1.0;        ///< [m/s] |lateral velocity| accepted
  double max_yaw_rate = 2.0;  ///< [rad/s] |yaw rate| accepted
};

/// The daemon's own states and fault rules (the `daemon` section).
struct DaemonConfig {
  std::vector<double> stand_posture;  ///< [rad] STAND_UP target, per joint in joint order
  double stand_up_duration = 0.0;     ///< [s] STAND_UP interpolation, > 0
  double sit_down_duration = 0.0;     ///< [s] SIT_DOWN interpolation, > 0
  /// [ticks] a joint whose last reply is older is stale (a fault: DAMPING).
  int max_reply_age_ticks = 2;
  /// Drive status bits (legd::drivers::protocol::drive_status) that are faults.
  std::uint16_t fault_status_bits = 0;
  /// [s] a velocity command not renewed within this falls back to zero velocity.
  double command_timeout = 0.25;
  RequestLimits requests;
};

/// Tuning of the base state estimator (`estimator` section; every key optional, the
/// defaults are legd::estimator::EstimatorParams'). Units as there.
struct EstimatorConfig {
  std::map<std::string, double> values;  ///< key -> value, only the keys given
};

struct LoggingConfig {
  std::string level;  ///< spdlog level name: trace, debug, info, warn, error, critical, off
};

struct Config {
  std::filesystem::path file;  ///< the YAML file it was loaded from
  RobotConfig robot;
  CanConfig can;
  DriveConfig drives;
  LoopConfig loop;
  ControllerConfig controller;
  GainsConfig gains;
  LcmConfig lcm;
  DaemonConfig daemon;
  EstimatorConfig estimator;
  LoggingConfig logging;

  std::size_t num_joints() const { return robot.joint_order.size(); }
  /// Index of a joint in joint order, or nullopt.
  std::optional<std::size_t> joint_index(std::string_view name) const;
};

/// Loads and checks a configuration file, and the URDF it names (every joint of the
/// joint order must be a revolute or continuous joint of the URDF, every movable URDF
/// joint must be in the joint order, and the limits must lie within the URDF's).
/// Throws ConfigError (file, line:column, key path, reason) for any problem.
/// Not thread-safe against other urdfdom users: it redirects console_bridge's output
/// while parsing the URDF, to put urdfdom's messages into the error.
Config load_config(const std::filesystem::path& file);

}  // namespace legd::config
