// The scenario file loader: every key read, triggers by time or by gait phase, and a
// misspelt or unknown key anywhere is an error with file:line:column and key path.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "legd/config/error.hpp"
#include "scenario.hpp"

namespace legd::scenario {
namespace {

using ::testing::HasSubstr;

Scenario parse(const std::string& text) { return parse_scenario(config::parse_yaml_string(text, "test.yaml"), "/src"); }

// The message of the error that parsing `text` throws ("" if none).
std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

const std::string kHead = "name: t\nduration: 5\n";

TEST(ScenarioFile, ReadsEveryKey) {
  const Scenario s = parse(
      "name: all\n"
      "duration: 60\n"
      "short_duration: 12\n"
      "seed: 7\n"
      "initial_state: standing\n"
      "robot_config: config/legd.yaml\n"
      "controller_config: /abs/ctrl.yaml\n"
      "controller_params: [{name: contact.mu, value: 0.2}]\n"
      "state: estimated\n"
      "model_error: {mass: 0.1, com: 0.02, inertia: 0.1}\n"
      "ground: {slope_deg: 30, slope_axis: [0, 2, 0], friction: 0.22, impratio: 10}\n"
      "estimator: {use_foot_height: false, kinematic_velocity_std: 0.05}\n"
      "stop_on_fall: true\n"
      "commands:\n"
      "  - {t: 0, mode: stand}\n"
      "  - {t: 1, mode: walk, vx: 0.1, vy: -0.05, yaw_rate: 0.3}\n"
      "disturbances:\n"
      "  - {at: {foot: LH, event: lift_off, nth: 2, after: 3}, delay: 0.1, type: push, force: [60, 0, 0], duration: "
      "0.3}\n"
      "  - {t: 2, type: payload, mass: 10, p_B: [0, 0, 0.1]}\n"
      "  - {at: {foot: RF, event: touch_down}, type: param, name: compensation.enabled, value: 1}\n"
      "compensation: [{t: 3, enabled: true}]\n"
      "metrics:\n"
      "  - {name: ez_max, kind: max, of: e_z, from: 2, to: end}\n"
      "  - {name: dist, kind: distance, along: command, from: 1, to: 30}\n"
      "  - {name: slip_lh, kind: slip, foot: LH}\n"
      "  - {name: w, kind: unknown_weight}\n"
      "  - {name: fz, kind: mean, of: fhat_z}\n"
      "criteria:\n"
      "  - {metric: ez_max, max: 5}\n"
      "  - {metric: fz, target_metric: w, rel_tol: 0.1}\n");
  EXPECT_EQ(s.name, "all");
  EXPECT_EQ(s.duration, 60.0);
  EXPECT_EQ(s.short_duration, 12.0);
  EXPECT_EQ(s.seed, 7u);
  EXPECT_EQ(s.robot_config, "/src/config/legd.yaml");
  EXPECT_EQ(s.controller_config, "/abs/ctrl.yaml");
  ASSERT_EQ(s.controller_params.size(), 1u);
  EXPECT_EQ(s.controller_params[0].first, "contact.mu");
  EXPECT_EQ(s.state, StateSource::kEstimated);
  EXPECT_EQ(s.model_error.mass, 0.1);
  EXPECT_EQ(s.model_error.seed, 7u);  // the scenario's seed unless given
  EXPECT_NEAR(s.ground.slope, 30.0 * 3.14159265358979 / 180.0, 1e-12);
  EXPECT_EQ(s.ground.slope_axis, Eigen::Vector3d::UnitY());
  EXPECT_EQ(s.ground.friction, 0.22);
  EXPECT_EQ(s.ground.impratio, 10.0);
  EXPECT_EQ(s.estimator.at("use_foot_height"), 0.0);
  EXPECT_TRUE(s.stop_on_fall);
  ASSERT_EQ(s.commands.size(), 2u);
  EXPECT_TRUE(s.commands[1].walk);
  EXPECT_EQ(s.commands[1].vy, -0.05);
  ASSERT_EQ(s.pushes.size(), 1u);
  const Trigger& at = s.pushes[0].at;
  EXPECT_TRUE(at.by_foot());
  EXPECT_EQ(at.foot, 2);
  EXPECT_EQ(at.event, FootEvent::kLiftOff);
  EXPECT_EQ(at.nth, 2);
  EXPECT_EQ(at.after, 3.0);
  EXPECT_EQ(at.delay, 0.1);
  EXPECT_EQ(at.describe(), "LH lift-off #2 after 3 s + 0.1 s");
  EXPECT_EQ(s.pushes[0].force.x(), 60.0);
  ASSERT_EQ(s.payloads.size(), 1u);
  EXPECT_EQ(s.payloads[0].at.t, 2.0);
  ASSERT_EQ(s.params.size(), 2u);  // the param disturbance and the compensation entry
  EXPECT_EQ(s.params[0].at.event, FootEvent::kTouchDown);
  EXPECT_EQ(s.params[1].name, "compensation.enabled");
  EXPECT_EQ(s.params[1].value, 1.0);
  ASSERT_EQ(s.metrics.size(), 5u);
  EXPECT_EQ(s.metrics[0].of, "e_z");
  EXPECT_TRUE(std::isinf(s.metrics[0].to));
  EXPECT_EQ(s.metrics[1].along, "command");
  EXPECT_EQ(s.metrics[2].foot, 2);
  EXPECT_EQ(s.criteria[1].target_metric, "w");
}

TEST(ScenarioFile, DefaultsAreTheOldRunner) {
  const Scenario s = parse("duration: 5\n");
  EXPECT_EQ(s.name, "test");  // the file's stem
  EXPECT_EQ(s.short_duration, 5.0);
  EXPECT_EQ(s.state, StateSource::kTruth);
  EXPECT_FALSE(s.model_error.any());
  EXPECT_EQ(s.ground.slope, 0.0);
  EXPECT_EQ(s.ground.friction, 1.0);
  EXPECT_EQ(s.ground.impratio, 1.0);  // MuJoCo's default unless given
  EXPECT_EQ(s.controller_config, "/src/controllers/impedance_qp/impedance_qp.yaml");
  ASSERT_EQ(s.commands.size(), 1u);  // stand
  EXPECT_FALSE(s.commands[0].walk);
}

TEST(ScenarioFile, AMisspeltKeyAnywhereIsAnErrorWithItsLine) {
  // The top level: a required key missing names its likely misspelling.
  EXPECT_EQ(error_of("name: t\ndurration: 5\n"),
            "test.yaml:1:1: missing required key 'duration' (is 'durration' a misspelling of it?)");
  EXPECT_THAT(error_of(kHead + "sead: 3\n"),
              HasSubstr("test.yaml:3:1: sead: unknown key 'sead' (expected one of: name,"));
  // In a command, a disturbance, a trigger, a metric, a criterion, the ground, the
  // model error, the estimator overrides, the controller parameters.
  EXPECT_THAT(error_of(kHead + "commands:\n  - {t: 0, mode: walk, vxx: 0.1}\n"),
              HasSubstr("test.yaml:4:24: commands[0].vxx: unknown key 'vxx'"));
  EXPECT_THAT(error_of(kHead + "disturbances:\n  - {t: 1, type: push, duration: 1, forse: [1, 2, 3]}\n"),
              HasSubstr("test.yaml:4:37: disturbances[0].forse: unknown key 'forse'"));
  EXPECT_THAT(error_of(kHead + "disturbances:\n  - {at: {foot: LH, event: liftoff}, type: push, duration: 1}\n"),
              HasSubstr("disturbances[0].at.event: 'liftoff' is not one of: lift_off, touch_down"));
  EXPECT_THAT(
      error_of(kHead + "disturbances:\n  - {at: {foot: LH, event: lift_off, nht: 2}, type: push, duration: 1}\n"),
      HasSubstr("test.yaml:4:38: disturbances[0].at.nht: unknown key 'nht'"));
  EXPECT_THAT(error_of(kHead + "metrics:\n  - {name: m, kind: mean, off: e_z}\n"),
              HasSubstr("test.yaml:4:27: metrics[0].off: unknown key 'off'"));
  EXPECT_THAT(error_of(kHead + "criteria:\n  - {metric: m, mx: 1}\n"),
              HasSubstr("criteria[0].metric: unknown metric 'm'"));
  EXPECT_THAT(error_of(kHead + "metrics: [{name: m, kind: fall}]\ncriteria:\n  - {metric: m, mx: 1}\n"),
              HasSubstr("test.yaml:5:17: criteria[0].mx: unknown key 'mx'"));
  EXPECT_THAT(error_of(kHead + "ground: {frictoin: 0.2}\n"), HasSubstr("test.yaml:3:10: ground.frictoin: unknown key"));
  EXPECT_THAT(error_of(kHead + "model_error: {mas: 0.1}\n"), HasSubstr("model_error.mas: unknown key"));
  EXPECT_THAT(error_of(kHead + "estimator: {use_foot_hieght: false}\n"),
              HasSubstr("test.yaml:3:13: estimator.use_foot_hieght: unknown estimator key"));
  EXPECT_THAT(error_of(kHead + "controller_params: [{name: contact.mu, valeu: 0.2}]\n"),
              HasSubstr("controller_params[0]: missing required key 'value' (is 'valeu' a misspelling of it?)"));
  EXPECT_THAT(error_of(kHead + "compensation: [{t: 1, enable: true}]\n"),
              HasSubstr("compensation[0]: missing required key 'enabled' (is 'enable' a misspelling of it?)"));
  // A sweep section is an unknown key to a plain scenario read.
  EXPECT_THAT(error_of(kHead + "sweep: {grid: []}\n"), HasSubstr("sweep: unknown key 'sweep'"));
}

TEST(ScenarioFile, BadValuesAndCombinations) {
  EXPECT_THAT(error_of(kHead + "state: estimate\n"), HasSubstr("state: 'estimate' is not one of: truth, estimated"));
  EXPECT_THAT(error_of(kHead + "commands: [{mode: walk}]\n"),
              HasSubstr("missing 't' (a time [s]) or 'at' (a foot event)"));
  EXPECT_THAT(error_of(kHead + "commands: [{t: 1, at: {foot: LF, event: lift_off}, mode: walk}]\n"),
              HasSubstr("give either t (a time) or at (a foot event), not both"));
  EXPECT_THAT(error_of(kHead + "commands: [{t: 1, delay: 0.1, mode: walk}]\n"), HasSubstr("delay goes with at"));
  EXPECT_THAT(error_of(kHead + "metrics: [{name: m, kind: mean}]\n"), HasSubstr("kind mean needs 'of: <signal>'"));
  EXPECT_THAT(error_of(kHead + "metrics: [{name: m, kind: max, of: e_w}]\n"), HasSubstr("unknown signal 'e_w'"));
  EXPECT_THAT(error_of(kHead + "metrics: [{name: m, kind: maximum, of: e_z}]\n"),
              HasSubstr("unknown metric kind 'maximum'"));
  EXPECT_THAT(error_of(kHead + "metrics: [{name: m, kind: distance}]\n"), HasSubstr("kind distance needs 'along"));
  EXPECT_THAT(error_of(kHead + "metrics: [{name: m, kind: fall, foot: LF}]\n"), HasSubstr("kind fall takes no 'foot'"));
  EXPECT_THAT(error_of(kHead + "metrics: [{name: m, kind: fall}, {name: m, kind: fall}]\n"),
              HasSubstr("defined twice"));
  EXPECT_THAT(error_of(kHead + "metrics: [{name: m, kind: fall}]\ncriteria: [{metric: m, target: 1}]\n"),
              HasSubstr("a target needs rel_tol"));
  EXPECT_THAT(error_of(kHead + "ground: {slope_deg: 80}\n"), HasSubstr("80 is out of range [-60, 60]"));
  EXPECT_THAT(error_of(kHead + "ground: {impratio: 0.5}\n"), HasSubstr("0.5 is out of range [1, 1000]"));
  EXPECT_THAT(error_of(kHead + "model_error: {mass: 1.5}\n"), HasSubstr("1.5 is out of range [0, 0.9]"));
}

}  // namespace
}  // namespace legd::scenario
