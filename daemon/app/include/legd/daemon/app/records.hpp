#pragma once
// What the real-time tick hands to the daemon's non-real-time threads, as fixed-size,
// trivially copyable records in SPSC rings (the tick is every ring's only producer):
//
//   TelemetryRing  one TelemetryRecord per tick: measured and estimated state, the
//                  commands as sent, the controller's status, fault levels, timing
//   AckRing        one AckRecord per parameter request handled at a tick boundary
//   TimingRing     one LoopTimingSummary per second (a window of the loop's statistics)
//   EventRing      (legd/daemon/events.hpp) the safety machine's events
//
// A full ring drops the record and the tick counts it (telemetry_dropped and friends in
// the next record that fits), so telemetry never blocks or slows the loop.
#include <array>
#include <cstdint>
#include <type_traits>

#include "legd/controller/plugin_api.h"
#include "legd/daemon/events.hpp"
#include "legd/daemon/loop_clock.hpp"
#include "legd/daemon/spsc_ring.hpp"

namespace legd::daemon {

/// One CAN bus's health in a tick: the transport's counters (since open) and the
/// controller state its error frames reported (can_health_t).
struct BusHealthRecord {
  std::uint8_t controller_state = 0;  ///< 0 error-active, 1 warning, 2 passive, 3 bus-off
  std::uint32_t tx_fail_run = 0;      ///< ticks in a row whose commands were not all sent
  std::uint64_t tx_frames = 0, tx_dropped = 0, tx_no_buffer = 0, tx_would_block = 0, tx_errors = 0;
  std::uint64_t rx_frames = 0, rx_overflow = 0, rx_error_frames = 0, rx_bad_frames = 0, rx_errors = 0;
  std::uint64_t bus_off = 0, error_passive = 0, error_warning = 0, controller_overflow = 0;
};
inline constexpr std::size_t kMaxBusRecords = 8;

/// One tick, as the telemetry thread turns it into robot_state_t, joint_command_t and
/// controller_status_t. Per-joint arrays hold num_joints entries in joint order.
struct TelemetryRecord {
  std::uint64_t tick = 0;          ///< the loop's tick (the controller's clock)
  std::int64_t utime_us = 0;       ///< [us] CLOCK_MONOTONIC when the tick's inputs were sampled
  State state = State::kIdle;      ///< the mode after this tick
  bool armed = false;              ///< the drives may be armed
  FaultMask fault_levels = 0;      ///< levels given to the safety machine this tick
  std::uint32_t num_joints = 0;
  // ---- joints, as last replied ----
  std::array<double, LEGD_MAX_JOINTS> q{};       ///< [rad]
  std::array<double, LEGD_MAX_JOINTS> dq{};      ///< [rad/s]
  std::array<double, LEGD_MAX_JOINTS> tau{};     ///< [Nm] spring torque
  std::array<std::int8_t, LEGD_MAX_JOINTS> temperature{};   ///< [degC]
  std::array<std::uint16_t, LEGD_MAX_JOINTS> drive_status{};  ///< drive_status bits
  std::array<std::uint8_t, LEGD_MAX_JOINTS> drive_mode{};     ///< mode in force (drive's report)
  std::array<std::uint32_t, LEGD_MAX_JOINTS> age_ticks{};     ///< ticks since the last reply
  // ---- IMU ----
  std::array<double, 4> imu_quat_WI{1.0, 0.0, 0.0, 0.0};
  std::array<double, 3> imu_omega_I{};  ///< [rad/s]
  std::array<double, 3> imu_accel_I{};  ///< [m/s^2]
  std::uint32_t imu_age_ticks = 0;
  std::uint8_t imu_status = 0;
  // ---- base estimate ----
  bool base_valid = false;
  std::array<double, 3> p_WB{};                     ///< [m]
  std::array<double, 4> quat_WB{1.0, 0.0, 0.0, 0.0};
  std::array<double, 3> v_WB{};                     ///< [m/s] world
  std::array<double, 3> omega_B{};                  ///< [rad/s] base
  std::array<double, 9> covariance_diag{};          ///< robot_state_t.base_covariance_diag
  std::array<std::uint8_t, LEGD_NUM_FEET> contact{};
  std::array<float, LEGD_NUM_FEET> contact_probability{};
  // ---- commands as sent (drivers' JointCommand fields) ----
  std::array<std::uint8_t, LEGD_MAX_JOINTS> cmd_mode{};
  std::array<double, LEGD_MAX_JOINTS> cmd_tau{}, cmd_q{}, cmd_dq{}, cmd_kp{}, cmd_kd{};
  bool commands_sent = false;  ///< false: refused by the drivers, or not all frames left (ENOBUFS ...)
  // ---- CAN buses ----
  std::uint32_t num_buses = 0;
  std::array<BusHealthRecord, kMaxBusRecords> buses{};
  std::uint64_t command_frames_not_sent = 0;  ///< since start: command frames the buses did not take
  // ---- controller ----
  bool controller_ran = false;  ///< the plugin ran this tick (status below is its own)
  legd_controller_status status{};
  // ---- counters since start ----
  std::uint64_t telemetry_dropped = 0;  ///< records the full ring refused before this one
  std::uint64_t events_dropped = 0;     ///< events the full EventRing refused
  std::uint64_t estimator_rejected = 0; ///< estimator inputs refused
  std::uint64_t replies_missing = 0;    ///< joint/IMU replies not in by the deadline
  std::uint64_t skipped_periods = 0;    ///< the loop's missed periods
};
static_assert(std::is_trivially_copyable_v<TelemetryRecord>);

/// The answer to one parameter request, handled on the RT thread.
struct AckRecord {
  std::uint64_t tick = 0;
  std::int64_t utime_us = 0;        ///< [us] when it was handled
  std::int64_t request_id = 0;
  std::int64_t request_utime = 0;   ///< the requester's utime, echoed
  bool is_set = false;              ///< param_set (else param_get)
  bool all_params = false;          ///< a get of the whole list: republish param_list_t
  bool ok = false;
  /// No request: the value in force after a controller switch, for the telemetry's copy
  /// of the table (nothing is published for it but the next param_list_t).
  bool refresh = false;
  std::int32_t status = 0;          ///< the owner's LEGD_STATUS_* when !ok
  /// A set refused because of the daemon's state (not the owner's verdict): the state.
  bool refused_in_state = false;
  State state = State::kIdle;
  std::uint32_t table_index = 0;    ///< index into the daemon's ParamTable::all()
  double value = 0.0;               ///< value in force after handling it
};
static_assert(std::is_trivially_copyable_v<AckRecord>);

using TelemetryRing = SpscRing<TelemetryRecord, 256>;
using AckRing = SpscRing<AckRecord, 256>;  // room for a whole table's refresh
using TimingRing = SpscRing<LoopTimingSummary, 16>;

}  // namespace legd::daemon
