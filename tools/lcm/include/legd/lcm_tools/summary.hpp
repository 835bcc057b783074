#pragma once
// One-line summaries of legd_msgs messages (legd-spy's "latest" column, legd-ctl's event
// lines) and their field-by-field dumps (legd-spy --print). Not real-time code.

#include <legd_msgs/can_health_t.hpp>
#include <legd_msgs/controller_status_t.hpp>
#include <legd_msgs/event_t.hpp>
#include <legd_msgs/joint_command_t.hpp>
#include <legd_msgs/loop_timing_t.hpp>
#include <legd_msgs/mode_command_t.hpp>
#include <legd_msgs/param_ack_t.hpp>
#include <legd_msgs/param_desc_t.hpp>
#include <legd_msgs/param_get_t.hpp>
#include <legd_msgs/param_list_t.hpp>
#include <legd_msgs/param_set_t.hpp>
#include <legd_msgs/robot_info_t.hpp>
#include <legd_msgs/robot_state_t.hpp>

#include <ostream>
#include <string>

namespace legd::lcm_tools {

/// One line, no newline, e.g. for robot_state_t
/// "mode CONTROL tick 1200 p_WB [0.01 -0.00 0.52] v_WB [0.30 0.00 -0.01]".
std::string summary(const legd_msgs::robot_state_t& m);
std::string summary(const legd_msgs::robot_info_t& m);
std::string summary(const legd_msgs::joint_command_t& m);
std::string summary(const legd_msgs::controller_status_t& m);
std::string summary(const legd_msgs::loop_timing_t& m);
std::string summary(const legd_msgs::event_t& m);
std::string summary(const legd_msgs::param_desc_t& m);
std::string summary(const legd_msgs::param_list_t& m);
std::string summary(const legd_msgs::param_get_t& m);
std::string summary(const legd_msgs::param_set_t& m);
std::string summary(const legd_msgs::param_ack_t& m);
std::string summary(const legd_msgs::mode_command_t& m);
/// "can0 ERROR_ACTIVE rx 1200 tx 1200, can1 BUS_OFF rx 3 tx 0 (bus-off 1), ..."
std::string summary(const legd_msgs::can_health_t& m);

/// Every field, one `name: value` line each (arrays as `[a b c]`, per-foot and per-joint
/// arrays of arrays one row per element), indented by `indent` spaces.
void print_fields(std::ostream& out, const legd_msgs::robot_state_t& m, int indent = 0);
void print_fields(std::ostream& out, const legd_msgs::robot_info_t& m, int indent = 0);
void print_fields(std::ostream& out, const legd_msgs::joint_command_t& m, int indent = 0);
void print_fields(std::ostream& out, const legd_msgs::controller_status_t& m, int indent = 0);
void print_fields(std::ostream& out, const legd_msgs::loop_timing_t& m, int indent = 0);
void print_fields(std::ostream& out, const legd_msgs::event_t& m, int indent = 0);
void print_fields(std::ostream& out, const legd_msgs::param_desc_t& m, int indent = 0);
void print_fields(std::ostream& out, const legd_msgs::param_list_t& m, int indent = 0);
void print_fields(std::ostream& out, const legd_msgs::param_get_t& m, int indent = 0);
void print_fields(std::ostream& out, const legd_msgs::param_set_t& m, int indent = 0);
void print_fields(std::ostream& out, const legd_msgs::param_ack_t& m, int indent = 0);
void print_fields(std::ostream& out, const legd_msgs::mode_command_t& m, int indent = 0);
void print_fields(std::ostream& out, const legd_msgs::can_health_t& m, int indent = 0);

}  // namespace legd::lcm_tools
