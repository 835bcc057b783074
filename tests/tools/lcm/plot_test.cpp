// legd-plot, the real binary, on a small LCM log this test writes with lcm::LogFile
// (the format lcm-logger writes): robot time on every axis (the log's utime runs three
// times slower, as in a lock-step run), the joints' and feet's names, the mode phases,
// commanded and estimated velocity, contacts; a PNG where gnuplot is on PATH; one
// malformed message counted; truncated, corrupt and hostile logs refused with exit 1.

#include "child.hpp"
#include "encode.hpp"

#include <legd/lcm/defaults.hpp>
#include <legd_msgs/controller_status_t.hpp>
#include <legd_msgs/joint_command_t.hpp>
#include <legd_msgs/loop_timing_t.hpp>
#include <legd_msgs/mode_command_t.hpp>
#include <legd_msgs/robot_info_t.hpp>
#include <legd_msgs/robot_state_t.hpp>

#include <lcm/lcm-cpp.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <iterator>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace legd::lcm_tools::testing;
namespace ch = legd::msgs::channel;
namespace fs = std::filesystem;
using ::testing::ContainsRegex;
using ::testing::HasSubstr;
using ::testing::StartsWith;

constexpr int kJoints = 12;
constexpr int kTicks = 400;
constexpr int kFirstTick = 1000;  // robot time 2.5 s at the first message
constexpr std::int64_t kStartUs = 1'000'000'000;
constexpr std::int64_t kUtimePerTickUs = 7500;  // a lock-step run: 3 x slower than 400 Hz
const char* const kJointNames[kJoints] = {"LF_HAA", "LF_HFE", "LF_KFE", "RF_HAA", "RF_HFE", "RF_KFE",
                                          "LH_HAA", "LH_HFE", "LH_KFE", "RH_HAA", "RH_HFE", "RH_KFE"};

