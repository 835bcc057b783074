#pragma once
// legd-plot's CSV columns: for each logged type, the columns it writes and how each is
// read from a message. Header and rows come from the same table, so they cannot drift.

#include <legd_msgs/joint_command_t.hpp>
#include <legd_msgs/loop_timing_t.hpp>
#include <legd_msgs/robot_state_t.hpp>

#include <functional>
#include <string>
#include <vector>

namespace legd::lcm_tools::plot {

template <class Message>
struct Column {
  std::string name;
  std::function<double(const Message&)> get;
};

/// robot_state_t: tick, mode, base pose and velocity, per joint q, dq, tau (q_0 .. for
/// `num_joints` joints). Rows of another joint count do not fit and are skipped.
std::vector<Column<legd_msgs::robot_state_t>> state_columns(int num_joints);
/// joint_command_t: tick, per joint mode, tau, q, dq, kp, kd.
std::vector<Column<legd_msgs::joint_command_t>> command_columns(int num_joints);
/// loop_timing_t: every field.
std::vector<Column<legd_msgs::loop_timing_t>> timing_columns();

}  // namespace legd::lcm_tools::plot
