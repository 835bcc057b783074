// update through the loader is real-time safe: zero heap allocations over many ticks
// (with parameter changes at tick boundaries and re-activation), and the counter does
// see the plugin's allocations (configure), so the zero is not vacuous.
#include <gtest/gtest.h>

#include <cmath>

#include "legd/testing/alloc_counter.hpp"
#include "test_util.hpp"

namespace {

using namespace legd::controller;
using namespace legd::controller::test;
using legd::testing::AllocationCounter;

TEST(Realtime, CounterSeesAllocationsInsideThePlugin) {
  ControllerInstance c(ControllerPlugin::load(kJointPd));
  AllocationCounter counter;
  c.configure(kJointPdYaml, anymal_info());  // yaml-cpp inside the plugin allocates
  EXPECT_GT(counter.allocations(), 10u);
}

TEST(Realtime, ThousandsOfTicksWithoutAllocation) {
  auto c = configured_joint_pd();
  const std::uint32_t kp = *c->find_param("kp");
  const std::uint32_t kd = *c->find_param("kd");
  legd_robot_state s = standing_state(kStance, 0);
  legd_controller_output out;
  double checksum = 0.0;
  std::size_t failures = 0;
  {
    AllocationCounter counter;
    failures += c->activate(s) != LEGD_STATUS_OK;
    for (std::uint64_t tick = 1; tick <= 20000; ++tick) {
      s.tick = tick;
      for (std::size_t i = 0; i < kJoints; ++i) {
        s.q[i] = kStance[i] + 0.05 * std::sin(0.001 * static_cast<double>(tick * (i + 1)));
        s.dq[i] = 0.1 * std::cos(0.002 * static_cast<double>(tick));
      }
      if (tick % 1000 == 0) {  // parameter changes at a tick boundary
        failures +=
            c->set_param(kp, 60.0 + static_cast<double>(tick % 7000) / 100.0) != LEGD_STATUS_OK;
        failures +=
            c->set_param(kd, 1.0 + static_cast<double>(tick % 3000) / 1000.0) != LEGD_STATUS_OK;
        double v = 0.0;
        failures += c->get_param(kp, v) != LEGD_STATUS_OK;
      }
      if (tick == 10000) {  // re-activation on the RT thread
        failures += c->deactivate() != LEGD_STATUS_OK;
        failures += c->activate(s) != LEGD_STATUS_OK;
      }
      failures += c->update(s, out) != LEGD_STATUS_OK;
      checksum += out.tau[tick % kJoints];
    }
    EXPECT_EQ(counter.allocations(), 0u);
    EXPECT_EQ(counter.deallocations(), 0u);
  }
  EXPECT_EQ(failures, 0u);
  EXPECT_TRUE(std::isfinite(checksum));
  EXPECT_NE(checksum, 0.0);  // the updates did compute torques
}

TEST(Realtime, RefusedCallsDoNotAllocateEither) {
  auto c = configured_joint_pd();
  legd_robot_state s = standing_state(kStance);
  legd_controller_output out;
  AllocationCounter counter;
  EXPECT_EQ(c->update(s, out), LEGD_STATUS_BAD_STATE);
  EXPECT_EQ(c->set_param(0u, 1e9), LEGD_STATUS_OUT_OF_RANGE);
  s.joint_count = 3;
  EXPECT_EQ(c->activate(s), LEGD_STATUS_INVALID_ARGUMENT);
  EXPECT_EQ(counter.allocations(), 0u);
}

}  // namespace
