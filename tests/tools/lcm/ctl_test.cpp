// legd-ctl, the real binary, against the fake daemon over udpm on loopback (inside
// tools/netns-run): the mode_command_t fields it publishes, walk's repetition and final
// zero velocity, --wait-mode reached and timed out, bad input.

#include "daemon_fixture.hpp"

#include <legd/lcm_tools/clock.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <csignal>
#include <string>

namespace {

using namespace legd::lcm_tools::testing;
using legd::lcm_tools::monotonic_us;
using Mode = legd_msgs::mode_command_t;
using ::testing::HasSubstr;

class LegdCtl : public WithFakeDaemon {
 protected:
  static ChildResult ctl(const std::vector<std::string>& args) {
    return run_tool(LEGD_CTL_EXE, args, kBound);
  }
  /// The mode commands received, once `n` have arrived (bounded wait).
  std::vector<Mode> received(std::size_t n) {
    daemon_->wait_for([&] { return daemon_->modes().size() >= n; }, std::chrono::seconds(2));
    return daemon_->modes();
  }
};

TEST_F(LegdCtl, EachCommandSendsItsModeOnce) {
  const std::vector<std::pair<std::string, std::int8_t>> commands = {
      {"damp", Mode::MODE_DAMPING},   {"idle", Mode::MODE_IDLE},
      {"stand", Mode::MODE_STAND_UP}, {"sit", Mode::MODE_SIT_DOWN},
      {"estop", Mode::MODE_ESTOP},    {"clear-estop", Mode::MODE_CLEAR_ESTOP}};
  std::size_t expected = 0;
  for (const auto& [word, mode] : commands) {
    const std::int64_t before = monotonic_us();
    const auto r = ctl({word});
    const std::int64_t after = monotonic_us();
    ASSERT_EQ(r.status, 0) << word << ": " << r.err;
    const auto modes = received(++expected);
    ASSERT_EQ(modes.size(), expected) << word;
    const Mode& m = modes.back();
    EXPECT_EQ(m.requested_mode, mode) << word;
    EXPECT_EQ(m.vx, 0.0);
    EXPECT_EQ(m.vy, 0.0);
    EXPECT_EQ(m.yaw_rate, 0.0);
    EXPECT_GE(m.utime, before);  // CLOCK_MONOTONIC in us, while the tool ran
    EXPECT_LE(m.utime, after);
    EXPECT_GT(m.request_id, 0);
    EXPECT_THAT(r.out, HasSubstr("request_id " + std::to_string(m.request_id)));
  }
  const auto modes = daemon_->modes();
  EXPECT_NE(modes[0].request_id, modes[1].request_id);
}

// The controller's envelope (issue 11 item 2): legd-ctl reads controller/envelope.* from
// the daemon's parameter list and scales a command outside it into it, saying so; the
// daemon applies the same rule (legd/controller/envelope.hpp) and reports it too.
TEST(LegdCtlEnvelope, AWalkOutsideTheEnvelopeIsScaledIntoItAndSaidSo) {
  ASSERT_NO_FATAL_FAILURE(require_loopback_only());
  auto params = FakeDaemon::sample_params();
  const auto read_only = [](const char* name, double v) {
    legd_msgs::param_desc_t p{};
    p.name = name;
    p.unit = "m/s";
    p.description = "envelope";
    p.min_value = 0.0;
    p.max_value = 10.0;
    p.default_value = v;
    p.current_value = v;
    return p;
  };
  params.push_back(read_only("controller/envelope.vx_forward", 0.25));
  params.push_back(read_only("controller/envelope.vx_backward", 0.15));
  params.push_back(read_only("controller/envelope.vy", 0.15));
  params.push_back(read_only("controller/envelope.yaw_rate", 0.6));
  FakeDaemon daemon(params);
  const auto r = run_tool(LEGD_CTL_EXE, {"walk", "--vx", "0.5", "--duration", "0.2"}, std::chrono::seconds(10));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("outside the controller's envelope (n = 2.00"));
  daemon.wait_for([&] { return daemon.modes().size() >= 5; }, std::chrono::seconds(2));
  const auto modes = daemon.modes();
  ASSERT_GE(modes.size(), 5u);
  EXPECT_DOUBLE_EQ(modes.front().vx, 0.25);
  // Inside it: sent as asked, nothing said.
  const auto inside = run_tool(LEGD_CTL_EXE, {"walk", "--vx", "0.2", "--duration", "0.1"}, std::chrono::seconds(10));
  ASSERT_EQ(inside.status, 0) << inside.err;
  EXPECT_THAT(inside.err, ::testing::Not(HasSubstr("envelope")));
}

