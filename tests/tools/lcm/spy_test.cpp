// legd-spy, the real binary, listening while the test publishes on the legd channels
// over udpm on loopback (inside tools/netns-run): per-channel counts, bytes, decode
// failures of malformed messages (counted, no crash), latest summaries, --print,
// --count/--once, --channel, bad input.

#include "child.hpp"
#include "encode.hpp"
#include "loopback.hpp"

#include <legd/lcm/defaults.hpp>
#include <legd_msgs/controller_status_t.hpp>
#include <legd_msgs/event_t.hpp>
#include <legd_msgs/loop_timing_t.hpp>
#include <legd_msgs/mode_command_t.hpp>
#include <legd_msgs/param_ack_t.hpp>
#include <legd_msgs/robot_state_t.hpp>

#include <lcm/lcm-cpp.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>
#include <sstream>
#include <thread>

namespace {

using namespace legd::lcm_tools::testing;
namespace ch = legd::msgs::channel;
using ::testing::HasSubstr;
using ::testing::StartsWith;

constexpr auto kBound = std::chrono::seconds(15);

/// One row of legd-spy's final table.
struct Row {
  double rate = 0;
  long long count = 0;
  long long bytes = 0;
  long long failures = 0;
  std::string latest;
};

/// The rows of the last table in legd-spy's output, by channel.
std::map<std::string, Row> last_table(const std::string& out) {
  std::map<std::string, Row> rows;
  const auto header = out.rfind("CHANNEL ");
  if (header == std::string::npos) return rows;
  std::istringstream lines(out.substr(header));
  std::string line;
  std::getline(lines, line);  // the header
  while (std::getline(lines, line)) {
    std::istringstream fields(line);
    std::string channel;
    Row row;
    if (!(fields >> channel >> row.rate >> row.count >> row.bytes >> row.failures)) continue;
    std::getline(fields >> std::ws, row.latest);
    rows[channel] = row;
  }
  return rows;
}

class LegdSpy : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_NO_FATAL_FAILURE(require_loopback_only());
    lcm_ = std::make_unique<lcm::LCM>(legd::msgs::kUrl);
    ASSERT_TRUE(lcm_->good());

    state_.tick = 4000;
    state_.daemon_mode = legd_msgs::mode_command_t::MODE_CONTROL;
    state_.base_valid = 1;
    state_.base_position[2] = 0.52;
    state_.base_linear_velocity[0] = 0.3;
    state_.num_joints = 2;
    state_.q = {0.1, -0.2};
    state_.dq = state_.tau = {0.0, 0.0};
    state_.temperature = {40.0F, 41.0F};
    state_.joint_status = {1, 1};
    state_.joint_reply_age_us = {100, 120};

    timing_.window_ticks = 400;
    timing_.wakeup_latency_p99_us = 380.0F;
    timing_.tick_duration_p99_us = 95.0F;
    timing_.overrun_count = 2;

    event_.sequence = 3;
    event_.severity = legd_msgs::event_t::SEVERITY_ERROR;
    event_.code = 17;
    event_.source = "drivers/can0/LF_KFE";
    event_.text = "drive fault";

    ack_.request_id = 77;
    ack_.name = "controller/base_kp_z";
    ack_.ok = 1;
    ack_.value = 1500;

    status_.qp_status = legd_msgs::controller_status_t::QP_SOLVED;
    status_.qp_iterations = 9;

