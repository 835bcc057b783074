// legd::lcm_tools without the network: enumeration names, decoding
// any legd message safely (malformed bytes included) and the summaries and dumps.

#include "encode.hpp"

#include <legd/lcm_tools/messages.hpp>
#include <legd/lcm_tools/names.hpp>
#include <legd/lcm_tools/progress.hpp>
#include <legd/lcm_tools/summary.hpp>

#include <legd/lcm/defaults.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <sstream>
#include <vector>

namespace {

using namespace legd::lcm_tools;
using legd::lcm_tools::testing::encode;
using legd::lcm_tools::testing::kEventSourceLengthOffset;
using ::testing::HasSubstr;

legd_msgs::event_t sample_event() {
  legd_msgs::event_t e{};
  e.utime = 1;
  e.sequence = 7;
  e.severity = legd_msgs::event_t::SEVERITY_WARNING;
  e.code = 42;
  e.source = "drivers/can0/LF_KFE";
  e.text = "over temperature";
  return e;
}

TEST(LcmToolsNames, ModesBothWays) {
  using M = legd_msgs::mode_command_t;
  EXPECT_EQ(mode_name(M::MODE_CONTROL), "CONTROL");
  EXPECT_EQ(mode_name(M::MODE_CLEAR_ESTOP), "CLEAR_ESTOP");
  EXPECT_EQ(mode_name(42), "MODE(42)");
  EXPECT_EQ(parse_mode("control"), M::MODE_CONTROL);
  EXPECT_EQ(parse_mode("MODE_STAND_UP"), M::MODE_STAND_UP);
  EXPECT_EQ(parse_mode("stand"), M::MODE_STAND_UP);
  EXPECT_EQ(parse_mode("Sit_Down"), M::MODE_SIT_DOWN);
  EXPECT_EQ(parse_mode("estop"), M::MODE_ESTOP);
  EXPECT_EQ(parse_mode("running"), std::nullopt);
  EXPECT_EQ(severity_name(legd_msgs::event_t::SEVERITY_FATAL), "FATAL");
  EXPECT_EQ(qp_status_name(legd_msgs::controller_status_t::QP_INFEASIBLE), "INFEASIBLE");
}

TEST(LcmToolsMessages, ChannelAndFingerprintNameTheType) {
  EXPECT_EQ(channel_type(legd::msgs::channel::kState), "robot_state_t");
  EXPECT_EQ(channel_type(legd::msgs::channel::kParamAck), "param_ack_t");
  EXPECT_EQ(channel_type("OTHER"), "");
  const auto bytes = encode(sample_event());
  EXPECT_EQ(fingerprint_type(bytes.data(), bytes.size()), "event_t");
  EXPECT_EQ(fingerprint_type(bytes.data(), 7), "");
}

TEST(LcmToolsMessages, SummaryOfAGoodMessage) {
  const auto bytes = encode(sample_event());
  const auto decoded = summarize_message(legd::msgs::channel::kEvent, bytes.data(), bytes.size());
  EXPECT_TRUE(decoded.ok);
  EXPECT_EQ(decoded.type, "event_t");
  EXPECT_EQ(decoded.summary, "#7 WARNING code 42 drivers/can0/LF_KFE: over temperature");
  // On a channel that is not legd's, the fingerprint decides.
  EXPECT_TRUE(summarize_message("MY_COPY", bytes.data(), bytes.size()).ok);
}

TEST(LcmToolsMessages, MalformedBytesAreRefusedNotThrown) {
  auto bytes = encode(sample_event());
  for (std::size_t i = 0; i < 4; ++i) bytes[kEventSourceLengthOffset + i] = 0;  // decode throws
  const auto decoded = summarize_message(legd::msgs::channel::kEvent, bytes.data(), bytes.size());
  EXPECT_FALSE(decoded.ok);
  EXPECT_THAT(decoded.summary, HasSubstr("does not decode as event_t"));
  std::ostringstream dump;
  EXPECT_FALSE(print_message(dump, legd::msgs::channel::kEvent, bytes.data(), bytes.size()));
  EXPECT_THAT(dump.str(), HasSubstr("does not decode"));

  // An event on the state channel is the wrong type there.
  const auto event = encode(sample_event());
  EXPECT_FALSE(summarize_message(legd::msgs::channel::kState, event.data(), event.size()).ok);
  // Truncated, and bytes no type owns.
  EXPECT_FALSE(summarize_message(legd::msgs::channel::kEvent, event.data(), event.size() - 1).ok);
  const std::vector<std::uint8_t> junk(16, 0xab);
  const auto unknown = summarize_message("ELSEWHERE", junk.data(), junk.size());
  EXPECT_FALSE(unknown.ok);
  EXPECT_THAT(unknown.summary, HasSubstr("unknown type"));
}

TEST(LcmToolsSummary, KeyFieldsOfEachTelemetryType) {
  legd_msgs::robot_state_t state{};
  state.tick = 1200;
  state.daemon_mode = legd_msgs::mode_command_t::MODE_CONTROL;
  state.base_valid = 1;
  state.base_position[2] = 0.52;
  state.base_linear_velocity[0] = 0.3;
  EXPECT_EQ(summary(state),
            "mode CONTROL tick 1200 p_WB [0.000 0.000 0.520] m v_WB [0.300 0.000 0.000] m/s");

  legd_msgs::loop_timing_t timing{};
  timing.window_ticks = 400;
  timing.wakeup_latency_p99_us = 380.0F;
  timing.tick_duration_p99_us = 120.0F;
  timing.overrun_count = 3;
  EXPECT_THAT(summary(timing), HasSubstr("jitter p99 380 us"));
  EXPECT_THAT(summary(timing), HasSubstr("tick p99 120 us"));
  EXPECT_THAT(summary(timing), HasSubstr("overruns 3"));

  legd_msgs::param_ack_t ack{};
  ack.request_id = 9;
  ack.name = "controller/base_kp_z";
  ack.reason = "out of range";
  ack.value = 1200;
  EXPECT_EQ(summary(ack), "id 9 controller/base_kp_z refused: out of range value 1200");

  legd_msgs::controller_status_t status{};
  status.qp_status = legd_msgs::controller_status_t::QP_SOLVED;
  status.qp_iterations = 12;
  status.contact_state[0] = legd_msgs::controller_status_t::CONTACT_STANCE;
  EXPECT_THAT(summary(status), HasSubstr("qp SOLVED it 12"));
  EXPECT_THAT(summary(status), HasSubstr("contacts S---"));  // STANCE, then 3 x SWING
}

// can_health_t (issue 14's bus health): the channel names it, the summary gives each bus's
// controller state and counts and the trouble only where there is some, the dump names
// the states.
TEST(LcmToolsSummary, CanHealthPerBus) {
  EXPECT_EQ(channel_type(legd::msgs::channel::kCanHealth), "can_health_t");
  legd_msgs::can_health_t h{};
  h.num_buses = 2;
  h.bus_name = {"can0", "can1"};
  h.state = {legd_msgs::can_health_t::STATE_ERROR_ACTIVE, legd_msgs::can_health_t::STATE_BUS_OFF};
  h.tx_fail_run = {0, 40};
  for (auto* v : {&h.tx_frames, &h.tx_dropped, &h.tx_no_buffer, &h.tx_would_block, &h.tx_errors, &h.rx_frames,
                  &h.rx_overflow, &h.rx_error_frames, &h.rx_bad_frames, &h.rx_errors, &h.bus_off, &h.error_passive,
                  &h.error_warning, &h.controller_overflow}) {
    *v = {0, 0};
  }
  h.rx_frames = {1200, 3};
  h.tx_frames = {1200, 0};
  h.rx_error_frames = {0, 2};
  h.bus_off = {0, 1};
  EXPECT_EQ(summary(h), "can0 ERROR_ACTIVE rx 1200 tx 1200, can1 BUS_OFF rx 3 tx 0 "
                        "(dropped 0 overflow 0 error frames 2 bus-off 1)");
  const auto bytes = encode(h);
  const auto decoded = summarize_message(legd::msgs::channel::kCanHealth, bytes.data(), bytes.size());
  EXPECT_TRUE(decoded.ok);
  EXPECT_EQ(decoded.summary, summary(h));
  std::ostringstream out;
  print_fields(out, h);
  EXPECT_THAT(out.str(), HasSubstr("state: [0 3] (ERROR_ACTIVE BUS_OFF)\n"));
  EXPECT_THAT(out.str(), HasSubstr("controller_overflow: [0 0]\n"));
}

TEST(LcmToolsSummary, DumpHasEveryField) {
  legd_msgs::joint_command_t command{};
  command.tick = 5;
  command.num_joints = 2;
  command.mode = {legd_msgs::joint_command_t::MODE_TORQUE, legd_msgs::joint_command_t::MODE_OFF};
  command.tau = {1.5, -2.0};
  command.q = {0.1, 0.2};
  command.dq = {0.0, 0.0};
  command.kp = {10.0, 20.0};
  command.kd = {1.0, 2.0};
  std::ostringstream out;
  print_fields(out, command);
  EXPECT_EQ(out.str(),
            "utime: 0\ntick: 5\nnum_joints: 2\nmode: [3 0] (TORQUE OFF)\ntau: [1.5 -2]\n"
            "q: [0.1 0.2]\ndq: [0 0]\nkp: [10 20]\nkd: [1 2]\n");
}

}  // namespace

