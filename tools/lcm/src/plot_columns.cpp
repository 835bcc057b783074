// legd-plot's CSV columns (plot_columns.hpp).

#include "plot_columns.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace legd::lcm_tools::plot {

namespace {

template <class Message, class Member>
void add_per_joint(std::vector<Column<Message>>& columns, const std::string& prefix,
                   const std::vector<std::string>& joints, Member member) {
  for (std::size_t j = 0; j < joints.size(); ++j) {
    columns.push_back({prefix + "_" + joints[j], [j, member](const Message& m) {
                         return static_cast<double>((m.*member)[j]);
                       }});
  }
}

template <class Message, std::size_t N>
void add_vector(std::vector<Column<Message>>& columns, const std::vector<std::string>& names,
                double (Message::*member)[N]) {
  for (std::size_t i = 0; i < N && i < names.size(); ++i) {
    columns.push_back({names[i], [i, member](const Message& m) { return (m.*member)[i]; }});
  }
}

}  // namespace

std::vector<std::string> joint_labels(const std::vector<std::string>& names, int num_joints) {
  std::vector<std::string> labels;
  const bool named = names.size() == static_cast<std::size_t>(std::max(num_joints, 0));
  for (int i = 0; i < num_joints; ++i) {
    const std::string& name = named ? names[static_cast<std::size_t>(i)] : std::string();
    const bool usable = !name.empty() && name.find_first_of(", '\"") == std::string::npos;
    labels.push_back(usable ? name : std::to_string(i));
  }
  return labels;
}

double yaw_of(const double q[4]) {
  return std::atan2(2.0 * (q[0] * q[3] + q[1] * q[2]), 1.0 - 2.0 * (q[2] * q[2] + q[3] * q[3]));
}

std::vector<Column<legd_msgs::robot_state_t>> state_columns(const std::vector<std::string>& joints,
                                                            const std::vector<std::string>& feet) {
  using S = legd_msgs::robot_state_t;
  std::vector<Column<S>> columns = {
      {"tick", [](const S& m) { return static_cast<double>(m.tick); }},
      {"daemon_mode", [](const S& m) { return static_cast<double>(m.daemon_mode); }},
      {"base_valid", [](const S& m) { return static_cast<double>(m.base_valid); }},
  };
  add_vector(columns, {"base_x", "base_y", "base_z"}, &S::base_position);
  add_vector(columns, {"base_qw", "base_qx", "base_qy", "base_qz"}, &S::base_orientation);
  add_vector(columns, {"base_vx", "base_vy", "base_vz"}, &S::base_linear_velocity);
  add_vector(columns, {"base_wx", "base_wy", "base_wz"}, &S::base_angular_velocity);
  // v_H = R_z(yaw)^T v_W: the frame of mode_command_t's vx, vy.
  columns.push_back({"base_vx_h", [](const S& m) {
                       const double yaw = yaw_of(m.base_orientation);
                       return std::cos(yaw) * m.base_linear_velocity[0] + std::sin(yaw) * m.base_linear_velocity[1];
                     }});
  columns.push_back({"base_vy_h", [](const S& m) {
                       const double yaw = yaw_of(m.base_orientation);
                       return -std::sin(yaw) * m.base_linear_velocity[0] + std::cos(yaw) * m.base_linear_velocity[1];
                     }});
  // omega_W = R_WB omega_B, its z: the yaw rate a command asks for.
  columns.push_back({"base_wz_w", [](const S& m) {
                       const double* q = m.base_orientation;
                       const double* w = m.base_angular_velocity;
                       return 2.0 * (q[1] * q[3] - q[0] * q[2]) * w[0] + 2.0 * (q[2] * q[3] + q[0] * q[1]) * w[1] +
                              (1.0 - 2.0 * (q[1] * q[1] + q[2] * q[2])) * w[2];
                     }});
  for (std::size_t f = 0; f < 4 && f < feet.size(); ++f) {
    columns.push_back({"contact_" + feet[f], [f](const S& m) { return m.foot_contact[f] ? 1.0 : 0.0; }});
  }
  add_per_joint(columns, "q", joints, &S::q);
  add_per_joint(columns, "dq", joints, &S::dq);
  add_per_joint(columns, "tau", joints, &S::tau);
  return columns;
}

std::vector<Column<legd_msgs::joint_command_t>> command_columns(const std::vector<std::string>& joints) {
  using C = legd_msgs::joint_command_t;
  std::vector<Column<C>> columns = {
      {"tick", [](const C& m) { return static_cast<double>(m.tick); }},
  };
  add_per_joint(columns, "mode", joints, &C::mode);
  add_per_joint(columns, "tau", joints, &C::tau);
  add_per_joint(columns, "q", joints, &C::q);
  add_per_joint(columns, "dq", joints, &C::dq);
  add_per_joint(columns, "kp", joints, &C::kp);
  add_per_joint(columns, "kd", joints, &C::kd);
  return columns;
}

std::vector<Column<legd_msgs::controller_status_t>> status_columns(const std::vector<std::string>& feet) {
  using St = legd_msgs::controller_status_t;
  std::vector<Column<St>> columns = {
      {"tick", [](const St& m) { return static_cast<double>(m.tick); }},
      {"qp_status", [](const St& m) { return static_cast<double>(m.qp_status); }},
      {"qp_iterations", [](const St& m) { return static_cast<double>(m.qp_iterations); }},
  };
  for (std::size_t f = 0; f < 4 && f < feet.size(); ++f) {
    columns.push_back({"plan_" + feet[f], [f](const St& m) {
                         const auto c = m.contact_state[f];
                         return c == St::CONTACT_STANCE || c == St::CONTACT_EARLY_TOUCHDOWN ? 1.0 : 0.0;
                       }});
  }
  columns.push_back({"time_total_us", [](const St& m) { return static_cast<double>(m.time_total_us); }});
  return columns;
}

std::vector<Column<legd_msgs::loop_timing_t>> timing_columns() {
  using T = legd_msgs::loop_timing_t;
  const auto f = [](float T::*member) {
    return [member](const T& m) { return static_cast<double>(m.*member); };
  };
  return {
      {"first_tick", [](const T& m) { return static_cast<double>(m.first_tick); }},
      {"window_ticks", [](const T& m) { return static_cast<double>(m.window_ticks); }},
      {"period_target_us", [](const T& m) { return static_cast<double>(m.period_target_us); }},
      {"period_mean_us", f(&T::period_mean_us)},
      {"period_min_us", f(&T::period_min_us)},
      {"period_max_us", f(&T::period_max_us)},
      {"tick_duration_mean_us", f(&T::tick_duration_mean_us)},
      {"tick_duration_p99_us", f(&T::tick_duration_p99_us)},
      {"tick_duration_max_us", f(&T::tick_duration_max_us)},
      {"wakeup_latency_mean_us", f(&T::wakeup_latency_mean_us)},
      {"wakeup_latency_p50_us", f(&T::wakeup_latency_p50_us)},
      {"wakeup_latency_p90_us", f(&T::wakeup_latency_p90_us)},
      {"wakeup_latency_p99_us", f(&T::wakeup_latency_p99_us)},
      {"wakeup_latency_p999_us", f(&T::wakeup_latency_p999_us)},
      {"wakeup_latency_max_us", f(&T::wakeup_latency_max_us)},
      {"overrun_count", [](const T& m) { return static_cast<double>(m.overrun_count); }},
      {"missed_periods", [](const T& m) { return static_cast<double>(m.missed_periods); }},
  };
}

}  // namespace legd::lcm_tools::plot
