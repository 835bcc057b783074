// Switching the controller while the daemon runs (DaemonCore::offer_controller, what
// legd does on SIGHUP), with the simulated robot on in-memory buses (sim_harness.hpp):
//   - standing in CONTROL: the new instance (other gains from its YAML) takes over at a
//     tick boundary, activated from the measured state, without a torque step or an
//     allocation; the old one comes back deactivated; the telemetry's parameter values
//     are the new instance's; parameter requests reach the new instance
//   - walking: the switch waits until the robot stands on four feet again
//   - outside CONTROL: at the next tick; then CONTROL activates the new one
//   - refused: another parameter table (named), an instance that is not configured, a
//     second offer while one is in flight
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include "legd/testing/paths.hpp"
#include "sim_harness.hpp"
#include "sim_test_util.hpp"

namespace legd {
namespace {

using daemon::EventCode;
using daemon::Request;
using daemon::State;

const config::Config& cfg() { return testing::sim_config(); }
const std::string kImpedanceQp = testing::impedance_qp_plugin();
const std::string kHoldFault = testing::hold_fault_plugin();
std::string impedance_config() { return testing::impedance_qp_config(); }
using testing::ticks_of;

// The default YAML with the torso's z stiffness changed (a tuning someone reloads).
std::string stiffer_config(double kp_z) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("legd_switch_" + std::to_string(::getpid()) + "_" + std::to_string(kp_z) + ".yaml");
  std::ofstream(path) << "torso:\n  stiffness: [1000, 800, " << kp_z << ", 200, 200, 200]\n";
  return path.string();
}

std::unique_ptr<controller::ControllerInstance> make(const std::string& plugin, const std::string& yaml) {
  return controller::make_controller(plugin, yaml, daemon::robot_info_from(cfg()));
}

std::size_t table_index(daemon::DaemonCore& core, const std::string& name) {
  const daemon::ParamSpec* p = core.params().find(name);
  EXPECT_NE(p, nullptr) << name;
  return p == nullptr ? 0 : static_cast<std::size_t>(p - core.params().all().data());
}

double max_step(const std::array<double, LEGD_MAX_JOINTS>& a, const std::array<double, LEGD_MAX_JOINTS>& b) {
  double m = 0.0;
  for (std::size_t j = 0; j < 12; ++j) m = std::max(m, std::abs(a[j] - b[j]));
  return m;
}

TEST(ControllerSwitch, TakesOverWhileStandingWithoutAStepOrAnAllocation) {
  testing::DaemonSim d(cfg(), kImpedanceQp, impedance_config());
  ASSERT_TRUE(d.stand_up());
  for (int k = 0; k < ticks_of(1.0); ++k) d.tick();
  d.drain();
  d.acks().clear();
  const std::size_t kp_z = table_index(d.core(), "controller/torso.kp_z");

  auto next = make(kImpedanceQp, stiffer_config(1400.0));
  const controller::ControllerInstance* next_raw = next.get();
  ASSERT_TRUE(d.core().offer_controller(next));
  EXPECT_EQ(next, nullptr) << "the core owns it now";
  EXPECT_TRUE(d.core().switch_in_flight());
  EXPECT_EQ(d.core().take_retired(), nullptr) << "nothing switched before a tick";

  std::size_t allocations = 0;
  auto prev = d.core().last_record().cmd_tau;
  double step = 0.0;
  d.tick(&allocations);
  const auto ev = d.drain();
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].code, EventCode::kControllerSwitched);
  EXPECT_EQ(ev[0].from, State::kControl);
  EXPECT_EQ(d.core().totals().controller_switches, 1u);
  const double switch_step = max_step(prev, d.core().last_record().cmd_tau);
  std::printf("FIGURE controller_switch.standing.switch_tick_torque_step %.3f Nm\n", switch_step);
  step = std::max(step, switch_step);
  prev = d.core().last_record().cmd_tau;
  EXPECT_TRUE(d.core().last_record().controller_ran) << "the new one ran in the switch tick";

  // The replaced instance comes back deactivated, to be destroyed off the RT thread.
  auto old = d.core().take_retired();
  ASSERT_NE(old, nullptr);
  EXPECT_EQ(old->state(), controller::Lifecycle::kConfigured);
  EXPECT_FALSE(d.core().switch_in_flight());
  EXPECT_EQ(d.core().controller_name(), "impedance_qp");
  old.reset();

  // The telemetry's copy of the values: the new instance's (a refresh, not an answer).
  bool refreshed = false;
  for (const auto& a : d.acks()) {
    EXPECT_TRUE(a.refresh);
    if (a.table_index == kp_z) refreshed = a.ok && a.value == 1400.0;
  }
  EXPECT_TRUE(refreshed) << "kp_z of the new instance in the refresh";

  // Standing on, 2 s, in CONTROL, the torques smooth; the height holds.
  const double z0 = d.robot().truth().p_WB.z();
  for (int k = 0; k < ticks_of(2.0); ++k) {
    d.tick(k < 200 ? &allocations : nullptr);
    const auto e = d.drain();
    ASSERT_TRUE(e.empty()) << daemon::describe(e.front());
    step = std::max(step, max_step(prev, d.core().last_record().cmd_tau));
    prev = d.core().last_record().cmd_tau;
  }
  std::printf("FIGURE controller_switch.standing.max_torque_step %.3f Nm\n", step);  // switch and 2 s after
  EXPECT_LT(step, 5.0) << "[Nm per tick] the switch is bumpless while standing";
  EXPECT_NEAR(d.robot().truth().p_WB.z(), z0, 0.01);
  EXPECT_EQ(allocations, 0u) << "the switch tick and the next 200";

  // A parameter request reaches the new instance.
  d.acks().clear();
  ASSERT_TRUE(d.set_param("controller/torso.kp_z", 1200.0, 77));
  d.tick();
  d.drain();
  ASSERT_EQ(d.acks().size(), 1u);
  EXPECT_TRUE(d.acks()[0].ok);
  EXPECT_EQ(d.acks()[0].request_id, 77);
  EXPECT_EQ(d.acks()[0].value, 1200.0);
  (void)next_raw;
}

