#pragma once
// Names of the enumerations in legd_msgs (the `const` values in lcmtypes/*.lcm), for
// printing and for parsing what an operator types. Not real-time code.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace legd::lcm_tools {

/// mode_command_t::MODE_* as its name without the prefix ("CONTROL"); "MODE(9)" if unknown.
std::string mode_name(std::int8_t mode);
/// A daemon mode from its name, case-insensitive, with or without "MODE_" ("control",
/// "STAND_UP", "mode_estop"), or the operator's words ("stand", "sit", "damp", "walk").
std::optional<std::int8_t> parse_mode(std::string_view name);
/// The accepted names, for an error message.
std::string_view mode_names_help();

/// event_t::SEVERITY_* without the prefix ("WARNING").
std::string severity_name(std::int8_t severity);
/// controller_status_t::QP_* without the prefix ("SOLVED").
std::string qp_status_name(std::int8_t status);
/// controller_status_t::CONTACT_* without the prefix ("STANCE").
std::string contact_name(std::int8_t contact);
/// joint_command_t::MODE_* without the prefix ("JOINT_IMPEDANCE").
std::string joint_mode_name(std::int8_t mode);
/// can_health_t::STATE_* without the prefix ("BUS_OFF").
std::string can_state_name(std::int8_t state);

}  // namespace legd::lcm_tools
