#pragma once
// Filled-in samples of every legd_msgs type and field-by-field comparisons, shared by
// the host-side codec test and the udpm round-trip test.
//
// Every sample field gets a distinct non-zero value (from a running counter), so a field
// that an encode/decode/transport path drops or mixes up fails a comparison with a
// value-initialised (all-zero) receiver.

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

#include <legd/lcm/defaults.hpp>

#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

namespace legd::testing {

/// Samples. `n` is the count behind the variable-length arrays (joints, entries).
legd_msgs::robot_state_t sample_robot_state(int n = 12);
legd_msgs::robot_info_t sample_robot_info(int n = 12);
legd_msgs::joint_command_t sample_joint_command(int n = 12);
legd_msgs::controller_status_t sample_controller_status(int n = 7);
legd_msgs::loop_timing_t sample_loop_timing();
legd_msgs::event_t sample_event();
legd_msgs::param_desc_t sample_param_desc(int index = 0);
legd_msgs::param_list_t sample_param_list(int n = 5);
legd_msgs::param_get_t sample_param_get();
legd_msgs::param_set_t sample_param_set();
legd_msgs::param_ack_t sample_param_ack();
legd_msgs::mode_command_t sample_mode_command();
legd_msgs::can_health_t sample_can_health(int n = 4);

/// Field-by-field gtest expectations (exact: LCM moves bits, so no tolerance).
void expect_same(const legd_msgs::robot_state_t& expected, const legd_msgs::robot_state_t& actual);
void expect_same(const legd_msgs::robot_info_t& expected, const legd_msgs::robot_info_t& actual);
void expect_same(const legd_msgs::joint_command_t& expected,
                 const legd_msgs::joint_command_t& actual);
void expect_same(const legd_msgs::controller_status_t& expected,
                 const legd_msgs::controller_status_t& actual);
void expect_same(const legd_msgs::loop_timing_t& expected, const legd_msgs::loop_timing_t& actual);
void expect_same(const legd_msgs::event_t& expected, const legd_msgs::event_t& actual);
void expect_same(const legd_msgs::param_desc_t& expected, const legd_msgs::param_desc_t& actual);
void expect_same(const legd_msgs::param_list_t& expected, const legd_msgs::param_list_t& actual);
void expect_same(const legd_msgs::param_get_t& expected, const legd_msgs::param_get_t& actual);
void expect_same(const legd_msgs::param_set_t& expected, const legd_msgs::param_set_t& actual);
void expect_same(const legd_msgs::param_ack_t& expected, const legd_msgs::param_ack_t& actual);
void expect_same(const legd_msgs::mode_command_t& expected,
                 const legd_msgs::mode_command_t& actual);
void expect_same(const legd_msgs::can_health_t& expected, const legd_msgs::can_health_t& actual);

/// The whole message in LCM's wire format (fingerprint included).
template <class Message>
std::vector<std::uint8_t> encode(const Message& message) {
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(message.getEncodedSize()));
  const int written = message.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  EXPECT_EQ(written, static_cast<int>(bytes.size())) << Message::getTypeName();
  return bytes;
}

/// One entry per type: how to make a sample and where the round-trip test sends it.
template <class Message>
struct MessageTraits;

namespace channel = legd::msgs::channel;

#define LEGD_MESSAGE_TRAITS(type, maker, channel_name)                  \
  template <>                                                           \
  struct MessageTraits<legd_msgs::type> {                               \
    static legd_msgs::type sample() { return maker(); }                 \
    static constexpr const char* kChannel = channel_name;               \
  }

// Channels are legd's own (lcmtypes/include/legd/lcm/defaults.hpp), except param_desc_t,
// which is never published alone: the round trip gives it a test-only channel.
LEGD_MESSAGE_TRAITS(robot_state_t, sample_robot_state, channel::kState);
LEGD_MESSAGE_TRAITS(robot_info_t, sample_robot_info, channel::kRobotInfo);
LEGD_MESSAGE_TRAITS(joint_command_t, sample_joint_command, channel::kCommand);
LEGD_MESSAGE_TRAITS(controller_status_t, sample_controller_status, channel::kStatus);
LEGD_MESSAGE_TRAITS(loop_timing_t, sample_loop_timing, channel::kTiming);
LEGD_MESSAGE_TRAITS(event_t, sample_event, channel::kEvent);
LEGD_MESSAGE_TRAITS(param_desc_t, sample_param_desc, "LEGD_TEST_PARAM_DESC");
LEGD_MESSAGE_TRAITS(param_list_t, sample_param_list, channel::kParamList);
LEGD_MESSAGE_TRAITS(param_get_t, sample_param_get, channel::kParamGet);
LEGD_MESSAGE_TRAITS(param_set_t, sample_param_set, channel::kParamSet);
LEGD_MESSAGE_TRAITS(param_ack_t, sample_param_ack, channel::kParamAck);
LEGD_MESSAGE_TRAITS(mode_command_t, sample_mode_command, channel::kMode);
LEGD_MESSAGE_TRAITS(can_health_t, sample_can_health, channel::kCanHealth);
#undef LEGD_MESSAGE_TRAITS

/// Every type, for TYPED_TEST_SUITE.
using AllMessageTypes =
    ::testing::Types<legd_msgs::robot_state_t, legd_msgs::robot_info_t,
                     legd_msgs::joint_command_t, legd_msgs::controller_status_t,
                     legd_msgs::loop_timing_t, legd_msgs::event_t, legd_msgs::param_desc_t,
                     legd_msgs::param_list_t, legd_msgs::param_get_t, legd_msgs::param_set_t,
                     legd_msgs::param_ack_t, legd_msgs::mode_command_t,
                     legd_msgs::can_health_t>;

/// Names typed tests after the message type instead of 0, 1, 2...
struct MessageTypeName {
  template <class Message>
  static std::string GetName(int /*index*/) {
    return Message::getTypeName();
  }
};

}  // namespace legd::testing
