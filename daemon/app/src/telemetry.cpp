#include "legd/daemon/app/telemetry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "legd/drivers/protocol/messages.hpp"

namespace legd::daemon {
namespace {

namespace ds = drivers::protocol::drive_status;

std::int32_t age_us(std::uint32_t ticks, double period_us) {
  if (ticks == std::numeric_limits<std::uint32_t>::max()) return -1;
  const double us = static_cast<double>(ticks) * period_us;
  return static_cast<std::int32_t>(std::min(us, 2.0e9));
}

// controller_status_t numbers its QP states differently from the plugin ABI.
std::int8_t qp_status_of(std::int32_t s) {
  switch (s) {
    case LEGD_QP_OPTIMAL: return legd_msgs::controller_status_t::QP_SOLVED;
    case LEGD_QP_MAX_ITERATIONS: return legd_msgs::controller_status_t::QP_MAX_ITERATIONS;
    case LEGD_QP_INFEASIBLE: return legd_msgs::controller_status_t::QP_INFEASIBLE;
    case LEGD_QP_NOT_RUN: return legd_msgs::controller_status_t::QP_NOT_RUN;
    default: return legd_msgs::controller_status_t::QP_NUMERICAL_ERROR;
  }
}

}  // namespace

legd_msgs::robot_state_t to_robot_state(const TelemetryRecord& r, double period_us,
                                        std::uint32_t stale_after_ticks) {
  legd_msgs::robot_state_t m;
  m.utime = r.utime_us;
  m.tick = static_cast<std::int64_t>(r.tick);
  m.daemon_mode = static_cast<std::int8_t>(r.state);
  const std::size_t n = r.num_joints;
  m.num_joints = static_cast<std::int32_t>(n);
  m.q.assign(r.q.begin(), r.q.begin() + static_cast<std::ptrdiff_t>(n));
  m.dq.assign(r.dq.begin(), r.dq.begin() + static_cast<std::ptrdiff_t>(n));
  m.tau.assign(r.tau.begin(), r.tau.begin() + static_cast<std::ptrdiff_t>(n));
  m.temperature.resize(n);
  m.joint_status.resize(n);
  m.joint_reply_age_us.resize(n);
  for (std::size_t j = 0; j < n; ++j) {
    m.temperature[j] = static_cast<float>(r.temperature[j]);
    std::int32_t bits = 0;
    const auto mode = static_cast<drivers::protocol::Mode>(r.drive_mode[j]);
    if (mode != drivers::protocol::Mode::kOff) bits |= legd_msgs::robot_state_t::JOINT_ENABLED;
    const std::uint16_t faults = ds::kOverTemperature | ds::kOverCurrent | ds::kSupplyVoltage | ds::kEncoderFault;
    if ((r.drive_status[j] & faults) != 0) bits |= legd_msgs::robot_state_t::JOINT_FAULT;
    if (r.age_ticks[j] > stale_after_ticks) bits |= legd_msgs::robot_state_t::JOINT_STALE;
    if ((r.drive_status[j] & ds::kOverTemperature) != 0) bits |= legd_msgs::robot_state_t::JOINT_OVER_TEMPERATURE;
    if ((r.drive_status[j] & ds::kPositionLimit) != 0) bits |= legd_msgs::robot_state_t::JOINT_POSITION_LIMIT;
    m.joint_status[j] = bits;
    m.joint_reply_age_us[j] = age_us(r.age_ticks[j], period_us);
  }
  std::copy(r.imu_quat_WI.begin(), r.imu_quat_WI.end(), m.imu_orientation);
  std::copy(r.imu_omega_I.begin(), r.imu_omega_I.end(), m.imu_angular_velocity);
  std::copy(r.imu_accel_I.begin(), r.imu_accel_I.end(), m.imu_linear_acceleration);
  m.imu_age_us = age_us(r.imu_age_ticks, period_us);
  m.base_valid = r.base_valid;
  std::copy(r.p_WB.begin(), r.p_WB.end(), m.base_position);
  std::copy(r.quat_WB.begin(), r.quat_WB.end(), m.base_orientation);
  std::copy(r.v_WB.begin(), r.v_WB.end(), m.base_linear_velocity);
  std::copy(r.omega_B.begin(), r.omega_B.end(), m.base_angular_velocity);
  std::copy(r.covariance_diag.begin(), r.covariance_diag.end(), m.base_covariance_diag);
  for (std::size_t f = 0; f < 4; ++f) {
    m.foot_contact[f] = r.contact[f] != 0;
    m.foot_contact_probability[f] = r.contact_probability[f];
  }
  return m;
}

legd_msgs::joint_command_t to_joint_command(const TelemetryRecord& r) {
  legd_msgs::joint_command_t m;
  m.utime = r.utime_us;
  m.tick = static_cast<std::int64_t>(r.tick);
  const std::size_t n = r.num_joints;
  const auto end = static_cast<std::ptrdiff_t>(n);
  m.num_joints = static_cast<std::int32_t>(n);
  m.mode.resize(n);
  for (std::size_t j = 0; j < n; ++j) m.mode[j] = static_cast<std::int8_t>(r.cmd_mode[j]);
  m.tau.assign(r.cmd_tau.begin(), r.cmd_tau.begin() + end);
  m.q.assign(r.cmd_q.begin(), r.cmd_q.begin() + end);
  m.dq.assign(r.cmd_dq.begin(), r.cmd_dq.begin() + end);
  m.kp.assign(r.cmd_kp.begin(), r.cmd_kp.begin() + end);
  m.kd.assign(r.cmd_kd.begin(), r.cmd_kd.begin() + end);
  return m;
}

legd_msgs::controller_status_t to_controller_status(const TelemetryRecord& r) {
  const legd_controller_status& s = r.status;
  legd_msgs::controller_status_t m;
  m.utime = r.utime_us;
  m.tick = static_cast<std::int64_t>(r.tick);
  m.qp_cost = s.qp_cost;
  m.qp_iterations = static_cast<std::int32_t>(s.qp_iterations);
  m.qp_status = qp_status_of(s.qp_status);
  for (int k = 0; k < 128; ++k) {
    if ((s.active_set[k / 64] >> (k % 64)) & 1U) m.active_constraints.push_back(k);
  }
  m.num_active_constraints = static_cast<std::int32_t>(m.active_constraints.size());
  m.disturbance_compensation = s.compensation_enabled != 0;
  std::copy(s.disturbance_wrench, s.disturbance_wrench + 6, m.disturbance_wrench);
  std::copy(s.torso_position_error, s.torso_position_error + 3, m.base_position_error);
  std::copy(s.torso_orientation_error, s.torso_orientation_error + 3, m.base_orientation_error);
  std::copy(s.torso_velocity_error, s.torso_velocity_error + 3, m.base_linear_velocity_error);
  std::copy(s.torso_velocity_error + 3, s.torso_velocity_error + 6, m.base_angular_velocity_error);
  for (int f = 0; f < 4; ++f) {
    for (int i = 0; i < 3; ++i) {
      m.swing_position_error[f][i] = s.swing_foot_error[f][i];
      m.swing_velocity_error[f][i] = 0.0;  // the plugin ABI carries no swing velocity error
    }
    m.contact_state[f] = s.contact[f] != 0 ? legd_msgs::controller_status_t::CONTACT_STANCE
                                          : legd_msgs::controller_status_t::CONTACT_SWING;
  }
  m.time_model_us = static_cast<float>(s.part_time_us[0]);
  m.time_estimator_us = static_cast<float>(s.part_time_us[1]);
  m.time_qp_setup_us = static_cast<float>(s.part_time_us[2]);
  m.time_qp_solve_us = static_cast<float>(s.part_time_us[3]);
  m.time_total_us = static_cast<float>(s.host_update_time_us);
  return m;
}

legd_msgs::loop_timing_t to_loop_timing(const LoopTimingSummary& s, std::int64_t utime_us) {
  legd_msgs::loop_timing_t m;
  m.utime = utime_us;
  m.first_tick = static_cast<std::int64_t>(s.first_tick);
  m.window_ticks = static_cast<std::int32_t>(s.window_ticks);
  m.period_target_us = s.period_target_us;
  m.period_mean_us = static_cast<float>(s.period_mean_us);
  m.period_min_us = static_cast<float>(s.period_min_us);
  m.period_max_us = static_cast<float>(s.period_max_us);
  m.tick_duration_mean_us = static_cast<float>(s.tick_duration_mean_us);
  m.tick_duration_p99_us = static_cast<float>(s.tick_duration_p99_us);
  m.tick_duration_max_us = static_cast<float>(s.tick_duration_max_us);
  m.wakeup_latency_mean_us = static_cast<float>(s.wakeup_latency_mean_us);
  m.wakeup_latency_p50_us = static_cast<float>(s.wakeup_latency_p50_us);
  m.wakeup_latency_p90_us = static_cast<float>(s.wakeup_latency_p90_us);
  m.wakeup_latency_p99_us = static_cast<float>(s.wakeup_latency_p99_us);
  m.wakeup_latency_p999_us = static_cast<float>(s.wakeup_latency_p999_us);
  m.wakeup_latency_max_us = static_cast<float>(s.wakeup_latency_max_us);
  m.overrun_count = static_cast<std::int64_t>(s.overrun_count);
  m.missed_periods = static_cast<std::int64_t>(s.missed_periods);
  return m;
}

legd_msgs::can_health_t to_can_health(const TelemetryRecord& r, const std::vector<std::string>& names) {
  legd_msgs::can_health_t m;
  m.utime = r.utime_us;
  m.tick = static_cast<std::int64_t>(r.tick);
  const std::size_t n = std::min<std::size_t>(r.num_buses, kMaxBusRecords);
  m.num_buses = static_cast<std::int32_t>(n);
  const auto i64 = [](std::uint64_t v) { return static_cast<std::int64_t>(v); };
  for (std::size_t b = 0; b < n; ++b) {
    const BusHealthRecord& h = r.buses[b];
    m.bus_name.push_back(b < names.size() ? names[b] : "bus" + std::to_string(b));
    m.state.push_back(static_cast<std::int8_t>(h.controller_state));
    m.tx_fail_run.push_back(static_cast<std::int32_t>(h.tx_fail_run));
    m.tx_frames.push_back(i64(h.tx_frames));
    m.tx_dropped.push_back(i64(h.tx_dropped));
    m.tx_no_buffer.push_back(i64(h.tx_no_buffer));
    m.tx_would_block.push_back(i64(h.tx_would_block));
    m.tx_errors.push_back(i64(h.tx_errors));
    m.rx_frames.push_back(i64(h.rx_frames));
    m.rx_overflow.push_back(i64(h.rx_overflow));
    m.rx_error_frames.push_back(i64(h.rx_error_frames));
    m.rx_bad_frames.push_back(i64(h.rx_bad_frames));
    m.rx_errors.push_back(i64(h.rx_errors));
    m.bus_off.push_back(i64(h.bus_off));
    m.error_passive.push_back(i64(h.error_passive));
    m.error_warning.push_back(i64(h.error_warning));
    m.controller_overflow.push_back(i64(h.controller_overflow));
  }
  return m;
}

legd_msgs::event_t to_event(const EventRecord& e, std::int64_t utime_us, std::int64_t sequence) {
  legd_msgs::event_t m;
  m.utime = utime_us;
  m.sequence = sequence;
  m.severity = static_cast<std::int8_t>(e.severity);
  m.code = static_cast<std::int32_t>(e.code);
  m.source = event_source(e);
  m.text = describe(e);
  return m;
}

}  // namespace legd::daemon
