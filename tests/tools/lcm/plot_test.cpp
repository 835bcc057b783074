// legd-plot, the real binary, on a small LCM log this test writes with lcm::LogFile
// (the format lcm-logger writes): FIGURE lines, CSV contents, a PNG where gnuplot is on
// PATH, one malformed message counted, bad input.

#include "child.hpp"
#include "encode.hpp"

#include <legd/lcm/defaults.hpp>
#include <legd_msgs/joint_command_t.hpp>
#include <legd_msgs/loop_timing_t.hpp>
#include <legd_msgs/robot_info_t.hpp>
#include <legd_msgs/robot_state_t.hpp>

#include <lcm/lcm-cpp.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace legd::lcm_tools::testing;
namespace ch = legd::msgs::channel;
namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;

constexpr int kJoints = 12;
constexpr int kTicks = 400;
constexpr std::int64_t kStartUs = 1'000'000'000;
constexpr std::int64_t kPeriodUs = 2500;  // 400 Hz

class LegdPlot : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("legd_plot_test_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    log_ = dir_ / "run.lcm";
  }
  void TearDown() override { fs::remove_all(dir_); }

  template <class Message>
  static void write(lcm::LogFile& log, const char* channel, const Message& m) {
    write_bytes(log, channel, m.utime, encode(m));
  }
  static void write_bytes(lcm::LogFile& log, const char* channel, std::int64_t utime,
                          std::vector<std::uint8_t> bytes) {
    lcm::LogEvent event{};
    event.timestamp = utime;
    event.channel = channel;
    event.datalen = static_cast<std::int32_t>(bytes.size());
    event.data = bytes.data();
    ASSERT_EQ(log.writeEvent(&event), 0);
  }

  /// 1 s at 400 Hz: state and command per tick, a timing message after 0.5 s and 1 s,
  /// a robot_info_t (not plotted) and one malformed robot_state_t.
  void write_log() {
    lcm::LogFile log(log_.string(), "w");
    ASSERT_TRUE(log.good());
    legd_msgs::robot_info_t info{};
    info.utime = kStartUs;
    info.robot_name = "anymal_c";
    ASSERT_NO_FATAL_FAILURE(write(log, ch::kRobotInfo, info));
    for (int i = 0; i < kTicks; ++i) {
      const std::int64_t utime = kStartUs + i * kPeriodUs;
      legd_msgs::robot_state_t state{};
      state.utime = utime;
      state.tick = i;
      state.daemon_mode = 3;
      state.base_valid = 1;
      state.num_joints = kJoints;
      state.q.assign(kJoints, 0.0);
      state.dq.assign(kJoints, 0.0);
      state.tau.resize(kJoints);
      for (int j = 0; j < kJoints; ++j) state.tau[static_cast<std::size_t>(j)] = j + 0.01 * i;
      state.temperature.assign(kJoints, 40.0F);
      state.joint_status.assign(kJoints, 1);
      state.joint_reply_age_us.assign(kJoints, 100);
      state.base_position[2] = 0.5 + 0.0001 * i;
      state.base_linear_velocity[0] = 0.25;
      ASSERT_NO_FATAL_FAILURE(write(log, ch::kState, state));

      legd_msgs::joint_command_t command{};
      command.utime = utime;
      command.tick = i;
      command.num_joints = kJoints;
      command.mode.assign(kJoints, legd_msgs::joint_command_t::MODE_JOINT_IMPEDANCE);
      command.tau.assign(kJoints, -1.5);
      command.q = command.dq = command.kd = std::vector<double>(kJoints, 0.0);
      command.kp.assign(kJoints, 80.0);
      ASSERT_NO_FATAL_FAILURE(write(log, ch::kCommand, command));

      if (i == kTicks / 2 - 1 || i == kTicks - 1) {
        legd_msgs::loop_timing_t timing{};
        timing.utime = utime;
        timing.first_tick = i + 1 - kTicks / 2;
        timing.window_ticks = kTicks / 2;
        timing.period_target_us = 2500;
        timing.wakeup_latency_p99_us = 380.0F;
        timing.tick_duration_p99_us = i < kTicks / 2 ? 90.0F : 110.0F;
        timing.overrun_count = 1;
        ASSERT_NO_FATAL_FAILURE(write(log, ch::kTiming, timing));
      }
      if (i == 10) {
        ASSERT_NO_FATAL_FAILURE(
            write_bytes(log, ch::kState, utime, std::vector<std::uint8_t>(30, 0xee)));
      }
    }
  }

  static std::vector<std::string> lines_of(const fs::path& path) {
    std::ifstream in(path);
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
  }
  static std::vector<std::string> cells(const std::string& line) {
    std::vector<std::string> out;
    std::stringstream in(line);
    for (std::string cell; std::getline(in, cell, ',');) out.push_back(cell);
    return out;
  }

  fs::path dir_;
  fs::path log_;
};

