// legd::config::load_config: the default configuration, and one test per kind of bad
// input. Bad files are the default config/legd.yaml copied into a temporary directory
// with one targeted edit, so they stay in sync with it; every edit must match exactly
// once, and the error must name the file, the line of the edit, the key path and the
// reason.

#include "legd/config/config.hpp"
#include "legd/testing/paths.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

namespace {

namespace fs = std::filesystem;
using legd::config::Config;
using legd::config::ConfigError;
using legd::config::load_config;
using ::testing::HasSubstr;

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

class LoadConfig : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string tmpl = (fs::temp_directory_path() / "legd_config_test_XXXXXX").string();
    ASSERT_NE(::mkdtemp(tmpl.data()), nullptr);
    dir_ = tmpl;
    yaml_ = read_text(good_file());
    // The copy lives elsewhere: point it at the repository's URDF by absolute path.
    replace("urdf: robot/anymal_b.urdf", "urdf: " + urdf_file().string());
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  static fs::path good_file() { return legd::testing::source_path("config/legd.yaml"); }
  static fs::path urdf_file() {
    return legd::testing::source_path("config/robot/anymal_b.urdf");
  }

  // Replaces the single occurrence of `from` in the copy; returns its 1-based line.
  int replace(const std::string& from, const std::string& to) {
    const auto pos = yaml_.find(from);
    if (pos == std::string::npos || yaml_.find(from, pos + 1) != std::string::npos) {
      ADD_FAILURE() << "the edit '" << from << "' must match config/legd.yaml exactly once";
      return 0;
    }
    yaml_.replace(pos, from.size(), to);
    return 1 + static_cast<int>(std::count(yaml_.begin(), yaml_.begin() + pos, '\n'));
  }

  fs::path write() {
    const fs::path file = dir_ / "legd.yaml";
    write_text(file, yaml_);
    return file;
  }

  // Loads the edited copy and returns the ConfigError's message; fails if it loads.
  std::string error() {
    const fs::path file = write();
    try {
      load_config(file);
    } catch (const ConfigError& e) {
      EXPECT_THAT(e.what(), HasSubstr(file.string())) << "the message names the file";
      return e.what();
    }
    ADD_FAILURE() << "loaded without error:\n" << yaml_;
    return "";
  }

  // "<file>:<line>:" for the copy.
  std::string at(int line) const { return (dir_ / "legd.yaml").string() + ":" + std::to_string(line) + ":"; }

  fs::path dir_;
  std::string yaml_;
};

// ---- the default configuration ---------------------------------------------------------

