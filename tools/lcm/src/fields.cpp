// Field-by-field dumps of legd_msgs messages (summary.hpp, print_fields). The field
// order is the .lcm files' order.

#include "legd/lcm_tools/names.hpp"
#include "legd/lcm_tools/summary.hpp"

#include <cstdint>
#include <iomanip>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace legd::lcm_tools {

namespace {

template <class T>
void write_value(std::ostream& out, const T& value);

template <class Range>
void write_range(std::ostream& out, const Range& range) {
  out << '[';
  bool first = true;
  for (const auto& element : range) {
    if (!first) out << ' ';
    first = false;
    write_value(out, element);
  }
  out << ']';
}

template <class T>
void write_value(std::ostream& out, const T& value) {
  if constexpr (std::is_array_v<T>) {
    write_range(out, value);
  } else if constexpr (std::is_same_v<T, std::string>) {
    out << std::quoted(value);
  } else if constexpr (std::is_same_v<T, std::int8_t>) {
    out << static_cast<int>(value);  // int8_t is a number here (booleans too), not a char
  } else if constexpr (std::is_floating_point_v<T>) {
    out << std::setprecision(std::is_same_v<T, float> ? 7 : 10) << value;
  } else if constexpr (std::is_arithmetic_v<T>) {
    out << value;
  } else {
    write_range(out, value);  // std::vector
  }
}

/// Writes `name: value` lines at one indentation.
class Fields {
 public:
  Fields(std::ostream& out, int indent) : out_(out), indent_(indent) {}

  template <class T>
  void operator()(std::string_view name, const T& value) {
    start(name);
    write_value(out_, value);
    out_ << '\n';
  }

  /// A field with its meaning after it, e.g. `daemon_mode: 3 (CONTROL)`.
  template <class T>
  void operator()(std::string_view name, const T& value, const std::string& meaning) {
    start(name);
    write_value(out_, value);
    out_ << " (" << meaning << ")\n";
  }

  /// A per-element array of names: `contact_state: [1 1 0 1] (STANCE STANCE SWING STANCE)`.
  template <class Range, class Namer>
  void named(std::string_view name, const Range& values, Namer namer) {
    std::string meaning;
    for (const auto v : values) {
      if (!meaning.empty()) meaning += ' ';
      meaning.append(namer(v));
    }
    (*this)(name, values, meaning);
  }

 private:
  void start(std::string_view name) {
    out_ << std::string(static_cast<std::size_t>(indent_), ' ') << name << ": ";
  }
  std::ostream& out_;
  int indent_;
};

}  // namespace

void print_fields(std::ostream& out, const legd_msgs::robot_state_t& m, int indent) {
  Fields f(out, indent);
  f("utime", m.utime);
  f("tick", m.tick);
  f("daemon_mode", m.daemon_mode, mode_name(m.daemon_mode));
  f("num_joints", m.num_joints);
  f("q", m.q);
  f("dq", m.dq);
  f("tau", m.tau);
  f("temperature", m.temperature);
  f("joint_status", m.joint_status);
  f("joint_reply_age_us", m.joint_reply_age_us);
  f("imu_orientation", m.imu_orientation);
  f("imu_angular_velocity", m.imu_angular_velocity);
  f("imu_linear_acceleration", m.imu_linear_acceleration);
  f("imu_age_us", m.imu_age_us);
  f("base_valid", m.base_valid);
  f("base_position", m.base_position);
  f("base_orientation", m.base_orientation);
  f("base_linear_velocity", m.base_linear_velocity);
  f("base_angular_velocity", m.base_angular_velocity);
  f("base_covariance_diag", m.base_covariance_diag);
  f("foot_contact", m.foot_contact);
  f("foot_contact_probability", m.foot_contact_probability);
}

void print_fields(std::ostream& out, const legd_msgs::robot_info_t& m, int indent) {
  Fields f(out, indent);
  f("utime", m.utime);
  f("robot_name", m.robot_name);
  f("controller_name", m.controller_name);
  f("num_joints", m.num_joints);
  f("joint_names", m.joint_names);
  f("foot_names", m.foot_names);
}

void print_fields(std::ostream& out, const legd_msgs::joint_command_t& m, int indent) {
  Fields f(out, indent);
  f("utime", m.utime);
  f("tick", m.tick);
  f("num_joints", m.num_joints);
  f.named("mode", m.mode, joint_mode_name);
  f("tau", m.tau);
  f("q", m.q);
  f("dq", m.dq);
  f("kp", m.kp);
  f("kd", m.kd);
}

void print_fields(std::ostream& out, const legd_msgs::controller_status_t& m, int indent) {
  Fields f(out, indent);
  f("utime", m.utime);
  f("tick", m.tick);
  f("qp_cost", m.qp_cost);
  f("qp_iterations", m.qp_iterations);
  f("qp_status", m.qp_status, qp_status_name(m.qp_status));
  f("num_active_constraints", m.num_active_constraints);
  f("active_constraints", m.active_constraints);
  f("disturbance_compensation", m.disturbance_compensation);
  f("disturbance_wrench", m.disturbance_wrench);
  f("base_position_error", m.base_position_error);
  f("base_orientation_error", m.base_orientation_error);
  f("base_linear_velocity_error", m.base_linear_velocity_error);
  f("base_angular_velocity_error", m.base_angular_velocity_error);
  f("swing_position_error", m.swing_position_error);
  f("swing_velocity_error", m.swing_velocity_error);
  f.named("contact_state", m.contact_state, contact_name);
  f("time_model_us", m.time_model_us);
  f("time_estimator_us", m.time_estimator_us);
  f("time_qp_setup_us", m.time_qp_setup_us);
  f("time_qp_solve_us", m.time_qp_solve_us);
  f("time_total_us", m.time_total_us);
}

