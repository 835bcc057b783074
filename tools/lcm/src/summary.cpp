// One-line summaries of legd_msgs messages (summary.hpp).

#include "legd/lcm_tools/summary.hpp"

#include "legd/lcm_tools/names.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>

namespace legd::lcm_tools {

namespace {

__attribute__((format(printf, 1, 2))) std::string format(const char* pattern, ...) {
  char buffer[512];
  va_list args;
  va_start(args, pattern);
  const int n = std::vsnprintf(buffer, sizeof buffer, pattern, args);
  va_end(args);
  if (n < 0) return {};
  return std::string(buffer, static_cast<std::size_t>(std::min<int>(n, sizeof buffer - 1)));
}

std::string vec3(const double (&v)[3]) { return format("[%.3f %.3f %.3f]", v[0], v[1], v[2]); }

double norm3(const double (&v)[3]) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

}  // namespace

std::string summary(const legd_msgs::robot_state_t& m) {
  using S = legd_msgs::robot_state_t;
  int faults = 0;
  int stale = 0;
  for (const auto status : m.joint_status) {
    faults += (status & S::JOINT_FAULT) != 0;
    stale += (status & S::JOINT_STALE) != 0;
  }
  std::string line =
      format("mode %s tick %lld", mode_name(m.daemon_mode).c_str(), static_cast<long long>(m.tick));
  if (m.base_valid) {
    line += " p_WB " + vec3(m.base_position) + " m v_WB " + vec3(m.base_linear_velocity) + " m/s";
  } else {
    line += " base not valid";
  }
  if (faults != 0 || stale != 0) line += format(" joints: %d fault %d stale", faults, stale);
  return line;
}

std::string summary(const legd_msgs::robot_info_t& m) {
  return format("robot %s controller %s, %d joints", m.robot_name.c_str(),
                m.controller_name.empty() ? "(none)" : m.controller_name.c_str(), m.num_joints);
}

std::string summary(const legd_msgs::joint_command_t& m) {
  double tau_max = 0.0;
  for (const double tau : m.tau) tau_max = std::max(tau_max, std::abs(tau));
  std::string modes = m.mode.empty() ? std::string("-") : joint_mode_name(m.mode.front());
  if (std::any_of(m.mode.begin(), m.mode.end(),
                  [&](std::int8_t x) { return x != m.mode.front(); })) {
    modes = "mixed";
  }
  return format("tick %lld %d joints mode %s |tau|max %.2f Nm", static_cast<long long>(m.tick),
                m.num_joints, modes.c_str(), tau_max);
}

std::string summary(const legd_msgs::controller_status_t& m) {
  // One letter per foot (LF RF LH RH): S stance, - swing, E early touchdown, L lost.
  std::string contacts;
  for (const auto c : m.contact_state) {
    const std::string name = contact_name(c);
    contacts += name == "SWING" ? '-' : name == "EARLY_TOUCHDOWN" ? 'E' : name.front();
  }
  return format(
      "tick %lld qp %s it %d cost %.3g active %d |e_p| %.3f m |e_v| %.3f m/s "
      "contacts %s dist %s t %.0f us",
      static_cast<long long>(m.tick), qp_status_name(m.qp_status).c_str(), m.qp_iterations,
      m.qp_cost, m.num_active_constraints, norm3(m.base_position_error),
      norm3(m.base_linear_velocity_error), contacts.c_str(),
      m.disturbance_compensation ? "on" : "off", static_cast<double>(m.time_total_us));
}

std::string summary(const legd_msgs::loop_timing_t& m) {
  return format(
      "%d ticks jitter p99 %.0f us max %.0f us, tick p99 %.0f us max %.0f us, "
      "period %.1f us [%.0f..%.0f], overruns %lld missed %lld",
      m.window_ticks, static_cast<double>(m.wakeup_latency_p99_us),
      static_cast<double>(m.wakeup_latency_max_us), static_cast<double>(m.tick_duration_p99_us),
      static_cast<double>(m.tick_duration_max_us), static_cast<double>(m.period_mean_us),
      static_cast<double>(m.period_min_us), static_cast<double>(m.period_max_us),
      static_cast<long long>(m.overrun_count), static_cast<long long>(m.missed_periods));
}

std::string summary(const legd_msgs::event_t& m) {
  return format("#%lld %s code %d %s: ", static_cast<long long>(m.sequence),
                severity_name(m.severity).c_str(), m.code, m.source.c_str()) +
         m.text;
}

std::string summary(const legd_msgs::param_desc_t& m) {
  return m.name + format(" = %g %s [%g, %g] default %g", m.current_value, m.unit.c_str(),
                         m.min_value, m.max_value, m.default_value);
}

std::string summary(const legd_msgs::param_list_t& m) {
  return format("%d parameters", m.num_params);
}

std::string summary(const legd_msgs::param_get_t& m) {
  return format("id %lld get ", static_cast<long long>(m.request_id)) +
         (m.name.empty() ? std::string("(all)") : m.name);
}

std::string summary(const legd_msgs::param_set_t& m) {
  return format("id %lld set ", static_cast<long long>(m.request_id)) + m.name +
         format(" = %g", m.value);
}

std::string summary(const legd_msgs::param_ack_t& m) {
  std::string line = format("id %lld ", static_cast<long long>(m.request_id)) +
                     (m.name.empty() ? std::string("(all)") : m.name);
  line += m.ok ? " ok" : " refused: " + m.reason;
  return line + format(" value %g", m.value);
}

std::string summary(const legd_msgs::mode_command_t& m) {
  return format("id %lld %s vx %.2f vy %.2f yaw_rate %.2f", static_cast<long long>(m.request_id),
                mode_name(m.requested_mode).c_str(), m.vx, m.vy, m.yaw_rate);
}

std::string summary(const legd_msgs::can_health_t& m) {
  // The arrays are num_buses long when the message decoded (decode checks the lengths).
  std::string line;
  for (std::size_t b = 0; b < static_cast<std::size_t>(std::max(m.num_buses, 0)); ++b) {
    if (!line.empty()) line += ", ";
    line += m.bus_name[b] + " " + can_state_name(m.state[b]) +
            format(" rx %lld tx %lld", static_cast<long long>(m.rx_frames[b]), static_cast<long long>(m.tx_frames[b]));
    const long long trouble = m.tx_dropped[b] + m.rx_overflow[b] + m.rx_error_frames[b] + m.bus_off[b];
    if (trouble != 0) {
      line += format(" (dropped %lld overflow %lld error frames %lld bus-off %lld)",
                     static_cast<long long>(m.tx_dropped[b]), static_cast<long long>(m.rx_overflow[b]),
                     static_cast<long long>(m.rx_error_frames[b]), static_cast<long long>(m.bus_off[b]));
    }
  }
  return line.empty() ? std::string("no buses") : line;
}

}  // namespace legd::lcm_tools