class LegdPlot : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("legd_plot_test_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    log_ = dir_ / "run.lcm";
  }
  void TearDown() override {
    if (std::getenv("LEGD_TEST_KEEP") == nullptr) fs::remove_all(dir_);
  }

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

  /// 1 s of robot time at 400 Hz (3 s of utime): state, command and (every 40th tick)
  /// controller status per tick, DAMPING for 100 ticks, STAND_UP 100, CONTROL 200; the
  /// base heads +90 deg and moves +0.25 m/s along world y (forward in its heading);
  /// walking commands of 0.2 m/s at 20 Hz from tick 1200 to 1300, then none; a timing
  /// message after 0.5 s and 1 s; a robot_info_t with the names; one malformed state.
  void write_log(const fs::path& path) {
    lcm::LogFile log(path.string(), "w");
    ASSERT_TRUE(log.good());
    legd_msgs::robot_info_t info{};
    info.utime = kStartUs;
    info.robot_name = "anymal_c";
    info.num_joints = kJoints;
    info.joint_names.assign(std::begin(kJointNames), std::end(kJointNames));
    info.foot_names[0] = "LF";
    info.foot_names[1] = "RF";
    info.foot_names[2] = "LH";
    info.foot_names[3] = "RH";
    ASSERT_NO_FATAL_FAILURE(write(log, ch::kRobotInfo, info));
    for (int i = 0; i < kTicks; ++i) {
      const std::int64_t tick = kFirstTick + i;
      const std::int64_t utime = kStartUs + i * kUtimePerTickUs;
      legd_msgs::robot_state_t state{};
      state.utime = utime;
      state.tick = tick;
      state.daemon_mode = i < 100 ? 1 : i < 200 ? 2 : 3;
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
      state.base_orientation[0] = std::sqrt(0.5);  // yaw +90 deg about world z
      state.base_orientation[3] = std::sqrt(0.5);
      state.base_linear_velocity[1] = 0.25;
      state.base_angular_velocity[2] = 0.1;
      for (std::size_t f = 0; f < 4; ++f) state.foot_contact[f] = (i / 50 + static_cast<int>(f)) % 2 == 0;
      ASSERT_NO_FATAL_FAILURE(write(log, ch::kState, state));

      legd_msgs::joint_command_t command{};
      command.utime = utime;
      command.tick = tick;
      command.num_joints = kJoints;
      command.mode.assign(kJoints, legd_msgs::joint_command_t::MODE_JOINT_IMPEDANCE);
      command.tau.assign(kJoints, -1.5);
      command.q = command.dq = command.kd = std::vector<double>(kJoints, 0.0);
      command.kp.assign(kJoints, 80.0);
      ASSERT_NO_FATAL_FAILURE(write(log, ch::kCommand, command));

      if (i % 40 == 0) {
        legd_msgs::controller_status_t status{};
        status.utime = utime;
        status.tick = tick;
        for (std::size_t f = 0; f < 4; ++f) {
          status.contact_state[f] = f == 1 ? legd_msgs::controller_status_t::CONTACT_SWING
                                           : legd_msgs::controller_status_t::CONTACT_STANCE;
        }
        ASSERT_NO_FATAL_FAILURE(write(log, ch::kStatus, status));
      }
      // legd-ctl walk: 20 Hz by the wall clock, i.e. every 6.67 ticks here, with a pause of
      // 40 ticks (0.3 s of the clock, more than the daemon's command timeout) in the middle.
      if (tick >= 1200 && tick < 1300 && !(tick >= 1240 && tick < 1280) &&
          (i * kUtimePerTickUs) % 50'000 < kUtimePerTickUs) {
        legd_msgs::mode_command_t walk{};
        walk.utime = utime + 100;  // sent just after this state was sampled
        walk.requested_mode = legd_msgs::mode_command_t::MODE_CONTROL;
        walk.vx = 0.2;
        ASSERT_NO_FATAL_FAILURE(write(log, ch::kMode, walk));
      }
      if (i == kTicks / 2 - 1 || i == kTicks - 1) {
        legd_msgs::loop_timing_t timing{};
        timing.utime = utime;
        timing.first_tick = tick + 1 - kTicks / 2;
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
  void write_log() { write_log(log_); }

  std::vector<char> log_bytes() const {
    std::ifstream in(log_, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
  }
  fs::path write_file(const std::string& name, const std::vector<char>& bytes) const {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return p;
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

TEST_F(LegdPlot, FiguresAndCsvOfALogOverRobotTime) {
  ASSERT_NO_FATAL_FAILURE(write_log());
  const auto r = run_tool(LEGD_PLOT_EXE, {"--no-png", log_.string()});
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("FIGURE log.state.messages 400 count\n"));
  // By robot time (ticks), not by utime, which ran 3 x slower here.
  EXPECT_THAT(r.out, HasSubstr("FIGURE log.state.rate 400.0 Hz\n"));
  EXPECT_THAT(r.out, HasSubstr("FIGURE log.command.messages 400 count\n"));
  EXPECT_THAT(r.out, HasSubstr("FIGURE log.status.messages 10 count\n"));
  EXPECT_THAT(r.out, HasSubstr("FIGURE log.timing.messages 2 count\n"));
  EXPECT_THAT(r.out, HasSubstr("FIGURE log.decode_failures 1 count\n"));
  EXPECT_THAT(r.out, HasSubstr("FIGURE log.period 0.002500 s\n"));  // loop_timing_t's
  EXPECT_THAT(r.out, HasSubstr("FIGURE log.robot_time 0.998 s\n"));
  EXPECT_THAT(r.out, HasSubstr("FIGURE log.mode.DAMPING 0.250 s\n"));
  EXPECT_THAT(r.out, HasSubstr("FIGURE log.mode.STAND_UP 0.250 s\n"));
  EXPECT_THAT(r.out, ContainsRegex("FIGURE log.mode.CONTROL 0.49[78] s\n"));  // 199 ticks

  // By default the files go next to the log, named after it (run.lcm: run.*).
  const auto state = lines_of(dir_ / "run.state.csv");
  ASSERT_EQ(state.size(), 1U + kTicks);
  EXPECT_THAT(state[0], StartsWith("t_s,utime_us,tick,daemon_mode,base_valid,base_x,base_y,base_z,"
                                   "base_qw,base_qx,base_qy,base_qz,base_vx,base_vy,base_vz,"
                                   "base_wx,base_wy,base_wz,base_vx_h,base_vy_h,base_wz_w,"
                                   "contact_LF,contact_RF,contact_LH,contact_RH,q_LF_HAA,"));
  const auto header = cells(state[0]);
  ASSERT_EQ(header.size(), 25U + 3U * kJoints);
  EXPECT_EQ(header.back(), "tau_RH_KFE");
  const auto row = cells(state[101]);  // tick 1100
  ASSERT_EQ(row.size(), header.size());
  EXPECT_EQ(row[0], "2.750000");  // robot time: tick x 2.5 ms
  EXPECT_EQ(row[1], std::to_string(kStartUs + 100 * kUtimePerTickUs));
  EXPECT_EQ(row[2], "1100");
  EXPECT_EQ(row[3], "2");                                     // STAND_UP
  EXPECT_DOUBLE_EQ(std::stod(row[7]), 0.51);                  // base_z
  EXPECT_NEAR(std::stod(row[18]), 0.25, 1e-9);                // base_vx_h: forward in the heading
  EXPECT_NEAR(std::stod(row[19]), 0.0, 1e-9);                 // base_vy_h
  EXPECT_NEAR(std::stod(row[20]), 0.1, 1e-9);                 // base_wz_w
  EXPECT_EQ(row[21], "1");                                    // contact_LF at i = 100
  EXPECT_EQ(row[22], "0");                                    // contact_RF
  EXPECT_DOUBLE_EQ(std::stod(row.back()), 11 + 0.01 * 100);  // tau_RH_KFE

  const auto command = lines_of(dir_ / "run.command.csv");
  ASSERT_EQ(command.size(), 1U + kTicks);
  const auto command_header = cells(command[0]);
  ASSERT_EQ(command_header.size(), 3U + 6U * kJoints);
  EXPECT_EQ(command_header[3], "mode_LF_HAA");
  const auto command_row = cells(command[1]);
  EXPECT_EQ(command_row[0], "2.500000");
  EXPECT_EQ(command_row[3], "4");               // MODE_JOINT_IMPEDANCE
  EXPECT_EQ(command_row[3 + kJoints], "-1.5");  // tau_LF_HAA

  const auto status = lines_of(dir_ / "run.status.csv");
  ASSERT_EQ(status.size(), 11U);
  EXPECT_EQ(status[0], "t_s,utime_us,tick,qp_status,qp_iterations,plan_LF,plan_RF,plan_LH,plan_RH,time_total_us");
  EXPECT_THAT(status[2], StartsWith("2.600000,"));
  EXPECT_THAT(cells(status[2])[5], "1");
  EXPECT_THAT(cells(status[2])[6], "0");

  // The walking command at robot time (the tick sampled just before it), held by steps,
  // then a drop to zero one command timeout (0.25 s) after the last.
  const auto request = lines_of(dir_ / "run.request.csv");
  ASSERT_GE(request.size(), 3U);
  EXPECT_EQ(request[0], "t_s,utime_us,requested_mode,vx,vy,yaw_rate");
  const auto first = cells(request[1]);
  EXPECT_NEAR(std::stod(first[0]), 3.0, 0.02);  // tick 1200
  EXPECT_EQ(first[2], "3");
  EXPECT_EQ(first[3], "0.2");
  const auto last = cells(request.back());
  EXPECT_NEAR(std::stod(last[0]), 3.25 + 0.25, 0.02);  // the last command near tick 1300, + 0.25 s
  EXPECT_EQ(last[3], "0");
  // The pause: a zero where the daemon's timeout struck, 0.25 s of its clock after the
  // command before the pause (about 33 ticks here, not 0.25 s of robot time), and the
  // rows in robot-time order (a step plot of them must not run backwards).
  int pause_zeros = 0;
  for (std::size_t k = 2; k + 1 < request.size(); ++k) {
    const auto cell = cells(request[k]);
    EXPECT_LE(std::stod(cells(request[k - 1])[0]), std::stod(cell[0])) << request[k];
    if (cell[3] == "0") {
      ++pause_zeros;
      EXPECT_NEAR(std::stod(cell[0]), 3.085 + 33 * 0.0025, 0.005) << request[k];  // tick 1234 + 33
    }
  }
  EXPECT_EQ(pause_zeros, 1);

  const auto timing = lines_of(dir_ / "run.timing.csv");
  ASSERT_EQ(timing.size(), 3U);
  EXPECT_EQ(timing[0],
            "t_s,utime_us,first_tick,window_ticks,period_target_us,period_mean_us,period_min_us,"
            "period_max_us,tick_duration_mean_us,tick_duration_p99_us,tick_duration_max_us,"
            "wakeup_latency_mean_us,wakeup_latency_p50_us,wakeup_latency_p90_us,"
            "wakeup_latency_p99_us,wakeup_latency_p999_us,wakeup_latency_max_us,overrun_count,"
            "missed_periods");
  EXPECT_EQ(timing[2], "3.000000," + std::to_string(kStartUs + (kTicks - 1) * kUtimePerTickUs) +
                           ",1200,200,2500,0,0,0,0,110,0,0,0,0,380,0,0,1,0");
  EXPECT_FALSE(fs::exists(dir_ / "run.png"));
}

TEST_F(LegdPlot, RateGivenOnTheCommandLineWins) {
  ASSERT_NO_FATAL_FAILURE(write_log());
  const auto r = run_tool(LEGD_PLOT_EXE, {"--no-png", "--rate", "200", log_.string()});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("FIGURE log.period 0.005000 s\n"));
  EXPECT_THAT(r.out, HasSubstr("FIGURE log.state.rate 200.0 Hz\n"));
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
  EXPECT_GT(fs::file_size(png), 30'000U);  // nine panels, not an empty image
  EXPECT_THAT(r.out, HasSubstr("wrote " + png.string()));
  std::ifstream script_in(out_dir / "run.gnuplot");
  const std::string script{std::istreambuf_iterator<char>(script_in), {}};
  // Robot time on the x axis, the three mode phases shaded, a panel per leg with the
  // joints' names, commanded and estimated velocity, contacts planned and estimated.
  EXPECT_THAT(script, HasSubstr("set xlabel 'robot time [s]'"));
  EXPECT_THAT(script, HasSubstr("set object 1 rect from 2.5000, graph 0 to 2.7500, graph 1"));
  EXPECT_THAT(script, HasSubstr("set object 3 rect from 3.0000, graph 0 to 3.4975, graph 1"));
  EXPECT_THAT(script, HasSubstr("'CONTROL' at 3.2488"));
  for (const char* leg : {"LF torque", "RF torque", "LH torque", "RH torque"}) EXPECT_THAT(script, HasSubstr(leg));
  EXPECT_THAT(script, HasSubstr("'tau_RH_KFE' with lines title 'RH_KFE'"));
  EXPECT_THAT(script, HasSubstr("title 'vx command'"));
  EXPECT_THAT(script, HasSubstr("title 'vx estimate'"));
  EXPECT_THAT(script, HasSubstr("column('plan_LH')"));
  EXPECT_THAT(script, HasSubstr("column('contact_LH')"));
}

TEST_F(LegdPlot, BadInput) {
  const auto missing = run_tool(LEGD_PLOT_EXE, {(dir_ / "nope.lcm").string()});
  EXPECT_EQ(missing.status, 2);  // a file named on the command line that does not exist
  EXPECT_THAT(missing.err, HasSubstr("no such file"));
  const auto none = run_tool(LEGD_PLOT_EXE, {});
  EXPECT_EQ(none.status, 2);
  EXPECT_THAT(none.err, HasSubstr("LOG is required"));
  { std::ofstream(dir_ / "text.lcm") << "not an LCM log, but long enough for a header\n"; }
  const auto text = run_tool(LEGD_PLOT_EXE, {"--no-png", (dir_ / "text.lcm").string()});
  EXPECT_EQ(text.status, 1);  // the log is bad: a failure, not a usage error
  EXPECT_THAT(text.err, HasSubstr("event 1 at byte 0: bad magic"));
  EXPECT_THAT(text.err, HasSubstr("not an LCM log"));
  { std::ofstream(dir_ / "empty.lcm"); }
  const auto empty = run_tool(LEGD_PLOT_EXE, {"--no-png", (dir_ / "empty.lcm").string()});
  EXPECT_EQ(empty.status, 1);
  EXPECT_THAT(empty.err, HasSubstr("no LCM events in"));
}

// liblcm's own reader segfaults on a data length of 0x7fffffff; legd-plot reads with the
// bounded reader: an error naming the event and exit 1, for every kind of damage.
TEST_F(LegdPlot, TruncatedCorruptAndHostileLogsAreErrorsNotCrashes) {
  ASSERT_NO_FATAL_FAILURE(write_log());
  const auto bytes = log_bytes();
  // The second event (the first robot_state_t) starts after the robot_info_t.
  std::size_t second = 0;
  {
    const auto b = [&](std::size_t i) { return static_cast<std::uint8_t>(bytes[i]); };
    const std::size_t channel = (b(20) << 24) | (b(21) << 16) | (b(22) << 8) | b(23);
    const std::size_t data = (b(24) << 24) | (b(25) << 16) | (b(26) << 8) | b(27);
    second = 28 + channel + data;
  }
  auto hostile = bytes;
  hostile[second + 24] = 0x7f;
  hostile[second + 25] = hostile[second + 26] = hostile[second + 27] = static_cast<char>(0xff);
  auto truncated = bytes;
  truncated.resize(bytes.size() - 7);
  auto corrupt = bytes;
  corrupt[second + 1] = 0;  // its magic
  const std::pair<std::string, std::string> cases[] = {
      {write_file("hostile.lcm", hostile).string(),
       "event 2 at byte " + std::to_string(second) + ": channel length 10 and data length 2147483647"},
      {write_file("truncated.lcm", truncated).string(), "(truncated or corrupt)"},
      {write_file("corrupt.lcm", corrupt).string(), "event 2 at byte " + std::to_string(second) + ": bad magic"},
  };
  for (const auto& [file, message] : cases) {
    const auto r = run_tool(LEGD_PLOT_EXE, {"--no-png", file});
    EXPECT_EQ(r.status, 1) << file << ": " << r.err;  // not 139 (SIGSEGV)
    EXPECT_THAT(r.err, HasSubstr("legd-plot: error: " + file));
    EXPECT_THAT(r.err, HasSubstr(message));
  }
}

}  // namespace
