// Command and parameter intake: each refusal reason, with its text; accepted requests
// and their hand-off through the ring; decoding from bytes.
#include "legd/daemon/intake.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <vector>

namespace legd::daemon {
namespace {

constexpr std::int64_t kNow = 50'000'000;  // [us]
const IntakeLimits kLimits{};              // 0.5 s age, 10 ms lead, 1.5 / 1.0 m/s, 2 rad/s

ParamTable table() {
  ParamTable t;
  t.add({"daemon/overrun_limit", "ticks", 1, 100, kParamInteger, ParamOwner::kDaemon, 0});
  struct Info {  // the shape of legd::controller::ParamInfo
    std::uint32_t index;
    std::string name, unit;
    double min, max;
    std::uint32_t flags;
  };
  const std::vector<Info> plugin = {{0, "kp", "Nm/rad", 0, 500, 0},
                                    {1, "compensation", "", 0, 1, kParamBoolean},
                                    {2, "mass", "kg", 0, 100, kParamReadOnly}};
  t.add_controller_params(plugin, "controller/");
  return t;
}

legd_msgs::mode_command_t mode(std::int8_t m, double vx = 0.0) {
  legd_msgs::mode_command_t c{};
  c.utime = kNow - 1000;
  c.request_id = 77;
  c.requested_mode = m;
  c.vx = vx;
  return c;
}

legd_msgs::param_set_t set(const std::string& name, double value) {
  legd_msgs::param_set_t s{};
  s.utime = kNow - 1000;
  s.request_id = 12;
  s.name = name;
  s.value = value;
  return s;
}

void expect_refused(const IntakeResult& r, IntakeRefusal why, const std::string& reason) {
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.refusal, why) << intake_refusal_name(r.refusal) << ": " << r.reason;
  EXPECT_EQ(r.reason, reason);
}

TEST(Intake, AValidModeCommandIsAcceptedWithItsFields) {
  legd_msgs::mode_command_t c = mode(legd_msgs::mode_command_t::MODE_CONTROL, 0.5);
  c.vy = -0.2;
  c.yaw_rate = 1.0;
  const IntakeResult r = check_mode_command(c, kNow, kLimits);
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_EQ(r.reason, "");
  EXPECT_EQ(r.request.kind, IntakeKind::kMode);
  EXPECT_EQ(r.request.mode, 3);
  EXPECT_EQ(r.request.request_id, 77);
  EXPECT_EQ(r.request.vx, 0.5);
  EXPECT_EQ(r.request.vy, -0.2);
  EXPECT_EQ(r.request.yaw_rate, 1.0);
}

TEST(Intake, StaleAndFutureRequestsAreRefused) {
  legd_msgs::mode_command_t c = mode(1);
  c.utime = kNow - kLimits.max_age_us;  // exactly the limit: still fresh
  EXPECT_TRUE(check_mode_command(c, kNow, kLimits).ok());
  c.utime = kNow - kLimits.max_age_us - 1;
  expect_refused(check_mode_command(c, kNow, kLimits), IntakeRefusal::kStale,
                 "stale: utime 49499999 is 500001 us old (limit 500000 us)");
  c.utime = kNow + kLimits.max_future_us + 1;
  expect_refused(check_mode_command(c, kNow, kLimits), IntakeRefusal::kFromFuture,
                 "from the future: utime 50010001 is 10001 us ahead of the daemon's clock "
                 "(limit 10000 us)");
  legd_msgs::param_set_t s = set("controller/kp", 1.0);
  s.utime = 0;  // a replayed log
  EXPECT_EQ(check_param_set(s, kNow, kLimits, table()).refusal, IntakeRefusal::kStale);
  legd_msgs::param_get_t g{};
  g.utime = kNow - 10'000'000;
  EXPECT_EQ(check_param_get(g, kNow, kLimits, table()).refusal, IntakeRefusal::kStale);
  // The extremes of a sender's int64 (now - utime overflowed for INT64_MIN; fuzz_lcm_intake).
  c.utime = std::numeric_limits<std::int64_t>::min();
  EXPECT_EQ(check_mode_command(c, kNow, kLimits).refusal, IntakeRefusal::kStale);
  c.utime = std::numeric_limits<std::int64_t>::max();
  EXPECT_EQ(check_mode_command(c, kNow, kLimits).refusal, IntakeRefusal::kFromFuture);
}

TEST(Intake, UnknownModesAreRefused) {
  for (const int m : {-1, 7, 127}) {
    expect_refused(check_mode_command(mode(static_cast<std::int8_t>(m)), kNow, kLimits),
                   IntakeRefusal::kUnknownMode,
                   "unknown requested_mode " + std::to_string(m) + " (known: 0..6)");
  }
}

TEST(Intake, VelocitiesMustBeFiniteAndBounded) {
  expect_refused(check_mode_command(mode(3, NAN), kNow, kLimits), IntakeRefusal::kNotFinite,
                 "vx: nan is not finite");
  expect_refused(check_mode_command(mode(3, 3.0), kNow, kLimits), IntakeRefusal::kOutOfRange,
                 "vx: 3 m/s is out of range [-1.5, 1.5] m/s");
  legd_msgs::mode_command_t c = mode(3);
  c.yaw_rate = -INFINITY;
  EXPECT_EQ(check_mode_command(c, kNow, kLimits).refusal, IntakeRefusal::kNotFinite);
  c.yaw_rate = 0;
  c.vy = 1.01;
  expect_refused(check_mode_command(c, kNow, kLimits), IntakeRefusal::kOutOfRange,
                 "vy: 1.01 m/s is out of range [-1, 1] m/s");
}

TEST(Intake, ParameterSetRefusalsSayWhy) {
  const ParamTable t = table();
  expect_refused(check_param_set(set("controller/nope", 1), kNow, kLimits, t),
                 IntakeRefusal::kUnknownParameter, "unknown parameter 'controller/nope'");
  expect_refused(check_param_set(set("controller/kp", 5000), kNow, kLimits, t),
                 IntakeRefusal::kOutOfRange, "controller/kp: 5000 is out of range [0, 500] Nm/rad");
  expect_refused(check_param_set(set("controller/kp", -0.5), kNow, kLimits, t),
                 IntakeRefusal::kOutOfRange, "controller/kp: -0.5 is out of range [0, 500] Nm/rad");
  expect_refused(check_param_set(set("controller/kp", NAN), kNow, kLimits, t),
                 IntakeRefusal::kNotFinite, "controller/kp: nan is not finite");
  expect_refused(check_param_set(set("controller/mass", 30), kNow, kLimits, t),
                 IntakeRefusal::kReadOnly, "controller/mass: read-only");
  expect_refused(check_param_set(set("daemon/overrun_limit", 2.5), kNow, kLimits, t),
                 IntakeRefusal::kNotIntegral, "daemon/overrun_limit: 2.5 is not an integer");
  expect_refused(check_param_set(set("controller/compensation", 0.5), kNow, kLimits, t),
                 IntakeRefusal::kNotBoolean,
                 "controller/compensation: 0.5 is not a boolean (0 or 1)");
}

TEST(Intake, AValidParameterSetNamesOwnerIndexAndValue) {
  const IntakeResult r = check_param_set(set("controller/kp", 250), kNow, kLimits, table());
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_EQ(r.request.kind, IntakeKind::kParamSet);
  EXPECT_EQ(r.request.owner, ParamOwner::kController);
  EXPECT_EQ(r.request.param_index, 0u);
  EXPECT_EQ(r.request.value, 250.0);
  EXPECT_EQ(r.request.request_id, 12);
  EXPECT_EQ(r.name, "controller/kp");
  const IntakeResult d = check_param_set(set("daemon/overrun_limit", 20), kNow, kLimits, table());
  ASSERT_TRUE(d.ok()) << d.reason;
  EXPECT_EQ(d.request.owner, ParamOwner::kDaemon);
  EXPECT_TRUE(check_param_set(set("controller/compensation", 1), kNow, kLimits, table()).ok());
}

TEST(Intake, ParameterGets) {
  legd_msgs::param_get_t g{};
  g.utime = kNow;
  g.request_id = 3;
  g.name = "";
  IntakeResult r = check_param_get(g, kNow, kLimits, table());
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r.request.all_params);
  g.name = "controller/mass";  // read-only parameters can be read
  r = check_param_get(g, kNow, kLimits, table());
  ASSERT_TRUE(r.ok());
  EXPECT_FALSE(r.request.all_params);
  EXPECT_EQ(r.request.param_index, 2u);
  g.name = "x";
  expect_refused(check_param_get(g, kNow, kLimits, table()), IntakeRefusal::kUnknownParameter,
                 "unknown parameter 'x'");
}