TEST(ControllerSwitch, WaitsUntilTheRobotStandsOnFourFeet) {
  testing::DaemonSim d(cfg(), kImpedanceQp, impedance_config());
  ASSERT_TRUE(d.stand_up());
  for (int k = 0; k < ticks_of(1.0); ++k) d.tick();
  d.drain();
  // Walk 3.3 s (the command renewed at 20 Hz); the reload arrives 1 s into the walk.
  const int walk = ticks_of(3.3);
  for (int k = 0; k < walk; ++k) {
    if (k % 20 == 0) {
      ASSERT_TRUE(d.request(Request::kControl, 0.1, 0.0, 0.0, 100 + k));
    }
    if (k == ticks_of(1.0)) {
      auto next = make(kImpedanceQp, impedance_config());
      ASSERT_TRUE(d.core().offer_controller(next));
    }
    d.tick();
    for (const auto& e : d.drain()) FAIL() << "while walking, tick " << k << ": " << daemon::describe(e);
  }
  EXPECT_EQ(d.core().totals().controller_switches, 0u) << "never mid-stride";
  EXPECT_TRUE(d.core().switch_in_flight());
  // The command times out, the gait comes to a stand, then the switch.
  int switched_at = -1;
  for (int k = 0; k < ticks_of(4.0) && switched_at < 0; ++k) {
    d.tick();
    for (const auto& e : d.drain()) {
      ASSERT_EQ(e.code, EventCode::kControllerSwitched) << daemon::describe(e);
      switched_at = k;
    }
  }
  ASSERT_GE(switched_at, 0) << "switched once standing";
  std::printf("FIGURE controller_switch.walking.wait_after_last_command %.3f s\n", switched_at * 0.0025);
  for (std::size_t f = 0; f < 4; ++f) EXPECT_EQ(d.core().last_record().status.contact[f], 1u);
  ASSERT_NE(d.core().take_retired(), nullptr);
  // The new one walks on: a fresh gait first squares up the stance it inherits (the
  // feet of a stopped crawl are off nominal: one cycle, 2.8 s, of steps in place), then
  // walks at the command.
  const double x0 = d.robot().truth().p_WB.x();
  for (int k = 0; k < ticks_of(7.0); ++k) {
    if (k % 20 == 0) {
      ASSERT_TRUE(d.request(Request::kControl, 0.1, 0.0, 0.0, 9000 + k));
    }
    d.tick();
    for (const auto& e : d.drain()) FAIL() << "walking after the switch: " << daemon::describe(e);
  }
  EXPECT_EQ(d.core().safety().state(), State::kControl);
  const double walked = d.robot().truth().p_WB.x() - x0;
  std::printf("FIGURE controller_switch.walking.walked_after_switch %.3f m in 7 s\n", walked);
  EXPECT_GT(walked, 0.3) << "walked on with the new controller";
}