TEST_F(LoadConfig, DefaultConfigurationLoadsWithTheExpectedValues) {
  const Config c = load_config(good_file());
  EXPECT_EQ(c.file, good_file());
  EXPECT_EQ(c.robot.urdf, urdf_file().lexically_normal());
  EXPECT_TRUE(c.robot.urdf.is_absolute());
  const std::vector<std::string> order = {"LF_HAA", "LF_HFE", "LF_KFE", "RF_HAA",
                                          "RF_HFE", "RF_KFE", "LH_HAA", "LH_HFE",
                                          "LH_KFE", "RH_HAA", "RH_HFE", "RH_KFE"};
  EXPECT_EQ(c.robot.joint_order, order);
  ASSERT_EQ(c.num_joints(), 12u);
  EXPECT_EQ(c.joint_index("LH_HFE"), 7u);
  EXPECT_FALSE(c.joint_index("nope"));

  ASSERT_EQ(c.can.buses.size(), 4u);
  for (std::size_t b = 0; b < 4; ++b) {
    const auto& bus = c.can.buses[b];
    EXPECT_EQ(bus.name, "can" + std::to_string(b));
    EXPECT_EQ(bus.interface, bus.name);
    EXPECT_TRUE(bus.fd);
    EXPECT_EQ(bus.nominal_bitrate, 1'000'000u);
    EXPECT_EQ(bus.data_bitrate, 5'000'000u);
    // One leg per bus: joints 3b .. 3b+2, node ids 1, 2, 3.
    EXPECT_EQ(bus.joints, (std::vector<std::size_t>{3 * b, 3 * b + 1, 3 * b + 2}));
    EXPECT_EQ(bus.has_imu, b == 0);
  }
  ASSERT_EQ(c.can.joints.size(), 12u);
  for (std::size_t i = 0; i < 12; ++i) {
    EXPECT_EQ(c.can.joints[i].bus, i / 3);
    EXPECT_EQ(c.can.joints[i].node_id, i % 3 + 1);
  }
  EXPECT_EQ(c.can.imu.bus, 0u);
  EXPECT_EQ(c.can.imu.node_id, 10);

  ASSERT_EQ(c.drives.limits.size(), 12u);
  for (const auto& l : c.drives.limits) {
    EXPECT_DOUBLE_EQ(l.torque, 40.0);
    EXPECT_DOUBLE_EQ(l.velocity, 15.0);
    EXPECT_DOUBLE_EQ(l.position_lower, -9.42);
    EXPECT_DOUBLE_EQ(l.position_upper, 9.42);
  }
  EXPECT_EQ(c.drives.watchdog_timeout, std::chrono::milliseconds(20));
  EXPECT_DOUBLE_EQ(c.drives.torque_rate_limit, 12000.0);

  EXPECT_EQ(c.loop.rate_hz, 400);
  EXPECT_EQ(c.loop.period(), std::chrono::microseconds(2500));
  EXPECT_EQ(c.loop.rt_priority, 80);
  EXPECT_EQ(c.loop.cpu_affinity, std::vector<int>{1});
  EXPECT_FALSE(c.loop.development_run);
  EXPECT_EQ(c.loop.overrun_limit, 10);
  EXPECT_EQ(c.loop.reply_deadline, std::chrono::microseconds(1500));

  EXPECT_EQ(c.controller.plugin, fs::path("libimpedance_qp.so"));  // left for dlopen
  EXPECT_EQ(c.controller.config,
            legd::testing::source_path("controllers/impedance_qp/impedance_qp.yaml").lexically_normal());
  EXPECT_TRUE(fs::exists(c.controller.config));

  for (std::size_t i = 0; i < 12; ++i) {
    EXPECT_DOUBLE_EQ(c.gains.stand_up.kp[i], 300.0);
    EXPECT_DOUBLE_EQ(c.gains.stand_up.kd[i], 2.0);
    EXPECT_DOUBLE_EQ(c.gains.damping.kp[i], 0.0);
    EXPECT_DOUBLE_EQ(c.gains.damping.kd[i], 1.0);
  }

  EXPECT_EQ(c.lcm.url, "udpm://239.255.76.67:7667?ttl=0");
  EXPECT_EQ(c.lcm.decimation.at("LEGD_STATE"), 1);
  EXPECT_EQ(c.lcm.decimation.at("LEGD_STATUS"), 40);
  EXPECT_EQ(c.logging.level, "info");

  ASSERT_EQ(c.daemon.stand_posture.size(), 12u);
  EXPECT_DOUBLE_EQ(c.daemon.stand_posture[1], 0.4);
  EXPECT_DOUBLE_EQ(c.daemon.stand_posture[11], 0.8);
  EXPECT_DOUBLE_EQ(c.daemon.stand_up_duration, 3.0);
  EXPECT_DOUBLE_EQ(c.daemon.sit_down_duration, 3.0);
  EXPECT_EQ(c.daemon.max_reply_age_ticks, 2);
  EXPECT_EQ(c.daemon.fault_status_bits, 0x0F);  // the first four drive status bits
  EXPECT_DOUBLE_EQ(c.daemon.command_timeout, 0.25);
  EXPECT_EQ(c.daemon.requests.max_age, std::chrono::microseconds(500'000));
  EXPECT_EQ(c.daemon.requests.max_future, std::chrono::microseconds(10'000));
  EXPECT_DOUBLE_EQ(c.daemon.requests.max_vx, 1.5);
  EXPECT_DOUBLE_EQ(c.estimator.values.at("kinematic_velocity_std"), 0.03);
  EXPECT_DOUBLE_EQ(c.estimator.values.at("use_foot_height"), 1.0);
  EXPECT_EQ(c.estimator.values.count("stance_threshold"), 0u);  // not given: the default
}

TEST_F(LoadConfig, RelativePathsAreRelativeToTheYamlFile) {
  // The unedited file and the URDF, in the same layout elsewhere; loaded from another cwd.
  fs::create_directories(dir_ / "robot");
  fs::copy_file(urdf_file(), dir_ / "robot" / "anymal_b.urdf");
  write_text(dir_ / "legd.yaml", read_text(good_file()));
  const Config c = load_config(dir_ / "legd.yaml");
  EXPECT_EQ(c.robot.urdf, (dir_ / "robot" / "anymal_b.urdf").lexically_normal());
}

TEST_F(LoadConfig, PerJointOverridesReplaceTheDefaults) {
  replace("  joints: {}\n",
          "  joints:\n    LF_KFE: {position: {lower: -2.8, upper: 0.2}, torque: 30}\n");
  const Config c = load_config(write());
  EXPECT_DOUBLE_EQ(c.drives.limits[2].position_lower, -2.8);
  EXPECT_DOUBLE_EQ(c.drives.limits[2].position_upper, 0.2);
  EXPECT_DOUBLE_EQ(c.drives.limits[2].torque, 30.0);
  EXPECT_DOUBLE_EQ(c.drives.limits[2].velocity, 15.0);  // not overridden
  EXPECT_DOUBLE_EQ(c.drives.limits[1].torque, 40.0);    // other joints keep the defaults
}

TEST_F(LoadConfig, ClassicCanBusTakesNoDataBitrate) {
  replace("    can3:\n      fd: true                     # CAN FD frames\n"
          "      nominal_bitrate: 1000000     # [bit/s]\n"
          "      data_bitrate: 5000000        # [bit/s]\n",
          "    can3: {fd: false, nominal_bitrate: 1000000, interface: vcan3}\n");
  const Config c = load_config(write());
  EXPECT_FALSE(c.can.buses[3].fd);
  EXPECT_EQ(c.can.buses[3].interface, "vcan3");
  EXPECT_EQ(c.can.buses[3].data_bitrate, 1'000'000u);
}

TEST_F(LoadConfig, StandPostureNeedsOneEntryPerJoint) {
  const int line = replace("                  0.0, -0.4, 0.8]    # [rad] RH", "                  0.0, -0.4]    # [rad] RH");
  const std::string msg = error();
  EXPECT_THAT(msg, HasSubstr(at(line - 3)));
  EXPECT_THAT(msg, HasSubstr("daemon.stand_posture: expected 12 joint positions (one per joint of "
                             "robot.joint_order), got 11"));
}

TEST_F(LoadConfig, StandPostureOutsideTheJointLimits) {
  const int line = replace("stand_posture: [0.0, 0.4, -0.8,", "stand_posture: [0.0, 12.0, -0.8,");
  const std::string msg = error();
  EXPECT_THAT(msg, HasSubstr(at(line)));
  EXPECT_THAT(msg, HasSubstr("daemon.stand_posture[1]: 12 is out of range [-9.42, 9.42]"));
}

TEST_F(LoadConfig, UnknownDriveStatusBit) {
  const int line = replace("fault_status_bits: [over_temperature,", "fault_status_bits: [over_temp,");
  const std::string msg = error();
  EXPECT_THAT(msg, HasSubstr(at(line)));
  EXPECT_THAT(msg, HasSubstr("daemon.fault_status_bits[0]: 'over_temp' is not a drive status bit "
                             "(known: over_temperature, over_current,"));
}

TEST_F(LoadConfig, CommandTimeoutShorterThanATick) {
  const int line = replace("command_timeout: 0.25", "command_timeout: 0.001");
  const std::string msg = error();
  EXPECT_THAT(msg, HasSubstr(at(line)));
  EXPECT_THAT(msg, HasSubstr("daemon.command_timeout: must be at least one tick period"));
}

TEST_F(LoadConfig, MisspeltRequestLimitKey) {
  replace("max_vy: 1.0 ", "max_vz: 1.0 ");
  const std::string msg = error();
  EXPECT_THAT(msg, HasSubstr("daemon.requests: missing required key 'max_vy'"));
  EXPECT_THAT(msg, HasSubstr("'max_vz' a misspelling"));
}

TEST_F(LoadConfig, EstimatorValueOutOfRange) {
  const int line = replace("kinematic_velocity_std: 0.03", "kinematic_velocity_std: -1");
  const std::string msg = error();
  EXPECT_THAT(msg, HasSubstr(at(line)));
  EXPECT_THAT(msg, HasSubstr("estimator.kinematic_velocity_std: -1 is out of range"));
}

TEST_F(LoadConfig, UnknownEstimatorKey) {
  const int line = replace("kinematic_velocity_std: 0.03", "kinematic_velocity_sd: 0.03");
  const std::string msg = error();
  EXPECT_THAT(msg, HasSubstr(at(line)));
  EXPECT_THAT(msg, HasSubstr("estimator.kinematic_velocity_sd: unknown key 'kinematic_velocity_sd'"));
}

TEST_F(LoadConfig, DaemonSectionIsRequired) {
  const auto pos = yaml_.find("daemon:\n");
  const auto end = yaml_.find("\nestimator:");
  ASSERT_NE(pos, std::string::npos);
  ASSERT_NE(end, std::string::npos);
  yaml_.erase(pos, end - pos);
  EXPECT_THAT(error(), HasSubstr("missing required key 'daemon'"));
}

// ---- files ------------------------------------------------------------------------------

TEST_F(LoadConfig, MissingFile) {
  const fs::path missing = dir_ / "absent.yaml";
  try {
    load_config(missing);
    FAIL() << "loaded";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), missing.string() + ": no such file");
  }
}

TEST_F(LoadConfig, YamlSyntaxErrorHasItsPosition) {
  const int line = replace("rate_hz: 400 ", "rate_hz: [400, ");
  const std::string msg = error();
  EXPECT_THAT(msg, HasSubstr("YAML syntax error"));
  // yaml-cpp notices the unclosed list at or after the edit.
  const std::string prefix = (dir_ / "legd.yaml").string() + ":";
  ASSERT_THAT(msg, HasSubstr(prefix));
  const int reported = std::atoi(msg.c_str() + prefix.size());
  EXPECT_GE(reported, line);
}

TEST_F(LoadConfig, EmptyFile) {
  yaml_.clear();
  EXPECT_THAT(error(), HasSubstr("expected a map, got nothing"));
}

// ---- unknown keys at every level ---------------------------------------------------------

TEST_F(LoadConfig, UnknownTopLevelKey) {
  yaml_ += "extras: 1\n";
  EXPECT_THAT(error(), HasSubstr("extras: unknown key 'extras'"));
}

TEST_F(LoadConfig, MisspeltKeyInASection) {
  // Reported as the missing required key (at the loop map), naming the likely typo.
  replace("overrun_limit: 10", "overrun_limt: 10");
  const std::string msg = error();
  EXPECT_THAT(msg, HasSubstr("loop: missing required key 'overrun_limit'"));
  EXPECT_THAT(msg, HasSubstr("'overrun_limt' a misspelling"));
}

TEST_F(LoadConfig, UnknownOptionalKeyInASection) {
  const int line = replace("development_run: false", "developement_run: false");
  const std::string msg = error();
  EXPECT_THAT(msg, HasSubstr(at(line)));
  EXPECT_THAT(msg, HasSubstr("loop.developement_run: unknown key 'developement_run'"));
  EXPECT_THAT(msg, HasSubstr("development_run"));  // the list of expected keys
}

TEST_F(LoadConfig, UnknownKeyInAJointEntry) {
  const int line = replace("LF_HFE: {bus: can0, node_id: 2}", "LF_HFE: {bus: can0, node_id: 2, gain: 3}");
  const std::string msg = error();
  EXPECT_THAT(msg, HasSubstr(at(line)));
  EXPECT_THAT(msg, HasSubstr("can.joints.LF_HFE.gain: unknown key 'gain'"));
}

TEST_F(LoadConfig, UnknownJointKindInGains) {
  const int line = replace("kp: {HAA: 300.0, HFE: 300.0, KFE: 300.0}",
                           "kp: {HAA: 300.0, HFE: 300.0, KFE: 300.0, KNEE: 1.0}");
  const std::string msg = error();
  EXPECT_THAT(msg, HasSubstr(at(line)));
  EXPECT_THAT(msg, HasSubstr("gains.stand_up.kp.KNEE: unknown key 'KNEE'"));
}

TEST_F(LoadConfig, UnknownKeyDeepInDriveLimits) {
  const int line = replace("position: {lower: -9.42, upper: 9.42}",
                           "position: {lower: -9.42, upper: 9.42, middle: 0}");
  const std::string msg = error();
  EXPECT_THAT(msg, HasSubstr(at(line)));
  EXPECT_THAT(msg, HasSubstr("drives.limits.position.middle: unknown key 'middle'"));
}

// ---- wrong types ----------------------------------------------------------------------------

TEST_F(LoadConfig, StringWhereANumberIsExpected) {
  const int line = replace("rate_hz: 400 ", "rate_hz: fast ");
  const std::string msg = error();
  EXPECT_THAT(msg, HasSubstr(at(line)));
  EXPECT_THAT(msg, HasSubstr("loop.rate_hz: expected an integer, got 'fast'"));
}

TEST_F(LoadConfig, ScalarWhereAMapIsExpected) {
  const int line = replace("imu: {bus: can0, node_id: 10}", "imu: can0");
  const std::string msg = error();
  EXPECT_THAT(msg, HasSubstr(at(line)));
  EXPECT_THAT(msg, HasSubstr("can.imu: expected a map, got 'can0'"));
}

TEST_F(LoadConfig, MapWhereAListIsExpected) {
  const int line = replace("cpu_affinity: [1]", "cpu_affinity: {cpu: 1}");
  const std::string msg = error();
  EXPECT_THAT(msg, HasSubstr(at(line)));
  EXPECT_THAT(msg, HasSubstr("loop.cpu_affinity: expected a list, got a map"));
}

TEST_F(LoadConfig, NotABoolean) {
  const int line = replace("development_run: false", "development_run: maybe");
  const std::string msg = error();
  EXPECT_THAT(msg, HasSubstr(at(line)));
  EXPECT_THAT(msg, HasSubstr("loop.development_run: expected true or false, got 'maybe'"));
}

// ---- out of range ---------------------------------------------------------------------------

TEST_F(LoadConfig, NodeIdOutOfRange) {
  const int line = replace("LF_KFE: {bus: can0, node_id: 3}", "LF_KFE: {bus: can0, node_id: 200}");
  const std::string msg = error();
  EXPECT_THAT(msg, HasSubstr(at(line)));
  EXPECT_THAT(msg, HasSubstr("can.joints.LF_KFE.node_id: 200 is out of range [1, 127]"));
}

TEST_F(LoadConfig, RtPriorityOutOfRange) {
  const int line = replace("rt_priority: 80", "rt_priority: 0");
  const std::string msg = error();
  EXPECT_THAT(msg, HasSubstr(at(line)));
  EXPECT_THAT(msg, HasSubstr("loop.rt_priority: 0 is out of range [1, 99]"));
}

TEST_F(LoadConfig, DataBitrateBelowNominal) {
  const int line = replace("      data_bitrate: 5000000        # [bit/s] FD data phase",
                           "      data_bitrate: 500000        # [bit/s] FD data phase");
  const std::string msg = error();
  EXPECT_THAT(msg, HasSubstr(at(line)));
  EXPECT_THAT(msg, HasSubstr("can.buses.can0.data_bitrate: 500000 is out of range [1000000, 8000000]"));
}

TEST_F(LoadConfig, NegativeTorqueLimit) {
  const int line = replace("torque: 40.0 ", "torque: -40.0 ");
  const std::string msg = error();
  EXPECT_THAT(msg, HasSubstr(at(line)));
  EXPECT_THAT(msg, HasSubstr("drives.limits.torque: -40 is out of range [0, 1000]"));
}

TEST_F(LoadConfig, PositionLimitsInTheWrongOrder) {
  const int line = replace("position: {lower: -9.42, upper: 9.42}", "position: {lower: 1, upper: -1}");
  const std::string msg = error();
  EXPECT_THAT(msg, HasSubstr(at(line)));
  EXPECT_THAT(msg, HasSubstr("drives.limits.position.upper: upper must be greater than lower"));
}

TEST_F(LoadConfig, ReplyDeadlineBeyondTheTick) {
  const int line = replace("reply_deadline_us: 1500", "reply_deadline_us: 2500");
  const std::string msg = error();
  EXPECT_THAT(msg, HasSubstr(at(line)));
  EXPECT_THAT(msg, HasSubstr("loop.reply_deadline_us: 2500 us is not within a tick"));
}

TEST_F(LoadConfig, WatchdogShorterThanTwoTicks) {
  const int line = replace("watchdog_timeout_ms: 20", "watchdog_timeout_ms: 4");
  const std::string msg = error();
  EXPECT_THAT(msg, HasSubstr(at(line)));
  EXPECT_THAT(msg, HasSubstr("drives.watchdog_timeout_ms: must be at least two tick periods (5 ms at 400 Hz)"));
}

TEST_F(LoadConfig, DataBitrateOnAClassicBus) {
  const int line = replace("      fd: true                     # CAN FD frames (false: classic CAN 2.0)",
                           "      fd: false");
  const std::string msg = error();
  EXPECT_THAT(msg, HasSubstr(at(line + 2)));  // the data_bitrate line of can0
  EXPECT_THAT(msg, HasSubstr("can.buses.can0.data_bitrate: a data bitrate applies only to CAN FD"));
}

TEST_F(LoadConfig, BadLcmUrl) {
  const int line = replace("url: \"udpm://239.255.76.67:7667?ttl=0\"", "url: \"239.255.76.67:7667\"");
  const std::string msg = error();
  EXPECT_THAT(msg, HasSubstr(at(line)));
  EXPECT_THAT(msg, HasSubstr("lcm.url: '239.255.76.67:7667' is not an LCM URL"));
}

TEST_F(LoadConfig, BadLoggingLevel) {
  const int line = replace("level: info", "level: verbose");
  const std::string msg = error();
  EXPECT_THAT(msg, HasSubstr(at(line)));
  EXPECT_THAT(msg, HasSubstr("logging.level: 'verbose' is not one of: trace, debug"));
}

TEST_F(LoadConfig, ZeroDecimation) {
  const int line = replace("LEGD_STATUS: {decimation: 40}", "LEGD_STATUS: {decimation: 0}");
  const std::string msg = error();
  EXPECT_THAT(msg, HasSubstr(at(line)));
  EXPECT_THAT(msg, HasSubstr("lcm.channels.LEGD_STATUS.decimation: 0 is out of range"));
}

// ---- missing required keys ------------------------------------------------------------------

TEST_F(LoadConfig, MissingRequiredKey) {
  replace("  rt_priority: 80                  # SCHED_FIFO priority of the RT thread [1, 99]\n", "");
  const std::string msg = error();
  EXPECT_THAT(msg, HasSubstr("loop: missing required key 'rt_priority'"));
}

TEST_F(LoadConfig, MissingSection) {
  const auto begin = yaml_.find("controller:\n");
  const auto end = yaml_.find("gains:\n");
  ASSERT_NE(begin, std::string::npos);
  ASSERT_NE(end, std::string::npos);
  yaml_.erase(begin, end - begin);
  EXPECT_THAT(error(), HasSubstr(": missing required key 'controller'"));
}

TEST_F(LoadConfig, MissingValue) {
  const int line = replace("torque_rate_limit: 12000.0\n", "torque_rate_limit:\n");
  const std::string msg = error();
  EXPECT_THAT(msg, HasSubstr(at(line)));
  EXPECT_THAT(msg, HasSubstr("drives.torque_rate_limit: missing value"));
}

TEST_F(LoadConfig, JointWithoutACanEntry) {
  replace("    RH_KFE: {bus: can3, node_id: 3}\n", "");
  const std::string msg = error();
  EXPECT_THAT(msg, HasSubstr("can.joints: no entry for joint 'RH_KFE'"));
}

TEST_F(LoadConfig, MissingGainForAJointKind) {
  const int line = replace("kd: {HAA: 1.0, HFE: 1.0, KFE: 1.0}", "kd: {HAA: 1.0, HFE: 1.0}");
  const std::string msg = error();
  EXPECT_THAT(msg, HasSubstr(at(line)));
  EXPECT_THAT(msg, HasSubstr("gains.damping.kd: missing required key 'KFE'"));
}

// ---- cross-references -----------------------------------------------------------------------

TEST_F(LoadConfig, DuplicateNodeIdOnOneBus) {
  const int line = replace("LF_HFE: {bus: can0, node_id: 2}", "LF_HFE: {bus: can0, node_id: 1}");
  const std::string msg = error();
  EXPECT_THAT(msg, HasSubstr(at(line)));
  EXPECT_THAT(msg, HasSubstr("can.joints.LF_HFE.node_id: node id 1 is already used on bus 'can0' by joint LF_HAA"));
}

TEST_F(LoadConfig, SameNodeIdOnDifferentBusesIsFine) {
  // The default already uses 1, 2, 3 on every bus; the IMU may share an id with a drive
  // on another bus too.
  replace("imu: {bus: can0, node_id: 10}", "imu: {bus: can1, node_id: 10}");
  EXPECT_TRUE(load_config(write()).can.buses[1].has_imu);
}

TEST_F(LoadConfig, ImuNodeIdClashesWithADrive) {
  const int line = replace("imu: {bus: can0, node_id: 10}", "imu: {bus: can0, node_id: 3}");
  const std::string msg = error();
  EXPECT_THAT(msg, HasSubstr(at(line)));
  EXPECT_THAT(msg, HasSubstr("can.imu.node_id: node id 3 is already used on bus 'can0' by joint LF_KFE"));
}

TEST_F(LoadConfig, JointListedTwiceInJointOrder) {
  const int line = replace("joint_order: [LF_HAA, LF_HFE, LF_KFE,", "joint_order: [LF_HAA, LF_HFE, LF_HAA,");
  const std::string msg = error();
  EXPECT_THAT(msg, HasSubstr(at(line)));
  EXPECT_THAT(msg, HasSubstr("robot.joint_order[2]: joint 'LF_HAA' is listed twice (first as robot.joint_order[0])"));
}

TEST_F(LoadConfig, JointListedTwiceInCanJoints) {
  const int line = replace("    RF_HAA: {bus: can1, node_id: 1}\n",
                           "    RF_HAA: {bus: can1, node_id: 1}\n    RF_HAA: {bus: can1, node_id: 9}\n");
  const std::string msg = error();
  EXPECT_THAT(msg, HasSubstr(at(line + 1)));
  EXPECT_THAT(msg, HasSubstr("can.joints.RF_HAA: duplicate key (first at line " + std::to_string(line) + ")"));
}

TEST_F(LoadConfig, CanEntryForAJointNotInTheJointOrder) {
  const int line = replace("LF_HAA: {bus: can0, node_id: 1}", "LF_HAX: {bus: can0, node_id: 1}");
  const std::string msg = error();
  EXPECT_THAT(msg, HasSubstr(at(line)));
  EXPECT_THAT(msg, HasSubstr("can.joints.LF_HAX: joint 'LF_HAX' is not in robot.joint_order"));
}

TEST_F(LoadConfig, BusReferencedButNotDefined) {
  const int line = replace("RH_HFE: {bus: can3, node_id: 2}", "RH_HFE: {bus: can7, node_id: 2}");
  const std::string msg = error();
  EXPECT_THAT(msg, HasSubstr(at(line)));
  EXPECT_THAT(msg, HasSubstr("can.joints.RH_HFE.bus: bus 'can7' is not defined in can.buses"));
}

TEST_F(LoadConfig, JointNotInTheUrdf) {
  // Renamed everywhere in the YAML (order and CAN), so only the URDF check can catch it.
  int line = 0;
  const std::string from = "RH_KFE";
  for (auto pos = yaml_.find(from); pos != std::string::npos; pos = yaml_.find(from, pos)) {
    if (line == 0) line = 1 + static_cast<int>(std::count(yaml_.begin(), yaml_.begin() + pos, '\n'));
    yaml_.replace(pos, from.size(), "RHX_KFE");
    pos += 7;
  }
  const std::string msg = error();
  EXPECT_THAT(msg, HasSubstr(at(line)));
  EXPECT_THAT(msg, HasSubstr("robot.joint_order[11]: joint 'RHX_KFE' is not in the URDF"));
  EXPECT_THAT(msg, HasSubstr(urdf_file().string()));
}

TEST_F(LoadConfig, FixedUrdfJointInTheJointOrder) {
  // A fixed URDF joint with a joint-kind suffix the gains know (the URDF is edited).
  std::string urdf = read_text(urdf_file());
  const std::string from = "<joint name=\"LF_FOOT_FIXED\"";
  ASSERT_NE(urdf.find(from), std::string::npos);
  urdf.replace(urdf.find(from), from.size(), "<joint name=\"LF_FOOT_KFE\"");
  write_text(dir_ / "edited.urdf", urdf);
  replace("urdf: " + urdf_file().string(), "urdf: " + (dir_ / "edited.urdf").string());
  const int line = replace("RH_HFE, RH_KFE]", "RH_HFE, RH_KFE, LF_FOOT_KFE]");
  replace("    RH_KFE: {bus: can3, node_id: 3}\n",
          "    RH_KFE: {bus: can3, node_id: 3}\n    LF_FOOT_KFE: {bus: can3, node_id: 4}\n");
  const std::string msg = error();
  EXPECT_THAT(msg, HasSubstr(at(line)));
  EXPECT_THAT(msg, HasSubstr("robot.joint_order[12]: joint 'LF_FOOT_KFE' is fixed in the URDF"));
}

TEST_F(LoadConfig, MovableUrdfJointMissingFromTheJointOrder) {
  replace("RH_HFE, RH_KFE]", "RH_HFE]");
  replace("    RH_KFE: {bus: can3, node_id: 3}\n", "");
  const std::string msg = error();
  EXPECT_THAT(msg, HasSubstr("robot.joint_order[0]: the revolute joint 'RH_KFE' of the URDF"));
  EXPECT_THAT(msg, HasSubstr("is not in robot.joint_order"));
}

TEST_F(LoadConfig, LimitBeyondTheUrdf) {
  const int line = replace("torque: 40.0 ", "torque: 45.0 ");
  const std::string msg = error();
  EXPECT_THAT(msg, HasSubstr(at(line)));
  EXPECT_THAT(msg, HasSubstr("drives.limits.torque: 45 Nm for joint LF_HAA exceeds the effort limit 40 Nm"));
}

TEST_F(LoadConfig, PerJointOverrideBeyondTheUrdf) {
  const int line = replace("  joints: {}\n", "  joints:\n    RF_HFE: {position: {lower: -10, upper: 1}}\n");
  const std::string msg = error();
  EXPECT_THAT(msg, HasSubstr(at(line + 1)));
  EXPECT_THAT(msg, HasSubstr("drives.joints.RF_HFE.position.lower: -10 rad for joint RF_HFE is below the lower limit -9.42 rad"));
}

// ---- the URDF file --------------------------------------------------------------------------

TEST_F(LoadConfig, MissingUrdf) {
  const int line = replace("urdf: " + urdf_file().string(), "urdf: absent.urdf");
  const std::string msg = error();
  EXPECT_THAT(msg, HasSubstr(at(line)));
  EXPECT_THAT(msg, HasSubstr("robot.urdf: cannot load URDF '" + (dir_ / "absent.urdf").string() +
                             "': no such file"));
}

TEST_F(LoadConfig, InvalidUrdf) {
  std::string urdf = read_text(urdf_file());
  urdf.resize(urdf.size() / 2);  // cut in the middle: not well-formed XML
  write_text(dir_ / "broken.urdf", urdf);
  const int line = replace("urdf: " + urdf_file().string(), "urdf: broken.urdf");
  const std::string msg = error();
  EXPECT_THAT(msg, HasSubstr(at(line)));
  EXPECT_THAT(msg, HasSubstr("robot.urdf: cannot load URDF '" + (dir_ / "broken.urdf").string() + "': "));
}

TEST_F(LoadConfig, UrdfThatUrdfdomRejects) {
  // Well-formed XML, but a revolute joint without limits.
  write_text(dir_ / "nolimit.urdf",
             "<robot name=\"r\"><link name=\"a\"/><link name=\"b\"/>"
             "<joint name=\"j\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/>"
             "<axis xyz=\"0 1 0\"/></joint></robot>");
  replace("urdf: " + urdf_file().string(), "urdf: nolimit.urdf");
  const std::string msg = error();
  EXPECT_THAT(msg, HasSubstr("robot.urdf: cannot load URDF"));
  EXPECT_THAT(msg, HasSubstr("nolimit.urdf"));
  EXPECT_THAT(msg, HasSubstr("limit"));  // urdfdom's own reason, captured
}

}  // namespace
