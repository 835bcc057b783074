// The lifecycle through the loader with the joint_pd plugin: the right order works and
// gives the expected torques; every out-of-order call is refused (an exception at
// configure time, a status code at run time).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "test_util.hpp"

namespace {

using namespace legd::controller;
using namespace legd::controller::test;
using ::testing::HasSubstr;

// Away from the stance by a different amount per joint, moving; joint 11 far enough
// that its torque saturates at the limit.
legd_robot_state perturbed_state(std::uint64_t tick) {
  legd_robot_state s = standing_state(kStance, tick);
  for (std::size_t i = 0; i < kJoints; ++i) {
    s.q[i] += 0.01 * static_cast<double>(i + 1) * (i % 2 == 0 ? 1.0 : -1.0);
    s.dq[i] = 0.1 * (static_cast<double>(i) - 6.0);
  }
  s.q[11] = kStance[11] + 1.0;
  return s;
}

double expected_torque(const legd_robot_state& s, std::size_t i, double kp = 80.0,
                       double kd = 2.0) {
  const double tau = kp * (kStance[i] - s.q[i]) - kd * s.dq[i];
  return std::clamp(tau, -kTorqueLimit, kTorqueLimit);
}

TEST(Lifecycle, FullCycleGivesPdTorques) {
  auto c = configured_joint_pd();
  EXPECT_EQ(c->state(), Lifecycle::kConfigured);
  ASSERT_EQ(c->activate(standing_state(kStance, 100)), LEGD_STATUS_OK);
  EXPECT_EQ(c->state(), Lifecycle::kActive);

  const legd_robot_state s = perturbed_state(101);
  legd_controller_output out;
  ASSERT_EQ(c->update(s, out), LEGD_STATUS_OK);
  EXPECT_EQ(out.joint_count, kJoints);
  for (std::size_t i = 0; i < kJoints; ++i) {
    EXPECT_NEAR(out.tau[i], expected_torque(s, i), 1e-12) << "joint " << i;
    EXPECT_EQ(out.joint_mode[i], LEGD_JOINT_MODE_TORQUE);
  }
  EXPECT_DOUBLE_EQ(out.tau[11], -kTorqueLimit);  // saturated
  EXPECT_EQ(out.status.qp_status, LEGD_QP_NOT_RUN);
  EXPECT_EQ(out.status.plugin_status, 0);
  for (int f = 0; f < LEGD_NUM_FEET; ++f) EXPECT_EQ(out.status.contact[f], 1);

  EXPECT_EQ(c->deactivate(), LEGD_STATUS_OK);
  EXPECT_EQ(c->state(), Lifecycle::kConfigured);
  // Can be activated again.
  EXPECT_EQ(c->activate(standing_state(kStance, 500)), LEGD_STATUS_OK);
  EXPECT_EQ(c->update(s, out), LEGD_STATUS_OK);
  EXPECT_NEAR(out.tau[0], expected_torque(s, 0), 1e-12);
}

TEST(Lifecycle, HostMeasuresTheUpdateTime) {
  auto c = configured_joint_pd();
  ASSERT_EQ(c->activate(standing_state(kStance)), LEGD_STATUS_OK);
  legd_controller_output out;
  double total_us = 0.0;
  for (std::uint64_t tick = 1001; tick <= 1100; ++tick) {
    ASSERT_EQ(c->update(perturbed_state(tick), out), LEGD_STATUS_OK);
    EXPECT_GE(out.status.host_update_time_us, 0.0);
    EXPECT_LT(out.status.host_update_time_us, 1e6);
    total_us += out.status.host_update_time_us;
  }
  EXPECT_GT(total_us, 0.0);
}

TEST(Lifecycle, InstancesOfOnePluginAreIndependent) {
  // As when the daemon configures a replacement while the old instance still runs.
  TempYaml soft(
      "kp: 10\nkd: 0\nposture: [0.0, 0.4, -0.8, 0.0, 0.4, -0.8, "
      "0.0, -0.4, 0.8, 0.0, -0.4, 0.8]\n");
  auto a = configured_joint_pd();
  auto b = configured_joint_pd(soft.path());
  ASSERT_EQ(a->activate(standing_state(kStance)), LEGD_STATUS_OK);
  ASSERT_EQ(b->activate(standing_state(kStance)), LEGD_STATUS_OK);
  legd_robot_state s = standing_state(kStance, 1001);
  s.q[3] = kStance[3] - 0.2;
  legd_controller_output out_a, out_b;
  ASSERT_EQ(a->update(s, out_a), LEGD_STATUS_OK);
  ASSERT_EQ(b->update(s, out_b), LEGD_STATUS_OK);
  EXPECT_NEAR(out_a.tau[3], 80.0 * 0.2, 1e-12);
  EXPECT_NEAR(out_b.tau[3], 10.0 * 0.2, 1e-12);
  ASSERT_TRUE(b->set_param("kp", 20.0).ok());
  ASSERT_EQ(a->update(s, out_a), LEGD_STATUS_OK);
  EXPECT_NEAR(out_a.tau[3], 80.0 * 0.2, 1e-12);  // a unchanged
}

TEST(Lifecycle, AtThePostureTheTorqueIsZero) {
  auto c = configured_joint_pd();
  ASSERT_EQ(c->activate(standing_state(kStance)), LEGD_STATUS_OK);
  legd_controller_output out;
  ASSERT_EQ(c->update(standing_state(kStance, 1001), out), LEGD_STATUS_OK);
  for (std::size_t i = 0; i < kJoints; ++i) EXPECT_EQ(out.tau[i], 0.0);
}

TEST(Lifecycle, RampIsTimedByTheTickCounter) {
  TempYaml yaml(
      "kp: 100\nkd: 0\nramp_ticks: 400\nposture: [0.0, 0.4, -0.8, 0.0, 0.4, -0.8, "
      "0.0, -0.4, 0.8, 0.0, -0.4, 0.8]\n");
  auto c = configured_joint_pd(yaml.path());
  const std::array<double, kJoints> zero{};
  ASSERT_EQ(c->activate(standing_state(zero, 1000)), LEGD_STATUS_OK);
  legd_controller_output out;
  // Halfway (tick 1200): the target is half the posture; the robot still at zero.
  ASSERT_EQ(c->update(standing_state(zero, 1200), out), LEGD_STATUS_OK);
  EXPECT_NEAR(out.tau[1], 100.0 * 0.5 * 0.4, 1e-12);
  EXPECT_EQ(out.status.plugin_status, 1);  // ramping
  // Done (tick 1400 and after): the whole posture.
  ASSERT_EQ(c->update(standing_state(zero, 1400), out), LEGD_STATUS_OK);
  EXPECT_NEAR(out.tau[1], kTorqueLimit, 1e-12);  // 100 * 0.4 = 40: at the limit
  EXPECT_NEAR(out.tau[2], -kTorqueLimit, 1e-12);
  EXPECT_EQ(out.status.plugin_status, 0);
}

TEST(Lifecycle, ImpedanceOutputSetsModeAndSetPoints) {
  TempYaml yaml(
      "kp: 60\nkd: 1.5\noutput: impedance\nposture: [0.0, 0.4, -0.8, 0.0, 0.4, -0.8, "
      "0.0, -0.4, 0.8, 0.0, -0.4, 0.8]\n");
  auto c = configured_joint_pd(yaml.path());
  ASSERT_EQ(c->activate(standing_state(kStance)), LEGD_STATUS_OK);
  legd_controller_output out;
  ASSERT_EQ(c->update(perturbed_state(1001), out), LEGD_STATUS_OK);
  for (std::size_t i = 0; i < kJoints; ++i) {
    EXPECT_EQ(out.joint_mode[i], LEGD_JOINT_MODE_IMPEDANCE);
    EXPECT_DOUBLE_EQ(out.q_des[i], kStance[i]);
    EXPECT_DOUBLE_EQ(out.kp[i], 60.0);
    EXPECT_DOUBLE_EQ(out.kd[i], 1.5);
    EXPECT_EQ(out.tau[i], 0.0);
  }
}

TEST(Lifecycle, UpdateBeforeActivateIsRefusedWithZeroOutput) {
  auto c = configured_joint_pd();
  legd_controller_output out;
  std::memset(&out, 0x5a, sizeof(out));  // garbage the host must overwrite
  EXPECT_EQ(c->update(perturbed_state(5), out), LEGD_STATUS_BAD_STATE);
  EXPECT_EQ(out.joint_count, kJoints);
  for (std::size_t i = 0; i < kJoints; ++i) {
    EXPECT_EQ(out.tau[i], 0.0);
    EXPECT_EQ(out.joint_mode[i], LEGD_JOINT_MODE_TORQUE);
  }
  // And after deactivate, too.
  ASSERT_EQ(c->activate(standing_state(kStance)), LEGD_STATUS_OK);
  ASSERT_EQ(c->deactivate(), LEGD_STATUS_OK);
  EXPECT_EQ(c->update(perturbed_state(6), out), LEGD_STATUS_BAD_STATE);
  EXPECT_EQ(out.tau[0], 0.0);
}

TEST(Lifecycle, UnconfiguredInstanceRefusesEverythingButConfigure) {
  ControllerInstance c(ControllerPlugin::load(kJointPd));
  EXPECT_EQ(c.state(), Lifecycle::kCreated);
  legd_controller_output out;
  EXPECT_EQ(c.activate(standing_state(kStance)), LEGD_STATUS_BAD_STATE);
  EXPECT_EQ(c.update(standing_state(kStance), out), LEGD_STATUS_BAD_STATE);
  EXPECT_EQ(c.deactivate(), LEGD_STATUS_BAD_STATE);
  EXPECT_EQ(c.set_param(0u, 1.0), LEGD_STATUS_BAD_STATE);
  double v = 0.0;
  EXPECT_EQ(c.get_param(0u, v), LEGD_STATUS_BAD_STATE);
  EXPECT_TRUE(c.params().empty());
}

TEST(Lifecycle, ActivateTwiceAndDeactivateTwiceAreRefused) {
  auto c = configured_joint_pd();
  ASSERT_EQ(c->activate(standing_state(kStance)), LEGD_STATUS_OK);
  EXPECT_EQ(c->activate(standing_state(kStance)), LEGD_STATUS_BAD_STATE);
  EXPECT_EQ(c->state(), Lifecycle::kActive);
  ASSERT_EQ(c->deactivate(), LEGD_STATUS_OK);
  EXPECT_EQ(c->deactivate(), LEGD_STATUS_BAD_STATE);
}

TEST(Lifecycle, ConfigureTwiceThrowsNamingTheState) {
  auto c = configured_joint_pd();
  const std::string e = plugin_error([&] { c->configure(kJointPdYaml, anymal_info()); });
  EXPECT_THAT(e, HasSubstr("controller 'joint_pd'"));
  EXPECT_THAT(e, HasSubstr("configure called while configured"));
  EXPECT_EQ(c->state(), Lifecycle::kConfigured);  // unharmed
  ASSERT_EQ(c->activate(standing_state(kStance)), LEGD_STATUS_OK);
  EXPECT_THAT(plugin_error([&] { c->configure(kJointPdYaml, anymal_info()); }),
              HasSubstr("configure called while active"));
}

TEST(Lifecycle, FailedConfigureLeavesOnlyDestruction) {
  ControllerInstance c(ControllerPlugin::load(kJointPd));
  TempYaml bad("kd: 1\n");
  (void)plugin_error([&] { c.configure(bad.path(), anymal_info()); });
  EXPECT_EQ(c.state(), Lifecycle::kFailed);
  EXPECT_THAT(plugin_error([&] { c.configure(kJointPdYaml, anymal_info()); }),
              HasSubstr("configure called while failed"));
  EXPECT_EQ(c.activate(standing_state(kStance)), LEGD_STATUS_BAD_STATE);
}

TEST(Lifecycle, JointCountMismatchIsRefused) {
  auto c = configured_joint_pd();
  legd_robot_state s = standing_state(kStance);
  s.joint_count = 11;
  EXPECT_EQ(c->activate(s), LEGD_STATUS_INVALID_ARGUMENT);
  ASSERT_EQ(c->activate(standing_state(kStance)), LEGD_STATUS_OK);
  legd_controller_output out;
  EXPECT_EQ(c->update(s, out), LEGD_STATUS_INVALID_ARGUMENT);
  EXPECT_EQ(out.tau[0], 0.0);
}

TEST(Lifecycle, InvalidJointIsBadInput) {
  auto c = configured_joint_pd();
  ASSERT_EQ(c->activate(standing_state(kStance)), LEGD_STATUS_OK);
  legd_robot_state s = perturbed_state(1001);
  s.joint_valid[4] = 0;
  legd_controller_output out;
  EXPECT_EQ(c->update(s, out), LEGD_STATUS_BAD_INPUT);
  s.joint_valid[4] = 1;
  s.dq[7] = std::nan("");
  EXPECT_EQ(c->update(s, out), LEGD_STATUS_BAD_INPUT);
}

TEST(Lifecycle, DestroyWhileActiveIsClean) {
  auto c = configured_joint_pd();
  ASSERT_EQ(c->activate(standing_state(kStance)), LEGD_STATUS_OK);
  c.reset();  // deactivate + destroy; would crash or leak under ASan if wrong
  SUCCEED();
}

TEST(Lifecycle, RobotInfoIsChecked) {
  const std::vector<std::string> names(LEGD_MAX_JOINTS + 1, "J");
  const std::vector<double> v(names.size(), 1.0);
  EXPECT_THAT(plugin_error([&] { (void)make_robot_info("u", names, v, v, v, v, 0.0025); }),
              HasSubstr("17 joints"));
  const std::vector<std::string> long_name = {std::string(LEGD_NAME_MAX, 'x')};
  const std::vector<double> one(1, 1.0);
  EXPECT_THAT(
      plugin_error([&] { (void)make_robot_info("u", long_name, one, one, one, one, 0.0025); }),
      HasSubstr("longer than 47 characters"));
  const legd_robot_info info = anymal_info();
  EXPECT_STREQ(info.joint_names[11], "RH_KFE");
  EXPECT_EQ(info.joint_count, kJoints);
}

TEST(Lifecycle, StatusAndStateNames) {
  EXPECT_STREQ(status_name(LEGD_STATUS_BAD_STATE), "BAD_STATE");
  EXPECT_STREQ(status_name(12345), "UNKNOWN");
  EXPECT_STREQ(lifecycle_name(Lifecycle::kActive), "active");
}

}  // namespace
