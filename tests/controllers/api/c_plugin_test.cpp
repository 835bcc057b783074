// A plugin written in C (plugins/c_damping.c) loads and runs through the same loader:
// the header is valid C, and C's struct layout is the one the host expects.
#include <gtest/gtest.h>

#include <set>

#include "test_util.hpp"

namespace {

using namespace legd::controller;
using namespace legd::controller::test;

TEST(CPlugin, LoadsConfiguresAndDamps) {
  auto c = make_controller(LEGD_TEST_PLUGIN_C_DAMPING, "", anymal_info());
  EXPECT_EQ(c->plugin().name(), "c_damping");
  ASSERT_EQ(c->params().size(), 1u);
  EXPECT_EQ(c->params()[0].name, "kd");
  EXPECT_EQ(c->params()[0].unit, "Nm s/rad");

  ASSERT_EQ(c->activate(standing_state(kStance)), LEGD_STATUS_OK);
  legd_robot_state s = standing_state(kStance, 1001);
  s.dq[0] = 2.0;
  s.dq[5] = -100.0;  // saturates
  legd_controller_output out;
  ASSERT_EQ(c->update(s, out), LEGD_STATUS_OK);
  EXPECT_DOUBLE_EQ(out.tau[0], -2.0);
  EXPECT_DOUBLE_EQ(out.tau[5], kTorqueLimit);
  EXPECT_DOUBLE_EQ(out.tau[1], 0.0);

  ASSERT_TRUE(c->set_param("kd", 3.0).ok());
  ASSERT_EQ(c->update(s, out), LEGD_STATUS_OK);
  EXPECT_DOUBLE_EQ(out.tau[0], -6.0);
  EXPECT_EQ(c->set_param("kd", 11.0).reason, "kd: 11 is out of range [0, 10] Nm s/rad");
}

}  // namespace