TEST(ControllerSwitch, OutsideControlAtTheNextTickThenActivatedByControl) {
  testing::DaemonSim d(cfg(), kImpedanceQp, impedance_config());
  for (int k = 0; k < 10; ++k) d.tick();
  auto next = make(kImpedanceQp, stiffer_config(1100.0));
  ASSERT_TRUE(d.core().offer_controller(next));
  d.tick();
  const auto ev = d.drain();
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].code, EventCode::kControllerSwitched);
  EXPECT_EQ(ev[0].from, State::kIdle);
  auto old = d.core().take_retired();
  ASSERT_NE(old, nullptr);
  EXPECT_EQ(old->state(), controller::Lifecycle::kConfigured) << "never activated";
  ASSERT_TRUE(d.stand_up());
  for (int k = 0; k < ticks_of(1.0); ++k) {
    d.tick();
    ASSERT_TRUE(d.drain().empty());
  }
  EXPECT_TRUE(d.core().last_record().controller_ran);
}

TEST(ControllerSwitch, RefusesAnotherParameterTableAndASecondOffer) {
  testing::DaemonSim d(cfg(), kImpedanceQp, impedance_config());
  auto other = make(kHoldFault, "");
  const std::string why = d.core().replacement_problem(*other);
  EXPECT_NE(why.find("parameters"), std::string::npos) << why;
  EXPECT_NE(why.find("restart"), std::string::npos) << why;
  EXPECT_THROW((void)d.core().offer_controller(other), std::invalid_argument);
  EXPECT_NE(other, nullptr) << "a refused instance stays with the caller";
  EXPECT_FALSE(d.core().switch_in_flight());

  // An instance that was never configured.
  auto plugin = controller::ControllerPlugin::load(kImpedanceQp);
  auto bare = std::make_unique<controller::ControllerInstance>(plugin);
  EXPECT_NE(d.core().replacement_problem(*bare).find("not configured"), std::string::npos);

  // One switch in flight at a time: the second offer is declined, not lost.
  auto a = make(kImpedanceQp, impedance_config());
  auto b = make(kImpedanceQp, impedance_config());
  ASSERT_TRUE(d.core().offer_controller(a));
  EXPECT_FALSE(d.core().offer_controller(b));
  EXPECT_NE(b, nullptr);
  d.tick();
  d.drain();
  EXPECT_NE(d.core().take_retired(), nullptr);
  EXPECT_TRUE(d.core().offer_controller(b));
}

TEST(ControllerSwitch, HoldFaultPluginsSwitchAmongThemselves) {
  // Same table, another instance: also the path of a plugin whose table is empty of
  // differences. And an offer never switched in is deleted with the core.
  testing::DaemonSim d(cfg(), kHoldFault, "");
  auto next = make(kHoldFault, "");
  EXPECT_EQ(d.core().replacement_problem(*next), "");
  ASSERT_TRUE(d.core().offer_controller(next));
}

}  // namespace
}  // namespace legd
