// OutputValidator: each check fails alone (NaN, inf, over-limit, over-rate, wrong count,
// mode, gains), a failing output is rejected as a whole, a valid one passes unchanged.
#include "legd/daemon/validator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "legd/config/config.hpp"
#include "legd/testing/alloc_counter.hpp"
#include "legd/testing/paths.hpp"

namespace legd::daemon {
namespace {

constexpr std::uint32_t kJoints = 12;
constexpr double kTorque = 40.0;
constexpr double kRate = 10.0;  // Nm per tick

ValidatorLimits limits() {
  ValidatorLimits l;
  l.joint_count = kJoints;
  for (std::uint32_t i = 0; i < kJoints; ++i) {
    l.torque_limit[i] = kTorque;
    l.rate_limit[i] = kRate;
  }
  return l;
}

// A plausible output: torque mode, small torques, what the loader preset elsewhere.
legd_controller_output good_output() {
  legd_controller_output out{};
  out.joint_count = kJoints;
  for (std::uint32_t i = 0; i < kJoints; ++i) {
    out.tau[i] = 0.5 * static_cast<double>(i) - 2.0;
    out.joint_mode[i] = LEGD_JOINT_MODE_TORQUE;
  }
  out.status.qp_status = LEGD_QP_OPTIMAL;
  return out;
}

TEST(OutputValidator, AValidOutputPassesUnchangedAndBecomesThePreviousTorque) {
  OutputValidator v(limits());
  const legd_controller_output out = good_output();
  legd_controller_output copy;
  std::memcpy(&copy, &out, sizeof out);
  const ValidationResult r = v.validate(out);
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.code(), 0);
  EXPECT_EQ(std::memcmp(&copy, &out, sizeof out), 0);
  for (std::uint32_t i = 0; i < kJoints; ++i) EXPECT_EQ(v.tau_prev()[i], out.tau[i]);
  EXPECT_EQ(v.rejected(), 0u);
}

void expect_rejected(OutputValidator& v, const legd_controller_output& out, Check check,
                     std::uint32_t joint) {
  const std::vector<double> before(v.tau_prev().begin(), v.tau_prev().end());
  const std::uint64_t rejected = v.rejected();
  const ValidationResult r = v.validate(out);
  EXPECT_EQ(r.check, check) << check_name(r.check);
  EXPECT_EQ(r.joint, joint);
  EXPECT_EQ(r.code(), static_cast<int>(check) * 256 + static_cast<int>(joint));
  EXPECT_EQ(v.rejected(), rejected + 1);
  // Nothing of a rejected output is taken, not even the joints before the failing one.
  EXPECT_EQ(std::vector<double>(v.tau_prev().begin(), v.tau_prev().end()), before);
}

TEST(OutputValidator, NanIsRejected) {
  OutputValidator v(limits());
  legd_controller_output out = good_output();
  out.tau[5] = std::numeric_limits<double>::quiet_NaN();
  expect_rejected(v, out, Check::kNotFinite, 5);
}

TEST(OutputValidator, InfinityIsRejected) {
  for (const double inf : {INFINITY, -INFINITY}) {
    OutputValidator v(limits());
    legd_controller_output out = good_output();
    out.tau[11] = inf;
    expect_rejected(v, out, Check::kNotFinite, 11);
  }
}

TEST(OutputValidator, ImpedanceFieldsMustBeFiniteWithNonNegativeGains) {
  OutputValidator v(limits());
  legd_controller_output out = good_output();
  out.joint_mode[2] = LEGD_JOINT_MODE_IMPEDANCE;
  out.q_des[2] = 0.3;
  out.kp[2] = 50.0;
  out.kd[2] = 1.0;
  EXPECT_TRUE(v.check(out).ok());
  for (double* field : {&out.q_des[2], &out.dq_des[2], &out.kp[2], &out.kd[2]}) {
    const double saved = *field;
    *field = NAN;
    expect_rejected(v, out, Check::kNotFinite, 2);
    *field = saved;
  }
  out.kp[2] = -1.0;
  expect_rejected(v, out, Check::kNegativeGain, 2);
  out.kp[2] = 50.0;
  out.kd[2] = -0.1;
  expect_rejected(v, out, Check::kNegativeGain, 2);
  // In torque mode the impedance fields are not sent, so they are not judged.
  legd_controller_output torque = good_output();
  torque.kp[3] = NAN;
  EXPECT_TRUE(v.check(torque).ok());
}

TEST(OutputValidator, OverTheTorqueLimitIsRejectedAtTheLimitAndItsRoundingPasses) {
  OutputValidator v(limits());
  std::array<double, kJoints> prev{};
  prev.fill(kTorque - 1.0);
  v.reset(prev);
  legd_controller_output out = good_output();
  for (std::uint32_t i = 0; i < kJoints; ++i) out.tau[i] = kTorque - 1.0;
  out.tau[7] = kTorque;
  EXPECT_TRUE(v.check(out).ok());
  out.tau[7] = kTorque * (1.0 + 0.5e-9);  // a solver's rounding at the limit passes
  EXPECT_TRUE(v.check(out).ok());
  out.tau[7] = kTorque * (1.0 + 2e-9);
  expect_rejected(v, out, Check::kTorqueLimit, 7);
  EXPECT_EQ(v.check(out).limit, kTorque);
  v.reset(std::array<double, kJoints>{});
  legd_controller_output neg = good_output();
  neg.tau[0] = -kTorque - 0.001;
  v.reset(std::vector<double>(kJoints, -kTorque + 1.0));
  expect_rejected(v, neg, Check::kTorqueLimit, 0);
}

TEST(OutputValidator, OverTheRateLimitIsRejectedUntilResetToTheMeasuredTorque) {
  OutputValidator v(limits());
  legd_controller_output out = good_output();
  for (std::uint32_t i = 0; i < kJoints; ++i) out.tau[i] = 0.0;
  out.tau[9] = kRate + 0.01;  // tau_prev is 0
  expect_rejected(v, out, Check::kRateLimit, 9);
  EXPECT_NEAR(v.check(out).value, kRate + 0.01, 1e-12);
  out.tau[9] = kRate;  // exactly the limit passes
  EXPECT_TRUE(v.validate(out).ok());
  out.tau[9] = 2 * kRate + 0.01;  // relative to the last passed output (kRate)
  expect_rejected(v, out, Check::kRateLimit, 9);
  out.tau[9] = 2 * kRate;
  EXPECT_TRUE(v.validate(out).ok());
  // Entering CONTROL: the rate limit is relative to what the joints apply (measured).
  std::array<double, kJoints> measured{};
  measured[9] = 35.0;
  v.reset(measured);
  out.tau[9] = 30.0;
  out.tau[0] = 0.0;
  EXPECT_TRUE(v.check(out).ok());
  // Non-finite measurements reset to 0.
  measured[9] = NAN;
  v.reset(measured);
  EXPECT_EQ(v.tau_prev()[9], 0.0);
}

TEST(OutputValidator, WithMeasuredStateTheRateLimitAppliesToTheTorqueAnImpedanceJointWillApply) {
  OutputValidator v(limits());
  std::array<double, kJoints> measured{}, q{}, dq{};
  measured[2] = -18.0;  // the knee carries the robot
  v.reset(measured);
  legd_controller_output out = good_output();
  for (std::uint32_t i = 0; i < kJoints; ++i) {
    out.tau[i] = 0.0;
    out.joint_mode[i] = LEGD_JOINT_MODE_IMPEDANCE;
    out.q_des[i] = q[i];
    out.kp[i] = 200.0;
    out.kd[i] = 5.0;
  }
  // Holding with zero feed-forward, but q_des 0.09 rad below the knee: applies -18 Nm.
  out.q_des[2] = q[2] - 0.09;
  EXPECT_FALSE(v.check(out).ok()) << "without q, dq: feed-forward 0 vs -18 Nm";
  ASSERT_TRUE(v.validate(out, q, dq).ok());
  EXPECT_NEAR(v.tau_prev()[2], -18.0, 1e-12);
  // A jump of the set point by 0.06 rad is 12 Nm in one tick: over the 10 Nm rate limit.
  out.q_des[2] = q[2] + 0.06 - 0.09;
  const ValidationResult r = v.check(out, q, dq);
  EXPECT_EQ(r.check, Check::kRateLimit);
  EXPECT_EQ(r.joint, 2u);
  EXPECT_NEAR(r.value, 12.0, 1e-9);
  // A torque-mode joint is unaffected by q, dq.
  out.q_des[2] = q[2] - 0.09;
  out.joint_mode[5] = LEGD_JOINT_MODE_TORQUE;
  out.tau[5] = kRate + 0.5;
  EXPECT_EQ(v.check(out, q, dq).joint, 5u);
}

TEST(OutputValidator, AWrongJointCountIsRejected) {
  for (const std::uint32_t n : {0u, 11u, 13u, 16u, 1000u}) {
    OutputValidator v(limits());
    legd_controller_output out = good_output();
    out.joint_count = n;
    const ValidationResult r = v.validate(out);
    EXPECT_EQ(r.check, Check::kJointCount) << n;
    EXPECT_EQ(r.joint, n > 255 ? 255u : n);
    EXPECT_EQ(r.value, static_cast<double>(n));
  }
}

TEST(OutputValidator, AnUnknownJointModeIsRejected) {
  OutputValidator v(limits());
  legd_controller_output out = good_output();
  out.joint_mode[4] = 7;
  expect_rejected(v, out, Check::kUnknownMode, 4);
}

TEST(OutputValidator, TheFirstFailingJointIsReported) {
  OutputValidator v(limits());
  legd_controller_output out = good_output();
  out.tau[3] = NAN;
  out.tau[8] = 1000.0;
  expect_rejected(v, out, Check::kNotFinite, 3);
}

TEST(OutputValidator, LimitsFromTheDefaultConfig) {
  const config::Config cfg = config::load_config(legd::testing::source_path("config/legd.yaml"));
  const ValidatorLimits l = make_validator_limits(cfg);
  ASSERT_EQ(l.joint_count, 12u);
  for (std::uint32_t i = 0; i < l.joint_count; ++i) {
    EXPECT_DOUBLE_EQ(l.torque_limit[i], 40.0);
    EXPECT_DOUBLE_EQ(l.rate_limit[i], 30.0);  // 12000 Nm/s at 400 Hz
  }
}

TEST(OutputValidator, RejectsBadLimits) {
  ValidatorLimits l = limits();
  l.joint_count = 0;
  EXPECT_THROW(OutputValidator{l}, std::invalid_argument);
  l = limits();
  l.torque_limit[3] = 0.0;
  EXPECT_THROW(OutputValidator{l}, std::invalid_argument);
  l = limits();
  l.rate_limit[3] = NAN;
  EXPECT_THROW(OutputValidator{l}, std::invalid_argument);
}

TEST(OutputValidator, ValidationDoesNotAllocate) {
  OutputValidator v(limits());
  legd_controller_output good = good_output();
  legd_controller_output bad = good_output();
  bad.tau[1] = NAN;
  testing::AllocationCounter counter;
  std::uint64_t ok = 0;
  for (int k = 0; k < 10'000; ++k) {
    ok += v.validate(k % 2 ? good : bad).ok() ? 1 : 0;
    v.reset(v.tau_prev());
  }
  EXPECT_EQ(counter.allocations(), 0u);
  EXPECT_EQ(ok, 5'000u);
}

}  // namespace
}  // namespace legd::daemon
