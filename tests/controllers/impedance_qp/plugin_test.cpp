// The plugin through the real loader: configure with the default YAML, parameters,
// activate and update on a standing state without allocation, walk a few steps, and
// configure errors that name the key and the reason.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstring>
#include <numbers>
#include <filesystem>
#include <fstream>

#include "legd/controller/loader.hpp"
#include "legd/testing/alloc_counter.hpp"
#include "test_util.hpp"

namespace legd::impedance_qp {
namespace {

using namespace legd::controller;

const char* const kPlugin = LEGD_TEST_PLUGIN_IMPEDANCE_QP;

legd_robot_info info() {
  const std::vector<std::string> names = {"LF_HAA", "LF_HFE", "LF_KFE", "RF_HAA", "RF_HFE", "RF_KFE",
                                          "LH_HAA", "LH_HFE", "LH_KFE", "RH_HAA", "RH_HFE", "RH_KFE"};
  const std::vector<double> torque(12, 40.0), velocity(12, 15.0), lower(12, -9.42), upper(12, 9.42);
  return make_robot_info(legd::testing::source_path("config/robot/anymal_b.urdf"), names, torque, velocity,
                         lower, upper, 0.0025);
}

std::filesystem::path default_yaml() { return legd::testing::source_path("controllers/impedance_qp/impedance_qp.yaml"); }

/// Standing at the nominal stance with the feet on z = 0.
legd_robot_state standing() {
  WholeBodyController c(test::anymal(), ControllerSettings{});
  test::Vec19 q = test::stance_q(0.5);
  c.set_state(q, Vec18::Zero());
  double z = 0.0;
  for (int f = 0; f < kFeet; ++f) z += c.p_foot(f).z() / kFeet;
  legd_robot_state s;
  std::memset(&s, 0, sizeof(s));
  s.tick = 100;
  s.period = 0.0025;
  s.joint_count = 12;
  for (int i = 0; i < 12; ++i) {
    s.q[i] = test::kStance[static_cast<std::size_t>(i)];
    s.joint_valid[i] = 1;
  }
  s.base.p_WB[2] = 0.5 - z;
  s.base.q_WB[0] = 1.0;
  s.base.valid = 1;
  s.imu.q_WI[0] = 1.0;
  s.imu.valid = 1;
  s.command.mode = LEGD_MODE_STAND;
  return s;
}

TEST(Plugin, ConfiguresDeclaresParametersAndStandsWithoutAllocating) {
  auto c = make_controller(kPlugin, default_yaml(), info());
  ASSERT_NE(c, nullptr);
  EXPECT_GE(c->params().size(), 20u);
  for (const char* name : {"torso.kp_z", "torso.kd_z", "contact.mu", "compensation.enabled", "gait.step_height",
                           "gait.period", "swing.kp"})
    EXPECT_TRUE(c->find_param(name).has_value()) << name;
  const std::uint32_t kpz = *c->find_param("torso.kp_z");
  double v = 0.0;
  ASSERT_EQ(c->get_param(kpz, v), LEGD_STATUS_OK);
  EXPECT_EQ(v, 1000.0) << "Table 3 default";
  const std::uint32_t comp = *c->find_param("compensation.enabled");

  legd_robot_state s = standing();
  legd_controller_output out;
  std::size_t allocations = 0;
  int failures = 0;
  {
    legd::testing::AllocationCounter counter;
    failures += c->activate(s) != LEGD_STATUS_OK;
    for (int i = 0; i < 2000; ++i) {
      ++s.tick;
      if (i == 1000) failures += c->set_param(comp, 1.0) != LEGD_STATUS_OK;
      failures += c->update(s, out) != LEGD_STATUS_OK;
    }
    allocations = counter.allocations();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(failures, 0);
  EXPECT_EQ(out.status.qp_status, LEGD_QP_OPTIMAL);
  EXPECT_EQ(out.status.compensation_enabled, 1);
  double sum = 0.0;
  for (int i = 0; i < 12; ++i) {
    EXPECT_TRUE(std::isfinite(out.tau[i]));
    EXPECT_LE(std::abs(out.tau[i]), 40.0);
    sum += std::abs(out.tau[i]);
  }
  EXPECT_GT(sum, 10.0) << "standing needs torque";
  for (int f = 0; f < 4; ++f) EXPECT_EQ(out.status.contact[f], 1);
  EXPECT_EQ(out.status.plugin_status & 0xF, 0) << "standing";
}

// On a configured slope (the scenario's 30 degree controller file) the plugin stands and
// walks on a frozen robot standing on that plane without allocating, its torques finite
// and within the limits, and its torso target the slope's (no orientation error at rest).
TEST(Plugin, OnAConfiguredSlopeStandsAndWalksWithoutAllocating) {
  auto c = make_controller(kPlugin, legd::testing::source_path("tools/scenario/scenarios/slope_up_controller.yaml"),
                           info());
  legd_robot_state s = standing();
  // The standing robot turned with the plane: R_y(-30 deg) about the world origin.
  const Eigen::Quaterniond q(Eigen::AngleAxisd(-30.0 * std::numbers::pi / 180.0, Vec3::UnitY()));
  const Vec3 p = q * Vec3(s.base.p_WB[0], s.base.p_WB[1], s.base.p_WB[2]);
  for (int i = 0; i < 3; ++i) s.base.p_WB[i] = p[i];
  s.base.q_WB[0] = q.w();
  s.base.q_WB[1] = q.x();
  s.base.q_WB[2] = q.y();
  s.base.q_WB[3] = q.z();
  legd_controller_output out;
  std::size_t allocations = 0;
  int failures = 0;
  double max_orientation_error = 0.0;
  {
    legd::testing::AllocationCounter counter;
    failures += c->activate(s) != LEGD_STATUS_OK;
    for (int i = 0; i < 2000; ++i) {
      ++s.tick;
      if (i == 800) {
        s.command.mode = LEGD_MODE_WALK;
        s.command.v_x = 0.1;
      }
      failures += c->update(s, out) != LEGD_STATUS_OK;
      for (int j = 0; j < 12; ++j) failures += !(std::isfinite(out.tau[j]) && std::abs(out.tau[j]) <= 40.0);
      for (int k = 0; k < 3; ++k)
        max_orientation_error = std::max(max_orientation_error, std::abs(out.status.torso_orientation_error[k]));
    }
    allocations = counter.allocations();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(failures, 0);
  EXPECT_LT(max_orientation_error, 1e-9) << "the torso target is the slope's";
}

// The walk is closed loop: on a robot whose measured state does not move (frozen), the COM
// never reaches the margin in the first swing's triangle, so no leg lifts and the gait
// reports that it holds (plugin_status phase 3), with every foot in stance.
TEST(Plugin, WalkCommandOnAFrozenRobotHoldsInsteadOfLifting) {
  auto c = make_controller(kPlugin, default_yaml(), info());
  legd_robot_state s = standing();
  legd_controller_output out;
  ASSERT_EQ(c->activate(s), LEGD_STATUS_OK);
  s.command.mode = LEGD_MODE_WALK;
  s.command.v_x = 0.1;
  int hold_ticks = 0;
  for (int i = 0; i < 2000; ++i) {  // 5 s: two cycles of the plan
    ++s.tick;
    ASSERT_EQ(c->update(s, out), LEGD_STATUS_OK);
    for (int f = 0; f < 4; ++f) ASSERT_EQ(out.status.contact[f], 1) << "tick " << i;
    for (int j = 0; j < 12; ++j) ASSERT_TRUE(std::isfinite(out.tau[j]) && std::abs(out.tau[j]) <= 40.0);
    if ((out.status.plugin_status & 0xF) == 3) ++hold_ticks;
  }
  EXPECT_GT(hold_ticks, 400);
}

TEST(Plugin, ConfigErrorsNameTheKeyAndTheReason) {
  const auto dir = std::filesystem::temp_directory_path() / ("legd_iqp_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = dir / "bad.yaml";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"contact:\n  mu: 5\n", "bad.yaml:2:7: contact.mu: 5 is out of range [0.01, 2]"},
      {"torso:\n  stiffness: [1, 2]\n", "torso.stiffness: expected a list of 6 numbers"},
      {"gait:\n  perod: 2\n", "gait.perod: unknown key"},
      {"gait:\n  order: [LH, LH, RH, RF]\n", "gait.order[1]: expected each of LF, RF, LH, RH once"},
      {"contact:\n  normal: [0, 0, -1]\n", "contact.normal: must be a unit-length vector with positive z"},
      {"terrain:\n  com_shift: 2\n", "bad.yaml:2:14: terrain.com_shift: 2 is out of range [0, 1]"},
      {"terrain:\n  torso_alignment: -0.5\n", "terrain.torso_alignment: -0.5 is out of range [0, 1]"},
      {"terrain:\n  shift_time: 30\n", "terrain.shift_time: 30 is out of range [0, 20] s"},
      {"terrain:\n  slope: 30\n", "terrain.slope: unknown key"},
      {"contact:\n  friction_reserve: -1\n", "bad.yaml:2:21: contact.friction_reserve: -1 is out of range [0, 200]"},
      {"contact:\n  hold_stiffness: 2e5\n", "contact.hold_stiffness: 200000 is out of range [0, 100000]"},
      {"gait:\n  approach_height: 0.2\n", "gait.approach_height: 0.2 is out of range [0, 0.1]"},
      {"gait:\n  approach_speed: -0.1\n", "gait.approach_speed: -0.1 is out of range [0, 2]"},
      {"gait:\n  max_sag: 1\n", "gait.max_sag: 1 is out of range [0, 0.5] m"},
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
}  // namespace legd::impedance_qp