    // An event whose `source` has length 0: lcm-gen's decode throws on it.
    bad_event_ = encode(event_);
    for (std::size_t i = 0; i < 4; ++i) bad_event_[kEventSourceLengthOffset + i] = 0;
  }

  /// Publishes one round of everything (good and malformed) every 20 ms for `how_long`.
  void publish_for(std::chrono::milliseconds how_long) {
    const auto end = std::chrono::steady_clock::now() + how_long;
    const std::vector<std::uint8_t> junk(40, 0x5a);
    while (std::chrono::steady_clock::now() < end) {
      lcm_->publish(ch::kState, &state_);
      lcm_->publish(ch::kTiming, &timing_);
      lcm_->publish(ch::kEvent, &event_);
      lcm_->publish(ch::kEvent, bad_event_.data(), static_cast<unsigned>(bad_event_.size()));
      lcm_->publish(ch::kParamAck, &ack_);
      lcm_->publish(ch::kStatus, &status_);
      lcm_->publish(ch::kState, junk.data(), static_cast<unsigned>(junk.size()));
      ++published_rounds_;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }

  std::unique_ptr<lcm::LCM> lcm_;
  legd_msgs::robot_state_t state_{};
  legd_msgs::loop_timing_t timing_{};
  legd_msgs::event_t event_{};
  legd_msgs::param_ack_t ack_{};
  legd_msgs::controller_status_t status_{};
  std::vector<std::uint8_t> bad_event_;
  long long published_rounds_ = 0;
};

TEST_F(LegdSpy, CountsEveryChannelAndSurvivesMalformedMessages) {
  Child spy(LEGD_SPY_EXE, {"--duration", "2.5", "--interval", "0.5"});
  publish_for(std::chrono::milliseconds(2000));
  const auto r = spy.finish(kBound);
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  const auto rows = last_table(r.out);
  ASSERT_EQ(rows.size(), 5U) << r.out;

  const Row& timing = rows.at(ch::kTiming);
  EXPECT_GT(timing.count, 0);
  EXPECT_LE(timing.count, published_rounds_);
  EXPECT_EQ(timing.bytes, timing.count * static_cast<long long>(encode(timing_).size()));
  EXPECT_EQ(timing.failures, 0);
  EXPECT_GT(timing.rate, 0.0);
  EXPECT_THAT(timing.latest, HasSubstr("400 ticks jitter p99 380 us"));
  EXPECT_THAT(timing.latest, HasSubstr("tick p99 95 us"));
  EXPECT_THAT(timing.latest, HasSubstr("overruns 2"));

  // Half of each of these was malformed: counted as failures, the good half summarised.
  const Row& event = rows.at(ch::kEvent);
  EXPECT_GT(event.failures, 0);
  EXPECT_LT(event.failures, event.count);
  EXPECT_EQ(event.latest, "#3 ERROR code 17 drivers/can0/LF_KFE: drive fault");
  const Row& state = rows.at(ch::kState);
  EXPECT_GT(state.failures, 0);
  EXPECT_LT(state.failures, state.count);
  EXPECT_EQ(state.latest,
            "mode CONTROL tick 4000 p_WB [0.000 0.000 0.520] m v_WB [0.300 0.000 0.000] m/s");

  EXPECT_EQ(rows.at(ch::kParamAck).latest, "id 77 controller/base_kp_z ok value 1500");
  EXPECT_THAT(rows.at(ch::kStatus).latest, StartsWith("tick 0 qp SOLVED it 9"));
  // Not a terminal: one block per interval before the final table.
  EXPECT_THAT(r.out, HasSubstr("legd-spy  LEGD_.*  t="));
}

TEST_F(LegdSpy, CountStopsAfterExactlyNMessages) {
  Child spy(LEGD_SPY_EXE, {"--count", "5", "--duration", "10"});
  publish_for(std::chrono::milliseconds(1500));
  const auto r = spy.finish(kBound);
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  long long total = 0;
  for (const auto& [channel, row] : last_table(r.out)) total += row.count;
  EXPECT_EQ(total, 5);
}