TEST_F(LegdCtl, WalkRepeatsTheVelocitiesThenStops) {
  const auto r =
      ctl({"walk", "--vx", "0.3", "--vy", "-0.1", "--yaw-rate=0.2", "--duration", "0.5"});
  ASSERT_EQ(r.status, 0) << r.err;
  // 0.5 s at 20 Hz: commands at 0, 50, ..., 450 ms, then the zero-velocity one.
  EXPECT_THAT(r.out, HasSubstr("walk: 10 velocity commands"));
  const auto modes = received(11);
  ASSERT_EQ(modes.size(), 11U);
  for (std::size_t i = 0; i < modes.size(); ++i) {
    const Mode& m = modes[i];
    EXPECT_EQ(m.requested_mode, Mode::MODE_CONTROL) << i;
    EXPECT_EQ(m.request_id, modes[0].request_id) << i;  // one request, repeated
    if (i > 0) {
      EXPECT_GT(m.utime, modes[i - 1].utime) << i;
    }
    const bool last = i + 1 == modes.size();
    EXPECT_EQ(m.vx, last ? 0.0 : 0.3) << i;
    EXPECT_EQ(m.vy, last ? 0.0 : -0.1) << i;
    EXPECT_EQ(m.yaw_rate, last ? 0.0 : 0.2) << i;
  }
  // Repeated over the duration, not sent in a burst (loose: the machine is shared).
  EXPECT_GE(modes.back().utime - modes.front().utime, 400'000);
}

TEST_F(LegdCtl, CtrlCEndsAWalkWithZeroVelocityAndStatus0) {
  Child c(LEGD_CTL_EXE, {"walk", "--vx", "0.2", "--duration", "60"});
  ASSERT_GE(received(3).size(), 3U) << "walking";
  c.send_signal(SIGINT);
  const ChildResult r = c.finish(std::chrono::seconds(5));
  EXPECT_FALSE(r.timed_out);
  EXPECT_EQ(r.status, 0) << r.err;  // a stop, not "LCM receive failed"
  EXPECT_THAT(r.out, HasSubstr("then zero velocity"));
  EXPECT_EQ(r.err, "");
  daemon_->wait_for([&] { return !daemon_->modes().empty() && daemon_->modes().back().vx == 0.0; },
                    std::chrono::seconds(2));
  const auto modes = daemon_->modes();
  EXPECT_EQ(modes.back().vx, 0.0) << "the last command stops the robot";
  EXPECT_LT(modes.size(), 40U) << "stopped long before the 60 s";
}

TEST_F(LegdCtl, WaitModeReturnsOnceTheDaemonReportsIt) {
  const auto r = ctl({"--wait-mode", "stand_up", "--timeout", "5", "stand"});
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("daemon mode STAND_UP"));
  const auto modes = received(1);
  ASSERT_FALSE(modes.empty());
  // The fake daemon's event quotes the request id; legd-ctl prints it.
  EXPECT_THAT(r.out, HasSubstr("event #1 INFO code 100 daemon/mode: mode STAND_UP (request " +
                               std::to_string(modes[0].request_id) + ")"));
}

TEST_F(LegdCtl, WaitModeTimesOutWithStatus1) {
  daemon_->follow_modes = false;  // stays in DAMPING
  const auto r = ctl({"--wait-mode", "control", "--timeout", "0.5", "stand"});
  EXPECT_FALSE(r.timed_out);
  EXPECT_EQ(r.status, 1);
  EXPECT_THAT(r.err, HasSubstr("daemon mode not CONTROL within 0.5 s (last seen: DAMPING)"));
}

// A request lost on the way (UDP; or refused as stale by a loaded daemon) goes out again
// while legd-ctl waits: same request_id, a fresh utime, and the mode is reached.
TEST_F(LegdCtl, WaitModeSendsAgainWhatWasLost) {
  daemon_->lose_modes = 1;
  const auto r = ctl({"--wait-mode", "stand_up", "--timeout", "5", "stand"});
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("daemon mode STAND_UP"));
  EXPECT_THAT(r.out, HasSubstr("STAND_UP sent 2 times"));
  const auto modes = daemon_->modes();
  ASSERT_EQ(modes.size(), 2U);
  EXPECT_EQ(modes[0].request_id, modes[1].request_id);
  EXPECT_GT(modes[1].utime, modes[0].utime);
}

TEST_F(LegdCtl, BadInputIsAUsageErrorAndSendsNothing) {
  expect_usage_errors(
      LEGD_CTL_EXE,
      {
          {{"fly"}, "unknown command 'fly'"},
          {{}, "no command given"},
          {{"walk", "--vx", "fast", "--duration", "1"}, "--vx: 'fast' is not a number"},
          {{"walk", "--vx", "nan", "--duration", "1"}, "--vx: 'nan' is not a finite number"},
          {{"walk", "--vx", "0.2"}, "--duration is required"},
          {{"walk", "--duration", "0"}, "--duration: '0' must be > 0"},
          {{"stand", "--vx", "0.2"}, "not expected: 0.2 --vx"},
          {{"--wait-mode", "flying", "stand"}, "--wait-mode: unknown daemon mode 'flying'"},
          {{"--timeout", "2", "stand"}, "--timeout requires --wait-mode"},
          {{"stand", "now"}, "not expected: now"},
      });
  EXPECT_TRUE(daemon_->modes().empty());
}

}  // namespace
