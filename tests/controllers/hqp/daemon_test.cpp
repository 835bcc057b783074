// The hqp plugin in the daemon: DaemonCore with the simulated robot on in-memory buses
// (tests/daemon/app/sim_harness.hpp), the state estimator in the loop, the daemon's
// validator and torque-rate limit on every command. Stand up, stand, walk three crawl cycles,
// with no event, CONTROL throughout, no allocation in any tick.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "legd/testing/paths.hpp"
#include "sim_harness.hpp"

namespace legd {
namespace {

using daemon::Request;
using daemon::State;

int ticks_of(double s) { return static_cast<int>(std::lround(s / 0.0025)); }

TEST(HqpInTheDaemon, StandsUpStandsAndWalksTheCrawlWithoutAnEventOrAnAllocation) {
  const config::Config cfg = config::load_config(testing::source_path("config/legd.yaml"));
  testing::DaemonSim d(cfg, LEGD_TEST_PLUGIN_HQP, testing::source_path("controllers/hqp/hqp.yaml").string());
  ASSERT_TRUE(d.stand_up());
  std::size_t allocations = 0;
  for (int k = 0; k < ticks_of(1.0); ++k) {
    d.tick(&allocations);
    const auto ev = d.drain();
    ASSERT_TRUE(ev.empty()) << "standing, tick " << k << ": " << daemon::describe(ev.front());
  }
  const Eigen::Vector3d start = d.robot().truth().p_WB;
  const double stand_z = start.z();
  double max_step = 0.0;
  auto prev = d.core().last_record().cmd_tau;
  // Three cycles of 2.8 s at 0.1 m/s: after the stand-up the feet stand wider than the
  // crawl's nominal stance, so the gait steps in place for the first cycle (square-up).
  for (int k = 0; k < ticks_of(8.4); ++k) {
    if (k % 20 == 0) {
      ASSERT_TRUE(d.request(Request::kControl, 0.1, 0.0, 0.0, 100 + k));
    }
    d.tick(&allocations);
    const auto ev = d.drain();
    ASSERT_TRUE(ev.empty()) << "walking, tick " << k << ": " << daemon::describe(ev.front());
    ASSERT_EQ(d.core().safety().state(), State::kControl) << "tick " << k;
    const auto& tau = d.core().last_record().cmd_tau;
    for (std::size_t j = 0; j < 12; ++j) max_step = std::max(max_step, std::abs(tau[j] - prev[j]));
    prev = tau;
  }
  const Eigen::Vector3d moved = d.robot().truth().p_WB - start;
  std::printf("FIGURE hqp_daemon.walk.distance %.4f m\n", moved.head<2>().norm());
  std::printf("FIGURE hqp_daemon.walk.max_torque_step %.3f Nm\n", max_step);
  EXPECT_GT(moved.x(), 0.5) << "two cycles of 2.8 s at 0.1 m/s after the square-up";
  EXPECT_LT(std::abs(moved.y()), 0.1);
  EXPECT_NEAR(d.robot().truth().p_WB.z(), stand_z, 0.03) << "no fall";
  EXPECT_FALSE(d.robot().truth().base_contact);
  EXPECT_EQ(d.core().totals().plugin_failures, 0u);
  EXPECT_EQ(d.core().totals().validation_failures, 0u);
  EXPECT_EQ(allocations, 0u);
}

}  // namespace
}  // namespace legd
