// The hqp plugin through the real loader: configure with hqp.yaml, the Table 2 gains as
// parameters, stand and walk without allocating, and configure errors that name the file
// position, the key and the reason.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "legd/controller/loader.hpp"
#include "legd/testing/alloc_counter.hpp"
#include "test_util.hpp"

namespace legd::hqp {
namespace {

using namespace legd::controller;

const char* const kPlugin = LEGD_TEST_PLUGIN_HQP;

legd_robot_info info() {
  const std::vector<std::string> names = {"LF_HAA", "LF_HFE", "LF_KFE", "RF_HAA", "RF_HFE", "RF_KFE",
                                          "LH_HAA", "LH_HFE", "LH_KFE", "RH_HAA", "RH_HFE", "RH_KFE"};
  const std::vector<double> torque(12, 40.0), velocity(12, 15.0), lower(12, -9.42), upper(12, 9.42);
  return make_robot_info(legd::testing::source_path("config/robot/anymal_b.urdf"), names, torque, velocity,
                         lower, upper, 0.0025);
}

std::filesystem::path default_yaml() { return legd::testing::source_path("controllers/hqp/hqp.yaml"); }

legd_robot_state standing() {
  HqpController c(test::anymal(), HqpSettings{});
  const Vec19 q = test::standing_q(c);
  legd_robot_state s;
  std::memset(&s, 0, sizeof(s));
  s.tick = 100;
  s.period = 0.0025;
  s.joint_count = 12;
  for (int i = 0; i < 12; ++i) {
    s.q[i] = q[7 + i];
    s.joint_valid[i] = 1;
  }
  s.base.p_WB[2] = q[2];
  s.base.q_WB[0] = 1.0;
  s.base.valid = 1;
  s.imu.q_WI[0] = 1.0;
  s.imu.valid = 1;
  s.command.mode = LEGD_MODE_STAND;
  return s;
}

TEST(Plugin, DeclaresTheTable2GainsAndStandsWithoutAllocating) {
  auto c = make_controller(kPlugin, default_yaml(), info());
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->plugin().name(), "hqp");
  const double table2[] = {40, 40, 40, 60, 60, 60, 9, 9, 9, 7, 7, 7};
  const char* names[] = {"torso.kp_x", "torso.kp_y", "torso.kp_z", "torso.kp_roll", "torso.kp_pitch",
                         "torso.kp_yaw", "torso.kd_x", "torso.kd_y", "torso.kd_z", "torso.kd_roll",
                         "torso.kd_pitch", "torso.kd_yaw"};
  for (int i = 0; i < 12; ++i) {
    const auto r = c->get_param(names[i]);
    ASSERT_TRUE(r.ok()) << names[i];
    EXPECT_EQ(r.value, table2[i]) << names[i];
  }
  EXPECT_FALSE(c->find_param("compensation.enabled").has_value()) << "the paper's HQP does not compensate";
  legd_robot_state s = standing();
  legd_controller_output out;
  std::size_t allocations = 0;
  int failures = 0;
  const std::uint32_t kpz = *c->find_param("torso.kp_z");
  {
    legd::testing::AllocationCounter counter;
    failures += c->activate(s) != LEGD_STATUS_OK;
    for (int i = 0; i < 2000; ++i) {
      ++s.tick;
      if (i == 1000) failures += c->set_param(kpz, 50.0) != LEGD_STATUS_OK;
      failures += c->update(s, out) != LEGD_STATUS_OK;
    }
    allocations = counter.allocations();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(failures, 0);
  EXPECT_EQ(out.status.qp_status, LEGD_QP_OPTIMAL);
  double sum = 0.0;
  for (int i = 0; i < 12; ++i) {
    EXPECT_LE(std::abs(out.tau[i]), 40.0);
    sum += std::abs(out.tau[i]);
  }
  EXPECT_GT(sum, 10.0) << "standing needs torque";
  for (int f = 0; f < 4; ++f) EXPECT_EQ(out.status.contact[f], 1);
  EXPECT_EQ(out.status.plugin_status & 0x1FF, 0) << "standing, no failed level";
}

// The walk is closed loop: on a robot whose measured state does not move (frozen) the COM
// never has the margin in the first swing's triangle, so no leg lifts and the walk reports
// that it holds (plugin_status phase 3); every tick allocation-free. (Swings with four QPs:
// Controller.* through the gait adapter, and the MuJoCo walk, scenario.hqp_walk.)
TEST(Plugin, WalkCommandOnAFrozenRobotHoldsWithoutAllocating) {
  auto c = make_controller(kPlugin, default_yaml(), info());
  legd_robot_state s = standing();
  legd_controller_output out;
  ASSERT_EQ(c->activate(s), LEGD_STATUS_OK);
  s.command.mode = LEGD_MODE_WALK;
  s.command.v_x = 0.1;
  int hold_ticks = 0;
  std::size_t allocations = 0;
  for (int i = 0; i < 2000; ++i) {  // 5 s: two cycles of the plan
    ++s.tick;
    legd::testing::AllocationCounter counter;
    ASSERT_EQ(c->update(s, out), LEGD_STATUS_OK);
    allocations += counter.allocations();
    for (int f = 0; f < 4; ++f) ASSERT_EQ(out.status.contact[f], 1) << "tick " << i;
    if ((out.status.plugin_status & 0xF) == 3) ++hold_ticks;
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_GT(hold_ticks, 400);
}

TEST(Plugin, ConfigErrorsNameThePositionTheKeyAndTheReason) {
  const auto dir = std::filesystem::temp_directory_path() / ("legd_hqp_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = dir / "bad.yaml";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"contact:\n  mu: 5\n", "bad.yaml:2:7: contact.mu:"},
      {"torso:\n  stiffness: [1, 2]\n", "torso.stiffness: expected a list of 6 numbers"},
      {"gait:\n  perod: 2\n", "perod"},
      {"hqp:\n  torque_limit: -1\n", "hqp.torque_limit:"},
      {"gait:\n  order: [LH, LH, RH, RF]\n", "gait.order[1]: expected each of LF, RF, LH, RH once"},
      {"contact:\n  normal: [0, 0, -1]\n", "contact.normal: must be a unit-length vector with positive z"},
      {"compensation:\n  enabled: true\n", "compensation"},
  };
  for (const auto& [text, expected] : cases) {
    std::ofstream(path) << text;
    try {
      make_controller(kPlugin, path, info());
      ADD_FAILURE() << "accepted: " << text;
    } catch (const PluginError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace legd::hqp