TEST_F(LegdPlot, FiguresAndCsvOfALog) {
  ASSERT_NO_FATAL_FAILURE(write_log());
  const auto r = run_tool(LEGD_PLOT_EXE, {"--no-png", log_.string()});
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("FIGURE log.events 804 count\n"));  // 400 + 400 + 2 + 1 + 1
  EXPECT_THAT(r.out, HasSubstr("FIGURE log.state.messages 400 count\n"));
  EXPECT_THAT(r.out, HasSubstr("FIGURE log.state.rate 400.0 Hz\n"));
  EXPECT_THAT(r.out, HasSubstr("FIGURE log.command.messages 400 count\n"));
  EXPECT_THAT(r.out, HasSubstr("FIGURE log.command.rate 400.0 Hz\n"));
  EXPECT_THAT(r.out, HasSubstr("FIGURE log.timing.messages 2 count\n"));
  EXPECT_THAT(r.out, HasSubstr("FIGURE log.decode_failures 1 count\n"));

  // By default the files go next to the log, named after it (run.lcm: run.*).
  const auto state = lines_of(dir_ / "run.state.csv");
  ASSERT_EQ(state.size(), 1U + kTicks);
  EXPECT_THAT(state[0], StartsWith("t_s,utime_us,tick,daemon_mode,base_valid,base_x,base_y,base_z,"
                                   "base_qw,base_qx,base_qy,base_qz,base_vx,base_vy,base_vz,"
                                   "base_wx,base_wy,base_wz,q_0,"));
  const auto header = cells(state[0]);
  ASSERT_EQ(header.size(), 18U + 3U * kJoints);
  EXPECT_EQ(header.back(), "tau_11");
  const auto row = cells(state[101]);  // tick 100
  ASSERT_EQ(row.size(), header.size());
  EXPECT_EQ(row[0], "0.250000");  // t_s from the first message
  EXPECT_EQ(row[1], std::to_string(kStartUs + 100 * kPeriodUs));
  EXPECT_EQ(row[2], "100");
  EXPECT_DOUBLE_EQ(std::stod(row[7]), 0.51);                 // base_z
  EXPECT_DOUBLE_EQ(std::stod(row[12]), 0.25);                // base_vx
  EXPECT_DOUBLE_EQ(std::stod(row.back()), 11 + 0.01 * 100);  // tau_11

  const auto command = lines_of(dir_ / "run.command.csv");
  ASSERT_EQ(command.size(), 1U + kTicks);
  const auto command_header = cells(command[0]);
  ASSERT_EQ(command_header.size(), 3U + 6U * kJoints);
  EXPECT_EQ(command_header[3], "mode_0");
  const auto command_row = cells(command[1]);
  EXPECT_EQ(command_row[3], "4");               // MODE_JOINT_IMPEDANCE
  EXPECT_EQ(command_row[3 + kJoints], "-1.5");  // tau_0

  const auto timing = lines_of(dir_ / "run.timing.csv");
  ASSERT_EQ(timing.size(), 3U);
  EXPECT_EQ(timing[0],
            "t_s,utime_us,first_tick,window_ticks,period_target_us,period_mean_us,period_min_us,"
            "period_max_us,tick_duration_mean_us,tick_duration_p99_us,tick_duration_max_us,"
            "wakeup_latency_mean_us,wakeup_latency_p50_us,wakeup_latency_p90_us,"
            "wakeup_latency_p99_us,wakeup_latency_p999_us,wakeup_latency_max_us,overrun_count,"
            "missed_periods");
  EXPECT_EQ(timing[2], "0.997500," + std::to_string(kStartUs + (kTicks - 1) * kPeriodUs) +
                           ",200,200,2500,0,0,0,0,110,0,0,0,0,380,0,0,1,0");
  EXPECT_FALSE(fs::exists(dir_ / "run.png"));
}

TEST_F(LegdPlot, PngWhereGnuplotIsOnPath) {
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "gnuplot is not on PATH (Debian gnuplot-nox)";
  }
  ASSERT_NO_FATAL_FAILURE(write_log());
  const auto out_dir = dir_ / "out";
  const auto r = run_tool(LEGD_PLOT_EXE, {"--output-dir", out_dir.string(), log_.string()},
                          std::chrono::seconds(60));
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  const fs::path png = out_dir / "run.png";
  ASSERT_TRUE(fs::exists(png)) << r.out << r.err;
  std::ifstream in(png, std::ios::binary);
  char magic[8] = {};
  in.read(magic, sizeof magic);
  EXPECT_EQ(std::string(magic, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_GT(fs::file_size(png), 10'000U);  // four panels, not an empty image
  EXPECT_THAT(r.out, HasSubstr("wrote " + png.string()));
}

TEST_F(LegdPlot, BadInput) {
  const auto missing = run_tool(LEGD_PLOT_EXE, {(dir_ / "nope.lcm").string()});
  EXPECT_EQ(missing.status, 2);  // a file named on the command line that does not exist
  EXPECT_THAT(missing.err, HasSubstr("no such file"));
  const auto none = run_tool(LEGD_PLOT_EXE, {});
  EXPECT_EQ(none.status, 2);
  EXPECT_THAT(none.err, HasSubstr("LOG is required"));
  { std::ofstream(dir_ / "text.lcm") << "not an LCM log\n"; }
  const auto text = run_tool(LEGD_PLOT_EXE, {"--no-png", (dir_ / "text.lcm").string()});
  EXPECT_EQ(text.status, 1);  // the log is bad: a failure, not a usage error
  EXPECT_THAT(text.err, HasSubstr("no LCM events in"));
}

}  // namespace
