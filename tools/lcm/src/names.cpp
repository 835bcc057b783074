// Names of the legd_msgs enumerations (names.hpp).

#include "legd/lcm_tools/names.hpp"

#include <legd_msgs/can_health_t.hpp>
#include <legd_msgs/controller_status_t.hpp>
#include <legd_msgs/event_t.hpp>
#include <legd_msgs/joint_command_t.hpp>
#include <legd_msgs/mode_command_t.hpp>

#include <array>
#include <cctype>
#include <span>
#include <utility>

namespace legd::lcm_tools {

namespace {

using Entry = std::pair<std::int8_t, std::string_view>;

template <std::size_t N>
std::string lookup(const std::array<Entry, N>& table, std::int8_t value, std::string_view kind) {
  for (const auto& [v, name] : table) {
    if (v == value) return std::string(name);
  }
  return std::string(kind) + "(" + std::to_string(value) + ")";
}

using Mode = legd_msgs::mode_command_t;
constexpr std::array<Entry, 7> kModes = {{{Mode::MODE_IDLE, "IDLE"},
                                          {Mode::MODE_DAMPING, "DAMPING"},
                                          {Mode::MODE_STAND_UP, "STAND_UP"},
                                          {Mode::MODE_CONTROL, "CONTROL"},
                                          {Mode::MODE_SIT_DOWN, "SIT_DOWN"},
                                          {Mode::MODE_ESTOP, "ESTOP"},
                                          {Mode::MODE_CLEAR_ESTOP, "CLEAR_ESTOP"}}};
// What an operator types (legd-ctl's command words) for the same modes.
constexpr std::array<Entry, 5> kModeWords = {{{Mode::MODE_DAMPING, "DAMP"},
                                              {Mode::MODE_STAND_UP, "STAND"},
                                              {Mode::MODE_CONTROL, "WALK"},
                                              {Mode::MODE_SIT_DOWN, "SIT"},
                                              {Mode::MODE_CLEAR_ESTOP, "CLEAR-ESTOP"}}};

}  // namespace

std::string mode_name(std::int8_t mode) { return lookup(kModes, mode, "MODE"); }

std::optional<std::int8_t> parse_mode(std::string_view name) {
  std::string upper;
  for (const char c : name) upper += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  if (upper.starts_with("MODE_")) upper.erase(0, 5);
  for (const auto& table : {std::span<const Entry>(kModes), std::span<const Entry>(kModeWords)}) {
    for (const auto& [value, known] : table) {
      if (known == upper) return value;
    }
  }
  return std::nullopt;
}

std::string_view mode_names_help() {
  return "idle, damping (damp), stand_up (stand), control (walk), sit_down (sit), estop";
}

std::string severity_name(std::int8_t severity) {
  using E = legd_msgs::event_t;
  static constexpr std::array<Entry, 5> kTable = {{{E::SEVERITY_DEBUG, "DEBUG"},
                                                   {E::SEVERITY_INFO, "INFO"},
                                                   {E::SEVERITY_WARNING, "WARNING"},
                                                   {E::SEVERITY_ERROR, "ERROR"},
                                                   {E::SEVERITY_FATAL, "FATAL"}}};
  return lookup(kTable, severity, "SEVERITY");
}

std::string qp_status_name(std::int8_t status) {
  using S = legd_msgs::controller_status_t;
  static constexpr std::array<Entry, 5> kTable = {{{S::QP_SOLVED, "SOLVED"},
                                                   {S::QP_MAX_ITERATIONS, "MAX_ITERATIONS"},
                                                   {S::QP_INFEASIBLE, "INFEASIBLE"},
                                                   {S::QP_NUMERICAL_ERROR, "NUMERICAL_ERROR"},
                                                   {S::QP_NOT_RUN, "NOT_RUN"}}};
  return lookup(kTable, status, "QP");
}

std::string contact_name(std::int8_t contact) {
  using S = legd_msgs::controller_status_t;
  static constexpr std::array<Entry, 4> kTable = {{{S::CONTACT_SWING, "SWING"},
                                                   {S::CONTACT_STANCE, "STANCE"},
                                                   {S::CONTACT_EARLY_TOUCHDOWN, "EARLY_TOUCHDOWN"},
                                                   {S::CONTACT_LOST, "LOST"}}};
  return lookup(kTable, contact, "CONTACT");
}

std::string joint_mode_name(std::int8_t mode) {
  using C = legd_msgs::joint_command_t;
  static constexpr std::array<Entry, 5> kTable = {{{C::MODE_OFF, "OFF"},
                                                   {C::MODE_FREEZE, "FREEZE"},
                                                   {C::MODE_DAMPING, "DAMPING"},
                                                   {C::MODE_TORQUE, "TORQUE"},
                                                   {C::MODE_JOINT_IMPEDANCE, "JOINT_IMPEDANCE"}}};
  return lookup(kTable, mode, "MODE");
}

std::string can_state_name(std::int8_t state) {
  using H = legd_msgs::can_health_t;
  static constexpr std::array<Entry, 4> kTable = {{{H::STATE_ERROR_ACTIVE, "ERROR_ACTIVE"},
                                                   {H::STATE_ERROR_WARNING, "ERROR_WARNING"},
                                                   {H::STATE_ERROR_PASSIVE, "ERROR_PASSIVE"},
                                                   {H::STATE_BUS_OFF, "BUS_OFF"}}};
  return lookup(kTable, state, "STATE");
}

}  // namespace legd::lcm_tools