namespace {

legd_msgs::robot_state_t progress_state(std::int64_t tick, std::int8_t mode, double x, double y) {
  legd_msgs::robot_state_t s{};
  s.tick = tick;
  s.daemon_mode = mode;
  s.base_valid = 1;
  s.base_position[0] = x;
  s.base_position[1] = y;
  return s;
}

TEST(LcmToolsProgress, RobotTimeModeDistanceSinceControlAndTickRate) {
  legd::lcm_tools::ProgressMeter meter;
  EXPECT_EQ(meter.line(0.0), std::nullopt);  // nothing heard yet
  meter.on_state(progress_state(400, 1, 0.10, 0.0));
  EXPECT_EQ(meter.line(10.0), "progress: robot 1.00 s, DAMPING, x 0.100 m, moved 0.000 m");
  meter.on_state(progress_state(1300, 3, 0.20, 0.0));  // CONTROL begins at x 0.2
  meter.on_state(progress_state(1400, 3, 0.50, 0.40));
  // 1000 ticks in 10 s of wall clock (a lock-step run): 100 ticks/s, robot time 3.5 s.
  EXPECT_EQ(meter.line(20.0), "progress: robot 3.50 s, CONTROL, x 0.500 m, moved 0.500 m, 100 ticks/s");
  legd_msgs::loop_timing_t timing{};
  timing.period_target_us = 5000;  // a 200 Hz daemon
  meter.on_timing(timing);
  meter.on_state(progress_state(1600, 4, 0.50, 0.40));
  EXPECT_EQ(meter.line(22.0), "progress: robot 8.00 s, SIT_DOWN, x 0.500 m, moved 0.500 m, 100 ticks/s");
  auto invalid = progress_state(1700, 1, 0.0, 0.0);
  invalid.base_valid = 0;
  meter.on_state(invalid);
  EXPECT_EQ(meter.line(23.0), "progress: robot 8.50 s, DAMPING, x -, 100 ticks/s");
}

}  // namespace