template <class Message>
std::vector<std::uint8_t> bytes(const Message& m) {
  std::vector<std::uint8_t> b(static_cast<std::size_t>(m.getEncodedSize()));
  EXPECT_EQ(m.encode(b.data(), 0, static_cast<int>(b.size())), static_cast<int>(b.size()));
  return b;
}

TEST(Intake, FromBytesWrongTypeAndTruncatedAreMalformed) {
  const auto good = bytes(set("controller/kp", 10));
  EXPECT_TRUE(intake_param_set(good.data(), good.size(), kNow, kLimits, table()).ok());
  IntakeResult r = intake_param_set(good.data(), good.size() - 1, kNow, kLimits, table());
  EXPECT_EQ(r.refusal, IntakeRefusal::kMalformed);
  EXPECT_EQ(r.reason, "malformed: " + std::to_string(good.size() - 1) +
                          " bytes are not a legd_msgs.param_set_t (wrong type, truncated or "
                          "corrupt)");
  legd_msgs::param_get_t g{};
  g.utime = kNow;
  g.name = "controller/kp";
  const auto get_bytes = bytes(g);
  EXPECT_EQ(intake_param_set(get_bytes.data(), get_bytes.size(), kNow, kLimits, table()).refusal,
            IntakeRefusal::kMalformed);  // a param_get_t on the set channel
  EXPECT_TRUE(intake_param_get(get_bytes.data(), get_bytes.size(), kNow, kLimits, table()).ok());
  EXPECT_EQ(intake_mode_command(nullptr, 10, kNow, kLimits).refusal, IntakeRefusal::kMalformed);
  const auto m = bytes(mode(2));
  EXPECT_TRUE(intake_mode_command(m.data(), m.size(), kNow, kLimits).ok());
  EXPECT_EQ(intake_mode_command(get_bytes.data(), get_bytes.size(), kNow, kLimits).refusal,
            IntakeRefusal::kMalformed);
}

