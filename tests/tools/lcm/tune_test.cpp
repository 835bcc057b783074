// legd-tune, the real binary, against the fake daemon over udpm on loopback (inside
// tools/netns-run): list, get, set accepted and refused, no answer, bad input.

#include "daemon_fixture.hpp"

#include <legd/lcm_tools/clock.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace {

using namespace legd::lcm_tools::testing;
using legd::lcm_tools::monotonic_us;
using ::testing::HasSubstr;
using ::testing::MatchesRegex;
using ::testing::Not;

class LegdTune : public WithFakeDaemon {
 protected:
  static ChildResult tune(const std::vector<std::string>& args) {
    return run_tool(LEGD_TUNE_EXE, args, kBound);
  }
};

TEST_F(LegdTune, ListPrintsEveryParameterWithItsRange) {
  const auto r = tune({"list"});
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_THAT(r.out, MatchesRegex("NAME +CURRENT +DEFAULT +MIN +MAX +UNIT +DESCRIPTION\n(.|\n)*"));
  EXPECT_THAT(r.out, MatchesRegex("(.|\n)*controller/base_kp_z +1200 +1200 +0 +5000 +N/m +base "
                                  "height stiffness\n(.|\n)*"));
  EXPECT_THAT(r.out, HasSubstr("controller/friction_mu"));
  EXPECT_THAT(r.out, HasSubstr("daemon/velocity_timeout"));
  const auto gets = daemon_->gets();
  ASSERT_EQ(gets.size(), 1U);
  EXPECT_EQ(gets[0].name, "");  // the whole list
  EXPECT_GT(gets[0].request_id, 0);
}

TEST_F(LegdTune, GetPrintsTheValue) {
  const auto r = tune({"get", "controller/friction_mu"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, "controller/friction_mu = 0.6\n");
}

TEST_F(LegdTune, GetOfAnUnknownNameIsRefusedWithTheReason) {
  const auto r = tune({"get", "controller/nope"});
  EXPECT_EQ(r.status, 1);
  EXPECT_THAT(r.err, HasSubstr("get controller/nope refused: unknown parameter"));
}

TEST_F(LegdTune, SetIsAcceptedAndSentFreshWithANewRequestId) {
  const std::int64_t before = monotonic_us();
  const auto r = tune({"set", "controller/base_kp_z", "1500"});
  const std::int64_t after = monotonic_us();
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_EQ(r.out, "controller/base_kp_z = 1500 (accepted)\n");
  EXPECT_EQ(daemon_->current("controller/base_kp_z"), 1500.0);

  const auto again = tune({"set", "controller/base_kp_z", "-0"});
  EXPECT_EQ(again.status, 0) << again.err;
  const auto sets = daemon_->sets();
  ASSERT_EQ(sets.size(), 2U);
  EXPECT_EQ(sets[0].name, "controller/base_kp_z");
  EXPECT_EQ(sets[0].value, 1500.0);
  // utime is CLOCK_MONOTONIC in microseconds, taken while the tool ran.
  EXPECT_GE(sets[0].utime, before);
  EXPECT_LE(sets[0].utime, after);
  EXPECT_GT(sets[0].request_id, 0);
  EXPECT_NE(sets[0].request_id, sets[1].request_id);
}

TEST_F(LegdTune, SetOutOfRangeIsRefusedAndTheValueInForceShown) {
  const auto r = tune({"set", "controller/base_kp_z", "99999"});
  EXPECT_EQ(r.status, 1);
  EXPECT_THAT(r.err, HasSubstr("refused: out of range [0.000000, 5000.000000]"));
  EXPECT_EQ(r.out, "controller/base_kp_z = 1200 (unchanged)\n");
  EXPECT_EQ(daemon_->current("controller/base_kp_z"), 1200.0);
}

// Refused as stale (it arrived too late, e.g. on a loaded machine): sent again with a
// fresh utime, same request id, and the second copy's answer counts.
TEST_F(LegdTune, AStaleRefusalIsSentAgainFresh) {
  daemon_->stale_sets = 1;
  const auto r = tune({"--timeout", "5", "set", "controller/base_kp_z", "1400"});
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_EQ(r.out, "controller/base_kp_z = 1400 (accepted)\n");
  const auto sets = daemon_->sets();
  ASSERT_EQ(sets.size(), 2U);
  EXPECT_EQ(sets[0].request_id, sets[1].request_id);
  EXPECT_GT(sets[1].utime, sets[0].utime);

  // Always stale: no answer that counts within the timeout, and it says why.
  daemon_->stale_sets = 1000;
  const auto never = tune({"--timeout", "1.5", "set", "controller/base_kp_z", "1300"});
  EXPECT_EQ(never.status, 1);
  EXPECT_THAT(never.err, HasSubstr("refused for arriving late (stale)"));
  EXPECT_EQ(daemon_->current("controller/base_kp_z"), 1400.0);
}

TEST_F(LegdTune, NoAnswerTimesOutWithStatus1) {
  const auto r = tune({"--timeout", "0.5", "set", "silent/never_answered", "1"});
  EXPECT_FALSE(r.timed_out);
  EXPECT_EQ(r.status, 1);  // a failure, not a usage error (docs/cli.md)
  EXPECT_THAT(r.err, HasSubstr("no answer to set silent/never_answered"));
  EXPECT_THAT(r.err, HasSubstr("within 0.5 s"));
  EXPECT_EQ(daemon_->sets().size(), 1U);  // it was sent, just never answered

  daemon_->silent = true;
  const auto list = tune({"--timeout", "0.5", "list"});
  EXPECT_EQ(list.status, 1);
  EXPECT_THAT(list.err, HasSubstr("no param_ack_t"));
}

TEST_F(LegdTune, BadInputIsAUsageErrorAndSendsNothing) {
  expect_usage_errors(
      LEGD_TUNE_EXE,
      {
          {{"set", "controller/base_kp_z", "abc"}, "VALUE: 'abc' is not a number"},
          {{"set", "controller/base_kp_z", "nan"}, "VALUE: 'nan' is not a finite number"},
          {{"set", "controller/base_kp_z"}, "VALUE is required"},
          {{"set", "a", "1", "2"}, "not expected: 2"},
          {{"get"}, "NAME is required"},
          {{"frobnicate"}, "unknown command 'frobnicate' (list, get, set)"},
          {{}, "no command given"},
          {{"--timeout", "soon", "list"}, "--timeout: 'soon' is not a number"},
          {{"--timeout", "-1", "list"}, "--timeout: '-1' must be > 0"},
          {{"--verbose", "list"}, "not expected: --verbose"},
      });
  EXPECT_TRUE(daemon_->sets().empty());
  EXPECT_TRUE(daemon_->gets().empty());
  const auto help = tune({"--help"});
  EXPECT_EQ(help.status, 0);
  EXPECT_THAT(help.out, HasSubstr("Usage: legd-tune"));
  EXPECT_THAT(help.out, Not(HasSubstr("legd-tune: error")));
}

}  // namespace