TEST_F(LegdSpy, PrintDumpsOneChannelFieldByField) {
  Child spy(LEGD_SPY_EXE, {"--print", ch::kState, "--once", "--duration", "10"});
  publish_for(std::chrono::milliseconds(1500));
  const auto r = spy.finish(kBound);
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  const std::string dump =
      "LEGD_STATE robot_state_t\n  utime: 0\n  tick: 4000\n  daemon_mode: 3 (CONTROL)\n  num_joints: 2\n  q: [0.1 -0.2]\n";
  const std::size_t at = r.out.find(dump);
  ASSERT_NE(at, std::string::npos) << r.out;
  // Before it, at most the undecodable message that follows each state in publish_for (the
  // spy may join between the two): said in its line, not dumped.
  EXPECT_TRUE(at == 0 || r.out.substr(0, at) == "LEGD_STATE robot_state_t: does not decode (40 bytes)\n") << r.out;
  EXPECT_THAT(r.out, HasSubstr("\n  base_position: [0 0 0.52]\n"));
  EXPECT_THAT(r.out, HasSubstr("\n  temperature: [40 41]\n"));
  EXPECT_THAT(r.out, HasSubstr("\n  foot_contact_probability: [0 0 0 0]\n"));
}

// --progress: a line per interval from the latest robot_state_t (robot time from its
// tick at 400 Hz, the mode, x, moved since CONTROL began), no table until the end; the
// malformed states published with the good ones change nothing.
TEST_F(LegdSpy, ProgressPrintsALinePerIntervalFromTheStates) {
  Child spy(LEGD_SPY_EXE, {"--progress", "0.4", "--duration", "2.2", "--channel", "LEGD_(STATE|TIMING)"});
  state_.base_position[0] = 0.7;
  publish_for(std::chrono::milliseconds(2000));
  const auto r = spy.finish(kBound);
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  std::istringstream lines(r.out);
  int progress = 0;
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("progress: ", 0) != 0) continue;
    ++progress;
    EXPECT_THAT(line, StartsWith("progress: robot 10.00 s, CONTROL, x 0.700 m, moved 0.000 m")) << line;
  }
  EXPECT_GE(progress, 3) << r.out;
  EXPECT_EQ(r.out.find("legd-spy  LEGD_"), std::string::npos) << "a table block before the end";
  EXPECT_EQ(last_table(r.out).size(), 2U);  // the final table
}

TEST_F(LegdSpy, OnlyTheChosenChannels) {
  Child spy(LEGD_SPY_EXE, {"--channel", "LEGD_TIM.*", "--duration", "1.5"});
  publish_for(std::chrono::milliseconds(1200));
  const auto r = spy.finish(kBound);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto rows = last_table(r.out);
  ASSERT_EQ(rows.size(), 1U) << r.out;
  EXPECT_EQ(rows.begin()->first, ch::kTiming);
}

TEST_F(LegdSpy, NothingHeardIsStatus1) {
  const auto r = run_tool(LEGD_SPY_EXE, {"--once", "--duration", "0.5"}, kBound);
  EXPECT_EQ(r.status, 1);
  EXPECT_THAT(r.out, HasSubstr("(no messages)"));
  EXPECT_THAT(r.err, HasSubstr("0 of 1 messages"));
}

TEST_F(LegdSpy, BadInputIsAUsageError) {
  expect_usage_errors(LEGD_SPY_EXE,
                      {{{"--count", "0"}, "--count: '0' is out of range [1, "},
                       {{"--count", "ten"}, "--count: 'ten' is not a whole number"},
                       {{"--count", "-1"}, "--count: '-1' is not a whole number"},
                       {{"--once", "--count", "3"}, "--once excludes --count"},
                       {{"--duration", "-1"}, "--duration: '-1' must be > 0"},
                       {{"--duration", "nan"}, "--duration: 'nan' is not a finite number"},
                       {{"LEGD_STATE"}, "not expected: LEGD_STATE"},
                       {{"--bogus"}, "not expected: --bogus"}});
  // A channel regex LCM refuses is an error, not a spy that silently hears nothing.
  const auto r = run_tool(LEGD_SPY_EXE, {"--channel", "LEGD_(", "--duration", "5"}, kBound);
  EXPECT_EQ(r.status, 1);  // a failure, not a usage error
  EXPECT_THAT(r.err, HasSubstr("legd-spy: error: cannot subscribe to 'LEGD_('"));
}

}  // namespace