TEST(Intake, SubmitHandsOverInOrderAndAFullRingIsARefusal) {
  auto ring = std::make_unique<IntakeRing>();
  for (std::size_t k = 0; k < IntakeRing::capacity(); ++k) {
    IntakeResult r =
        check_param_set(set("controller/kp", static_cast<double>(k)), kNow, kLimits, table());
    ASSERT_TRUE(submit(r, *ring));
  }
  IntakeResult r = check_param_set(set("controller/kp", 1), kNow, kLimits, table());
  EXPECT_FALSE(submit(r, *ring));
  expect_refused(r, IntakeRefusal::kQueueFull,
                 "queue full: 64 requests wait for the real-time thread (1 dropped so far)");
  IntakeResult refused = check_param_set(set("nope", 1), kNow, kLimits, table());
  EXPECT_FALSE(submit(refused, *ring));  // a refused request is never queued
  EXPECT_EQ(ring->dropped(), 1u);
  IntakeRequest q;
  for (std::size_t k = 0; k < IntakeRing::capacity(); ++k) {
    ASSERT_TRUE(ring->try_pop(q));
    EXPECT_EQ(q.value, static_cast<double>(k));
  }
  EXPECT_FALSE(ring->try_pop(q));
}

TEST(Intake, RefusalAcksCarryTheReasonAndTheValueInForce) {
  const IntakeResult r = check_param_set(set("controller/kp", 5000), kNow, kLimits, table());
  const legd_msgs::param_ack_t ack = make_refusal_ack(r, kNow + 5, 120.0);
  EXPECT_EQ(ack.utime, kNow + 5);
  EXPECT_EQ(ack.request_id, 12);
  EXPECT_EQ(ack.request_utime, kNow - 1000);
  EXPECT_EQ(ack.name, "controller/kp");
  EXPECT_FALSE(ack.ok);
  EXPECT_EQ(ack.reason, r.reason);
  EXPECT_EQ(ack.value, 120.0);
  const IntakeResult u = check_param_set(set("zzz", 1), kNow, kLimits, table());
  EXPECT_EQ(make_refusal_ack(u, kNow, 99.0).value, 0.0);  // unknown name: 0
  EXPECT_EQ(intake_event_code(IntakeRefusal::kStale), 402);
}

TEST(Intake, TheTableRefusesDuplicatesEmptyNamesAndBadRanges) {
  ParamTable t = table();
  EXPECT_THROW(t.add({"controller/kp", "", 0, 1, 0, ParamOwner::kController, 9}),
               std::invalid_argument);
  EXPECT_THROW(t.add({"", "", 0, 1, 0, ParamOwner::kDaemon, 9}), std::invalid_argument);
  EXPECT_THROW(t.add({"a", "", 2, 1, 0, ParamOwner::kDaemon, 9}), std::invalid_argument);
  EXPECT_THROW(t.add({"b", "", 0, INFINITY, 0, ParamOwner::kDaemon, 9}), std::invalid_argument);
  EXPECT_EQ(t.all().size(), 4u);
}

}  // namespace
}  // namespace legd::daemon
