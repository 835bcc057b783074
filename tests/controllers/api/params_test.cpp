// Parameters through the loader: the plugin's table as declared, get/set by name and by
// index, refusals with reasons (range, integer, finite, unknown name), and set values
// taking effect from the next update.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "test_util.hpp"

namespace {

using namespace legd::controller;
using namespace legd::controller::test;
using ::testing::HasSubstr;

TEST(Params, TableAsDeclaredWithConfiguredDefaults) {
  auto c = configured_joint_pd();
  const auto params = c->params();
  ASSERT_EQ(params.size(), 3u);
  EXPECT_EQ(params[0].name, "kp");
  EXPECT_EQ(params[0].unit, "Nm/rad");
  EXPECT_EQ(params[0].min, 0.0);
  EXPECT_EQ(params[0].max, 500.0);
  EXPECT_EQ(params[0].default_value, 80.0);  // data/joint_pd.yaml
  EXPECT_EQ(params[1].name, "kd");
  EXPECT_EQ(params[1].unit, "Nm s/rad");
  EXPECT_EQ(params[1].max, 20.0);
  EXPECT_EQ(params[1].default_value, 2.0);
  EXPECT_EQ(params[2].name, "ramp_ticks");
  EXPECT_EQ(params[2].flags, LEGD_PARAM_INTEGER);
  EXPECT_EQ(params[2].index, 2u);
  EXPECT_EQ(c->find_param("kd"), 1u);
  EXPECT_FALSE(c->find_param("nope").has_value());
}

TEST(Params, GetAndSetByName) {
  auto c = configured_joint_pd();
  ParamResult r = c->get_param("kp");
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_EQ(r.value, 80.0);
  r = c->set_param("kp", 120.5);
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_EQ(c->get_param("kp").value, 120.5);
  EXPECT_TRUE(c->set_param("ramp_ticks", 400.0).ok());
  EXPECT_EQ(c->get_param("ramp_ticks").value, 400.0);
}

TEST(Params, SetTakesEffectFromTheNextUpdate) {
  auto c = configured_joint_pd();
  ASSERT_EQ(c->activate(standing_state(kStance)), LEGD_STATUS_OK);
  legd_robot_state s = standing_state(kStance, 1001);
  s.q[0] = kStance[0] - 0.1;
  s.dq[0] = 0.5;
  legd_controller_output out;
  ASSERT_EQ(c->update(s, out), LEGD_STATUS_OK);
  EXPECT_NEAR(out.tau[0], 80.0 * 0.1 - 2.0 * 0.5, 1e-12);
  // At the tick boundary, as the daemon does: by index.
  ASSERT_EQ(c->set_param(*c->find_param("kp"), 150.0), LEGD_STATUS_OK);
  ASSERT_EQ(c->set_param(*c->find_param("kd"), 4.0), LEGD_STATUS_OK);
  ASSERT_EQ(c->update(s, out), LEGD_STATUS_OK);
  EXPECT_NEAR(out.tau[0], 150.0 * 0.1 - 4.0 * 0.5, 1e-12);
}

TEST(Params, OutOfRangeRefusedWithTheRangeAndNothingChanges) {
  auto c = configured_joint_pd();
  ParamResult r = c->set_param("kp", 5000.0);
  EXPECT_EQ(r.status, LEGD_STATUS_OUT_OF_RANGE);
  EXPECT_EQ(r.reason, "kp: 5000 is out of range [0, 500] Nm/rad");
  r = c->set_param("kd", -0.5);
  EXPECT_EQ(r.status, LEGD_STATUS_OUT_OF_RANGE);
  EXPECT_EQ(r.reason, "kd: -0.5 is out of range [0, 20] Nm s/rad");
  EXPECT_EQ(c->get_param("kp").value, 80.0);
  EXPECT_EQ(c->get_param("kd").value, 2.0);
  // By index too (the real-time path), without a reason string.
  EXPECT_EQ(c->set_param(0u, 501.0), LEGD_STATUS_OUT_OF_RANGE);
  EXPECT_EQ(c->get_param("kp").value, 80.0);
  // Boundaries are accepted.
  EXPECT_TRUE(c->set_param("kp", 500.0).ok());
  EXPECT_TRUE(c->set_param("kp", 0.0).ok());
}

TEST(Params, NonIntegralAndNonFiniteRefused) {
  auto c = configured_joint_pd();
  ParamResult r = c->set_param("ramp_ticks", 2.5);
  EXPECT_EQ(r.status, LEGD_STATUS_OUT_OF_RANGE);
  EXPECT_EQ(r.reason, "ramp_ticks: 2.5 is not an integer");
  r = c->set_param("kp", std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(r.status, LEGD_STATUS_OUT_OF_RANGE);
  EXPECT_EQ(r.reason, "kp: nan is not a finite number");
  EXPECT_EQ(c->set_param(0u, std::numeric_limits<double>::infinity()), LEGD_STATUS_OUT_OF_RANGE);
  EXPECT_EQ(c->get_param("kp").value, 80.0);
}

TEST(Params, UnknownNameListsTheKnownOnes) {
  auto c = configured_joint_pd();
  const ParamResult r = c->set_param("stiffness", 1.0);
  EXPECT_EQ(r.status, LEGD_STATUS_INVALID_ARGUMENT);
  EXPECT_EQ(r.reason, "unknown parameter 'stiffness' (parameters: kp, kd, ramp_ticks)");
  EXPECT_FALSE(c->get_param("stiffness").ok());
  EXPECT_EQ(c->set_param(3u, 1.0), LEGD_STATUS_INVALID_ARGUMENT);
}

TEST(Params, CheckParamValidatesWithoutApplying) {
  auto c = configured_joint_pd();
  ParamResult r = c->check_param("kd", 3.0);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.index, 1u);
  EXPECT_EQ(c->get_param("kd").value, 2.0);  // not applied
  r = c->check_param("kd", 30.0);
  EXPECT_THAT(r.reason, HasSubstr("[0, 20]"));
}

TEST(Params, ThePluginItselfRefusesOutOfRange) {
  // The plugin-side check (plugin.hpp's adapter) holds even when a host skips its own.
  const auto plugin = ControllerPlugin::load(kJointPd);
  const legd_controller_api& api = plugin->api();
  void* self = api.create();
  ASSERT_NE(self, nullptr);
  const legd_robot_info info = anymal_info();
  char error[256] = {};
  ASSERT_EQ(api.configure(self, kJointPdYaml.c_str(), &info, error, sizeof(error)), LEGD_STATUS_OK)
      << error;
  EXPECT_EQ(api.param_set(self, 0, 1e6), LEGD_STATUS_OUT_OF_RANGE);
  EXPECT_EQ(api.param_set(self, 2, 0.5), LEGD_STATUS_OUT_OF_RANGE);
  EXPECT_EQ(api.param_set(self, 7, 1.0), LEGD_STATUS_INVALID_ARGUMENT);
  double v = 0.0;
  EXPECT_EQ(api.param_get(self, 0, &v), LEGD_STATUS_OK);
  EXPECT_EQ(v, 80.0);
  legd_param_desc d;
  EXPECT_EQ(api.param_describe(self, 3, &d), LEGD_STATUS_INVALID_ARGUMENT);
  api.destroy(self);
}

}  // namespace
