// A bad plugin config is refused at configure with the plugin's error text: plugin name,
// file, line:column, key and reason, turned into a PluginError by the loader.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "test_util.hpp"

namespace {

using namespace legd::controller;
using namespace legd::controller::test;
using ::testing::HasSubstr;

const std::string kPosture =
    "posture: [0.0, 0.4, -0.8, 0.0, 0.4, -0.8, 0.0, -0.4, 0.8, 0.0, -0.4, 0.8]\n";

// The configure error for `text` as the YAML file, and its path.
std::string configure_error(const std::string& text, std::string* file = nullptr) {
  TempYaml yaml(text);
  if (file != nullptr) *file = yaml.path().string();
  ControllerInstance c(ControllerPlugin::load(kJointPd));
  const std::string e = plugin_error([&] { c.configure(yaml.path(), anymal_info()); });
  EXPECT_EQ(c.state(), Lifecycle::kFailed);
  EXPECT_THAT(e, HasSubstr("controller 'joint_pd'"));
  EXPECT_THAT(e, HasSubstr("configure('" + yaml.path().string() + "') failed (CONFIG_ERROR)"));
  return e;
}

TEST(ConfigError, OutOfRangeNamesFileLineKeyAndRange) {
  std::string file;
  const std::string e = configure_error("kp: 900\n" + kPosture, &file);
  EXPECT_THAT(e, HasSubstr(file + ":1:5: kp: 900 is out of range [0, 500] Nm/rad"));
}

TEST(ConfigError, MissingRequiredKey) {
  EXPECT_THAT(configure_error("kd: 1.0\n" + kPosture), HasSubstr("kp: missing (required"));
  EXPECT_THAT(configure_error("kp: 10\n"), HasSubstr("posture: missing (required"));
}

TEST(ConfigError, WrongType) {
  EXPECT_THAT(configure_error("kp: stiff\n" + kPosture),
              HasSubstr(":1:5: kp: expected a number, got 'stiff'"));
  EXPECT_THAT(configure_error("kp: 10\nposture: 3\n"), HasSubstr("posture: expected a list"));
}

TEST(ConfigError, UnknownKey) {
  EXPECT_THAT(configure_error("kp: 10\nkpp: 1\n" + kPosture),
              HasSubstr(":2:1: kpp: unknown key (known: kp, kd, ramp_ticks, output, posture)"));
}

TEST(ConfigError, PostureOfTheWrongLength) {
  EXPECT_THAT(configure_error("kp: 10\nposture: [0, 0, 0]\n"),
              HasSubstr("posture: has 3 entries, the robot has 12 joints"));
}

TEST(ConfigError, PostureOutsideTheJointBoundsOfTheRobotInfo) {
  EXPECT_THAT(configure_error("kp: 10\nposture: [0, 0, 0, 0, 10, 0, 0, 0, 0, 0, 0, 0]\n"),
              HasSubstr("posture[4] (RF_HFE): 10 is out of range [-9.42, 9.42] rad"));
}

TEST(ConfigError, NonIntegralRamp) {
  EXPECT_THAT(configure_error("kp: 10\nramp_ticks: 2.5\n" + kPosture),
              HasSubstr("ramp_ticks: 2.5 is not an integer"));
}

TEST(ConfigError, BadOutputMode) {
  EXPECT_THAT(configure_error("kp: 10\noutput: position\n" + kPosture),
              HasSubstr("output: expected torque or impedance"));
}

TEST(ConfigError, SyntaxError) {
  std::string file;
  const std::string e = configure_error("kp: [1, 2\n" + kPosture, &file);
  EXPECT_THAT(e, HasSubstr(file + ":"));
  EXPECT_THAT(e, HasSubstr("(syntax)"));
}

TEST(ConfigError, MissingFileAndNoFile) {
  ControllerInstance a(ControllerPlugin::load(kJointPd));
  const std::string e =
      plugin_error([&] { a.configure("/nonexistent/joint_pd.yaml", anymal_info()); });
  EXPECT_THAT(e, HasSubstr("/nonexistent/joint_pd.yaml: cannot open the file"));

  ControllerInstance b(ControllerPlugin::load(kJointPd));
  EXPECT_THAT(
      plugin_error([&] { b.configure("", anymal_info()); }),
      HasSubstr(
          "configure(no config file) failed (CONFIG_ERROR): joint_pd: a config file is required"));
}

TEST(ConfigError, RobotInfoWithoutJointsIsRefusedByTheHost) {
  ControllerInstance c(ControllerPlugin::load(kJointPd));
  legd_robot_info info = anymal_info();
  info.joint_count = 0;
  EXPECT_THAT(plugin_error([&] { c.configure(kJointPdYaml, info); }),
              HasSubstr("robot info has 0 joints"));
}

}  // namespace
