#pragma once
// legd-plot's CSV columns: for each logged type, the columns it writes and how each is
// read from a message. Header and rows come from the same table, so they cannot drift.

#include <legd_msgs/controller_status_t.hpp>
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

/// The joint names of robot_info_t, or "0", "1", ... when the log has none (or they do
/// not match the joint count): the suffix of the per-joint columns (q_LF_HAA, q_0).
std::vector<std::string> joint_labels(const std::vector<std::string>& names, int num_joints);

/// robot_state_t: tick, mode, base pose and velocity (world frame), the base velocity in
/// the heading frame (base_vx_h, base_vy_h: what a walking command asks for) and the yaw
/// rate about world z (base_wz_w), the estimator's contacts (contact_LF ..), then per
/// joint q, dq, tau. Rows of another joint count do not fit and are skipped.
std::vector<Column<legd_msgs::robot_state_t>> state_columns(const std::vector<std::string>& joints,
                                                            const std::vector<std::string>& feet);
/// joint_command_t: tick, per joint mode, tau, q, dq, kp, kd.
std::vector<Column<legd_msgs::joint_command_t>> command_columns(const std::vector<std::string>& joints);
/// controller_status_t: tick, QP status and iterations, the controller's planned
/// contacts (plan_LF ..: 1 stance or early touch-down, 0 swing or lost), update time.
std::vector<Column<legd_msgs::controller_status_t>> status_columns(const std::vector<std::string>& feet);
/// loop_timing_t: every field.
std::vector<Column<legd_msgs::loop_timing_t>> timing_columns();

/// Yaw [rad] of a (w, x, y, z) quaternion.
double yaw_of(const double q[4]);

}  // namespace legd::lcm_tools::plot
