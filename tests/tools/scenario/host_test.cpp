// One run of the host with impedance_qp: a push triggered by the gait phase lands when
// the plan says, the estimator feeds the controller (activated on the first valid
// estimate), model error and ground reach the simulated robot, a fall stops the run.

#include "host.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "legd/config/yaml_reader.hpp"

namespace legd::scenario {
namespace {

constexpr double kDt = 0.0025;

Scenario scenario(const std::string& text) {
  return parse_scenario(config::parse_yaml_string(text, "host_test.yaml"), LEGD_SOURCE_DIR);
}

RunResult run_quietly(const Scenario& s) {
  RunOptions o;
  o.plugin = LEGD_TEST_IMPEDANCE_QP;
  o.log = std::fopen("/dev/null", "w");
  RunResult r = run(s, o);
  std::fclose(o.log);
  return r;
}

TEST(Host, AGaitPhasePushLandsAtTheLiftOffPlusTheDelay) {
  const RunResult r = run_quietly(scenario(
      "name: phase\nduration: 3.5\nstate: estimated\nmodel_error: {mass: 0.1, com: 0.02, inertia: 0.1}\n"
      "commands: [{t: 0, mode: stand}, {t: 0.5, mode: walk, vx: 0.1}]\n"
      "disturbances:\n"
      "  - {at: {foot: LH, event: lift_off, nth: 1}, delay: 0.2, type: push, force: [0, 20, 0], duration: 0.1}\n"
      "  - {at: {foot: LH, event: touch_down, nth: 1}, type: push, force: [0, 0, -15], duration: 0.05}\n"));
  const auto& s = r.samples;
  ASSERT_EQ(s.size(), 1400u);
  // Estimated state: the first input only initialises the filter, the controller runs
  // from the second tick.
  EXPECT_EQ(s[0].update_status, -1);
  EXPECT_EQ(s[1].update_status, 0);
  // The plan's first LH lift-off and touch-down (the update at sample time - one tick).
  double lift_off = -1.0, touch_down = -1.0;
  for (std::size_t k = 2; k < s.size(); ++k) {
    if (lift_off < 0 && s[k - 1].planned[2] && !s[k].planned[2]) lift_off = s[k].t - kDt;
    if (lift_off > 0 && touch_down < 0 && !s[k - 1].planned[2] && s[k].planned[2]) touch_down = s[k].t - kDt;
  }
  ASSERT_GT(lift_off, 0.5);
  ASSERT_GT(touch_down, lift_off);
  double push_y = -1.0, push_z = -1.0;
  for (const Sample& x : s) {
    if (push_y < 0 && x.push.y() != 0.0) push_y = x.t - kDt;  // applied from this tick's state
    if (push_z < 0 && x.push.z() != 0.0) push_z = x.t - kDt;
  }
  EXPECT_NEAR(push_y, lift_off + 0.2, 1e-9);
  EXPECT_NEAR(push_z, touch_down + kDt, 1e-9);  // delay 0: the next tick
  // The estimate the controller walked on follows the truth; measured contacts are filled.
  double err = 0.0, worst = 0.0, worst_t = 0.0;
  int measured = 0;
  for (const Sample& x : s) {
    err += (x.v_est - x.v).squaredNorm();
    if ((x.v_est - x.v).norm() > worst) worst = (x.v_est - x.v).norm(), worst_t = x.t;
    measured += x.measured[0];
  }
  // (RMS 0.038 m/s: the plan calls a foot stance at its planned touch-down.)
  EXPECT_LT(std::sqrt(err / static_cast<double>(s.size())), 0.05) << "worst " << worst << " m/s at " << worst_t << " s";
  EXPECT_GT(measured, 1000);
  // Model error: the simulated robot is not the URDF.
  EXPECT_GT(std::abs(s.back().unknown_weight), 0.5);
  EXPECT_EQ(r.context.kp_z, 1000.0);
}

TEST(Host, GroundSlopeReachesTheSimulatorAndAFallStopsTheRun) {
  // 15 degrees about y with mu 0.1 and a controller told mu 0.6: it slides and falls.
  const RunResult r =
      run_quietly(scenario("name: slide\nduration: 8\nstop_on_fall: true\nground: {slope_deg: 15, friction: 0.1}\n"
                           "disturbances: [{t: 0.5, type: push, force: [0, 600, 0], duration: 0.4}]\n"));
  ASSERT_FALSE(r.samples.empty());
  const Sample& first = r.samples.front();
  // Standing on the plane: the height above it is the standing height, the world z less.
  EXPECT_NEAR(first.p_G.z(), 0.49, 0.02);
  EXPECT_LT(first.p.z(), first.p_G.z() - 0.005);
  EXPECT_TRUE(r.samples.back().fallen);
  EXPECT_LT(r.context.stopped_at, 8.0);
  EXPECT_DOUBLE_EQ(r.context.stopped_at, r.samples.back().t);
}

}  // namespace
}  // namespace legd::scenario
