#pragma once
// legd's default LCM URL and channel names. The table of who publishes what, and at
// which rate, is in lcmtypes/README.md; the message types are legd_msgs::*_t, generated
// from lcmtypes/*.lcm.
//
// Constants only: real-time safe to read. (Publishing is not: lcm::LCM::publish can
// block, so the real-time tick never calls it.)
//
// The namespace is legd::msgs (the hand-written companion of the generated legd_msgs),
// not legd::lcm, on purpose: inside namespace legd a nested `lcm` would hide LCM's own
// ::lcm, and `lcm::LCM` would stop compiling.

#include <array>
#include <string_view>

namespace legd::msgs {

/// UDP multicast on the host only: ttl=0 keeps every datagram on this machine, so
/// telemetry and commands never reach the robot's network by accident. Talking to
/// another machine is a deliberate choice of a different URL (e.g. ttl=1).
inline constexpr char kUrl[] = "udpm://239.255.76.67:7667?ttl=0";

/// The multicast group of kUrl and the route tools/netns-run adds for it on `lo`.
inline constexpr char kMulticastGroup[] = "239.255.76.67";
inline constexpr int kMulticastPort = 7667;
inline constexpr char kMulticastRoute[] = "239.255.76.0/24";

static_assert(std::string_view(kUrl).ends_with("?ttl=0"), "the default URL must be host-only");
static_assert(std::string_view(kUrl).find(kMulticastGroup) != std::string_view::npos);

/// Channel names; the comment names the message type carried.
namespace channel {
inline constexpr char kState[] = "LEGD_STATE";            ///< legd_msgs::robot_state_t
inline constexpr char kCommand[] = "LEGD_COMMAND";        ///< legd_msgs::joint_command_t
inline constexpr char kStatus[] = "LEGD_STATUS";          ///< legd_msgs::controller_status_t
inline constexpr char kTiming[] = "LEGD_TIMING";          ///< legd_msgs::loop_timing_t
inline constexpr char kEvent[] = "LEGD_EVENT";            ///< legd_msgs::event_t
inline constexpr char kRobotInfo[] = "LEGD_ROBOT_INFO";   ///< legd_msgs::robot_info_t
inline constexpr char kParamList[] = "LEGD_PARAM_LIST";   ///< legd_msgs::param_list_t
inline constexpr char kParamGet[] = "LEGD_PARAM_GET";     ///< legd_msgs::param_get_t
inline constexpr char kParamSet[] = "LEGD_PARAM_SET";     ///< legd_msgs::param_set_t
inline constexpr char kParamAck[] = "LEGD_PARAM_ACK";     ///< legd_msgs::param_ack_t
inline constexpr char kMode[] = "LEGD_MODE";              ///< legd_msgs::mode_command_t
inline constexpr char kCanHealth[] = "LEGD_CAN_HEALTH";   ///< legd_msgs::can_health_t

/// Every channel above, e.g. for a logger's channel filter or a tool's listing.
inline constexpr std::array<std::string_view, 12> kAll = {
    kState, kCommand, kStatus, kTiming, kEvent, kRobotInfo,
    kParamList, kParamGet, kParamSet, kParamAck, kMode, kCanHealth};

/// Regular expression matching every legd channel (LCM subscriptions take regexes).
inline constexpr char kAllRegex[] = "LEGD_.*";
}  // namespace channel

}  // namespace legd::msgs
