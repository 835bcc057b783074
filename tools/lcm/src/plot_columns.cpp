// legd-plot's CSV columns (plot_columns.hpp).

#include "plot_columns.hpp"

#include <cstddef>

namespace legd::lcm_tools::plot {

namespace {

template <class Message, class Member>
void add_per_joint(std::vector<Column<Message>>& columns, const std::string& prefix, int num_joints,
                   Member member) {
  for (int i = 0; i < num_joints; ++i) {
    const auto j = static_cast<std::size_t>(i);
    columns.push_back({prefix + "_" + std::to_string(i), [j, member](const Message& m) {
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

std::vector<Column<legd_msgs::robot_state_t>> state_columns(int num_joints) {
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
  add_per_joint(columns, "q", num_joints, &S::q);
  add_per_joint(columns, "dq", num_joints, &S::dq);
  add_per_joint(columns, "tau", num_joints, &S::tau);
  return columns;
}

std::vector<Column<legd_msgs::joint_command_t>> command_columns(int num_joints) {
  using C = legd_msgs::joint_command_t;
  std::vector<Column<C>> columns = {
      {"tick", [](const C& m) { return static_cast<double>(m.tick); }},
  };
  add_per_joint(columns, "mode", num_joints, &C::mode);
  add_per_joint(columns, "tau", num_joints, &C::tau);
  add_per_joint(columns, "q", num_joints, &C::q);
  add_per_joint(columns, "dq", num_joints, &C::dq);
  add_per_joint(columns, "kp", num_joints, &C::kp);
  add_per_joint(columns, "kd", num_joints, &C::kd);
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