void print_fields(std::ostream& out, const legd_msgs::loop_timing_t& m, int indent) {
  Fields f(out, indent);
  f("utime", m.utime);
  f("first_tick", m.first_tick);
  f("window_ticks", m.window_ticks);
  f("period_target_us", m.period_target_us);
  f("period_mean_us", m.period_mean_us);
  f("period_min_us", m.period_min_us);
  f("period_max_us", m.period_max_us);
  f("tick_duration_mean_us", m.tick_duration_mean_us);
  f("tick_duration_p99_us", m.tick_duration_p99_us);
  f("tick_duration_max_us", m.tick_duration_max_us);
  f("wakeup_latency_mean_us", m.wakeup_latency_mean_us);
  f("wakeup_latency_p50_us", m.wakeup_latency_p50_us);
  f("wakeup_latency_p90_us", m.wakeup_latency_p90_us);
  f("wakeup_latency_p99_us", m.wakeup_latency_p99_us);
  f("wakeup_latency_p999_us", m.wakeup_latency_p999_us);
  f("wakeup_latency_max_us", m.wakeup_latency_max_us);
  f("overrun_count", m.overrun_count);
  f("missed_periods", m.missed_periods);
}

void print_fields(std::ostream& out, const legd_msgs::event_t& m, int indent) {
  Fields f(out, indent);
  f("utime", m.utime);
  f("sequence", m.sequence);
  f("severity", m.severity, severity_name(m.severity));
  f("code", m.code);
  f("source", m.source);
  f("text", m.text);
}

void print_fields(std::ostream& out, const legd_msgs::param_desc_t& m, int indent) {
  Fields f(out, indent);
  f("utime", m.utime);
  f("name", m.name);
  f("unit", m.unit);
  f("description", m.description);
  f("min_value", m.min_value);
  f("max_value", m.max_value);
  f("default_value", m.default_value);
  f("current_value", m.current_value);
}

void print_fields(std::ostream& out, const legd_msgs::param_list_t& m, int indent) {
  Fields f(out, indent);
  f("utime", m.utime);
  f("num_params", m.num_params);
  for (std::size_t i = 0; i < m.params.size(); ++i) {
    out << std::string(static_cast<std::size_t>(indent), ' ') << "params[" << i << "]:\n";
    print_fields(out, m.params[i], indent + 2);
  }
}

void print_fields(std::ostream& out, const legd_msgs::param_get_t& m, int indent) {
  Fields f(out, indent);
  f("utime", m.utime);
  f("request_id", m.request_id);
  f("name", m.name);
}

void print_fields(std::ostream& out, const legd_msgs::param_set_t& m, int indent) {
  Fields f(out, indent);
  f("utime", m.utime);
  f("request_id", m.request_id);
  f("name", m.name);
  f("value", m.value);
}

void print_fields(std::ostream& out, const legd_msgs::param_ack_t& m, int indent) {
  Fields f(out, indent);
  f("utime", m.utime);
  f("request_id", m.request_id);
  f("request_utime", m.request_utime);
  f("name", m.name);
  f("ok", m.ok);
  f("reason", m.reason);
  f("value", m.value);
}

void print_fields(std::ostream& out, const legd_msgs::mode_command_t& m, int indent) {
  Fields f(out, indent);
  f("utime", m.utime);
  f("request_id", m.request_id);
  f("requested_mode", m.requested_mode, mode_name(m.requested_mode));
  f("vx", m.vx);
  f("vy", m.vy);
  f("yaw_rate", m.yaw_rate);
}

void print_fields(std::ostream& out, const legd_msgs::can_health_t& m, int indent) {
  Fields f(out, indent);
  f("utime", m.utime);
  f("tick", m.tick);
  f("num_buses", m.num_buses);
  f("bus_name", m.bus_name);
  f.named("state", m.state, can_state_name);
  f("tx_fail_run", m.tx_fail_run);
  f("tx_frames", m.tx_frames);
  f("tx_dropped", m.tx_dropped);
  f("tx_no_buffer", m.tx_no_buffer);
  f("tx_would_block", m.tx_would_block);
  f("tx_errors", m.tx_errors);
  f("rx_frames", m.rx_frames);
  f("rx_overflow", m.rx_overflow);
  f("rx_error_frames", m.rx_error_frames);
  f("rx_bad_frames", m.rx_bad_frames);
  f("rx_errors", m.rx_errors);
  f("bus_off", m.bus_off);
  f("error_passive", m.error_passive);
  f("error_warning", m.error_warning);
  f("controller_overflow", m.controller_overflow);
}

}  // namespace legd::lcm_tools
