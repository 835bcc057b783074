// The simulated robot, the recorder and the replayers over real SocketCAN (vcan0..vcan3,
// one bus per leg as config/legd.yaml), under tools/vcan-run: one guest boot for all of:
//   - a host (RobotInterface over SocketCanBus, recorded in-process) syncs the simulated
//     robot (SimCanRobot in a thread of this process) for 1200 ticks (3 s of robot time):
//     every reply decodes, joint impedance moves the joints to a new posture, bad command
//     frames are counted by the drives, a corrupted reply by the host, silence damps;
//   - the recorder's log (candump format) replays through can-utils' canplayer and every
//     frame arrives on the right interface, byte for byte, also as legd-can-record
//     records it; log2asc reads it;
//   - our replayer (in-process, and the legd-can-replay CLI) answers a fresh host, which
//     sees exactly the recorded replies tick by tick;
//   - legd-sim (the CLI) serves a host and prints its FIGURE lines.
// Functional checks only, nothing timed (docs/testing.md).
#include <poll.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "legd/canlog/log_format.hpp"
#include "legd/canlog/recorder.hpp"
#include "legd/canlog/replayer.hpp"
#include "legd/config/config.hpp"
#include "legd/drivers/protocol/crc16.hpp"
#include "legd/drivers/robot_interface.hpp"
#include "legd/drivers/socket_can_bus.hpp"
#include "legd/sim/sim_robot.hpp"
#include "legd/sim_can/sim_can_robot.hpp"
#include "legd/testing/paths.hpp"

#ifndef LEGD_SIM_EXE
#define LEGD_SIM_EXE "legd-sim"
#endif
#ifndef LEGD_CAN_RECORD_EXE
#define LEGD_CAN_RECORD_EXE "legd-can-record"
#endif
#ifndef LEGD_CAN_REPLAY_EXE
#define LEGD_CAN_REPLAY_EXE "legd-can-replay"
#endif

namespace legd::sim_can {
namespace {

namespace protocol = drivers::protocol;
using drivers::CanFrame;
using drivers::JointCommand;
using drivers::RejectReason;
using Clock = std::chrono::steady_clock;

constexpr std::size_t kBadJoint = 5;  // RF_KFE: can1 node 3, sends bad checksums
constexpr int kTicks = 800;
constexpr int kLogTicks = 100;        // the part of the log given to canplayer and the CLI

const config::Config& default_config() {
  static const config::Config config = config::load_config(testing::source_path("config/legd.yaml"));
  return config;
}

drivers::SocketCanOptions fd_options() {
  drivers::SocketCanOptions options;
  options.fd = true;
  options.receive_buffer_bytes = 1 << 20;
  return options;
}

std::vector<std::string> bus_names() {
  std::vector<std::string> names;
  for (const auto& bus : default_config().can.buses) names.push_back(bus.name);
  return names;
}

// The host's commands at tick t: joint impedance to a posture 0.3 rad from the lying one.
std::vector<JointCommand> commands_for(const sim::InitialState& lying) {
  std::vector<JointCommand> commands(12);
  for (std::size_t j = 0; j < commands.size(); ++j) {
    commands[j].mode = protocol::Mode::kJointImpedance;
    commands[j].arm = true;  // the drives start unarmed (docs/can-protocol.md, "Re-arm")
    commands[j].position = lying.q[j] + ((j % 2 == 0) ? 0.3 : -0.3);
    commands[j].kp = 150.0;
    commands[j].kd = 3.0;
  }
  return commands;
}

// A host: RobotInterface over SocketCanBus on vcan0..3, every frame recorded.
class Host {
 public:
  Host() : recorder_(100000) {
    for (std::size_t b = 0; b < default_config().can.buses.size(); ++b) {
      sockets_.emplace_back("vcan" + std::to_string(b), fd_options());
    }
    for (std::size_t b = 0; b < sockets_.size(); ++b) {
      recording_.push_back(std::make_unique<canlog::RecordingBus>(sockets_[b], recorder_, b));
      pointers_.push_back(recording_.back().get());
      fds_.push_back({sockets_[b].native_handle(), POLLIN, 0});
    }
    robot_ = std::make_unique<drivers::RobotInterface>(default_config(), pointers_);
  }

  // One tick: SYNC, collect until every reply of the tick is in (the bad joint's counted
  // as rejected) or a generous deadline; then the commands, if any. @return complete.
  bool tick(const std::vector<JointCommand>* commands, bool bad_joint = true) {
    robot_->begin_tick();
    const std::uint32_t tick = robot_->state().tick;
    const auto deadline = Clock::now() + std::chrono::seconds(5);
    bool complete = false;
    while (!complete && Clock::now() < deadline) {
      robot_->collect();
      complete = robot_->state().imu.age_ticks == 0;
      for (std::size_t j = 0; j < 12; ++j) {
        if (bad_joint && j == kBadJoint) continue;
        if (robot_->state().joints[j].age_ticks != 0) complete = false;
      }
      if (bad_joint && robot_->node_counters(1, 3).rejected_for(RejectReason::kBadChecksum) < tick) {
        complete = false;
      }
      if (!complete) ::poll(fds_.data(), fds_.size(), 1);
    }
    auto& got = received_.emplace_back();
    for (; seen_ < recorder_.frames().size(); ++seen_) {
      const canlog::RecordedFrame& f = recorder_.frames()[seen_];
      if (f.direction == canlog::Direction::kReceived) got.emplace_back(f.bus, f.frame);
    }
    states_.push_back(robot_->state());
    if (commands != nullptr) {
      EXPECT_TRUE(robot_->send_commands(*commands).ok());
    }
    return complete;
  }
  drivers::RobotInterface& robot() { return *robot_; }
  drivers::SocketCanBus& socket(std::size_t b) { return sockets_[b]; }
  const canlog::Recorder& recorder() const { return recorder_; }
  std::vector<std::vector<std::pair<std::uint16_t, CanFrame>>> received_;
  std::vector<drivers::RobotState> states_;

 private:
  std::vector<drivers::SocketCanBus> sockets_;
  canlog::Recorder recorder_;
  std::vector<std::unique_ptr<canlog::RecordingBus>> recording_;
  std::vector<drivers::CanBus*> pointers_;
  std::vector<pollfd> fds_;
  std::unique_ptr<drivers::RobotInterface> robot_;
  std::size_t seen_ = 0;
};

// Serves the devices' sockets from a thread with `serve(bus_index)` until stopped.
class DeviceThread {
 public:
  template <typename Serve>
  DeviceThread(std::vector<drivers::SocketCanBus>& sockets, Serve serve) {
    std::vector<pollfd> fds;
    for (auto& s : sockets) fds.push_back({s.native_handle(), POLLIN, 0});
    thread_ = std::thread([this, fds, serve]() mutable {
      while (!stop_.load()) {
        if (::poll(fds.data(), fds.size(), 1) > 0) serve();
      }
    });
  }
  ~DeviceThread() { stop(); }
  void stop() {
    stop_.store(true);
    if (thread_.joinable()) thread_.join();
  }

 private:
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

std::vector<drivers::SocketCanBus> device_sockets() {
  std::vector<drivers::SocketCanBus> sockets;
  for (std::size_t b = 0; b < default_config().can.buses.size(); ++b) {
    sockets.emplace_back("vcan" + std::to_string(b), fd_options());
  }
  return sockets;
}

void reseal(CanFrame& frame) {
  const std::uint16_t crc = protocol::frame_crc(frame.id, {frame.data.data(), frame.len - 2U});
  frame.data[frame.len - 2U] = static_cast<std::uint8_t>(crc & 0xFF);
  frame.data[frame.len - 1U] = static_cast<std::uint8_t>(crc >> 8);
}

// The recorded session with the simulated robot, run once.
struct Session {
  std::vector<std::vector<std::pair<std::uint16_t, CanFrame>>> received;
  std::vector<drivers::RobotState> states;
  std::vector<canlog::LogRecord> log;
  int complete_ticks = 0;
  int silent_ticks = 0;
  std::array<double, 12> target{};
  std::array<double, 12> reported{};
  std::array<double, 12> truth{};
  std::array<double, 12> start{};
  std::array<protocol::Mode, 12> mode_after_silence{};
  std::uint64_t host_bad_checksums = 0;
  std::uint64_t host_other_rejects = 0;
  DriveCounters injected;  // drive 0's counters
  std::uint64_t unknown_id = 0;
  SimCanCounters sim;
  drivers::BusCounters host_bus;
};

const Session& session() {
  static const Session s = [] {
    Session out;
    const config::Config& config = default_config();
    sim::SimRobot robot(sim::sim_config_from(config));
    robot.reset(robot.lying_state());
    const sim::InitialState lying = robot.lying_state();
    auto devices = device_sockets();
    std::vector<drivers::CanBus*> device_ptrs;
    for (auto& d : devices) device_ptrs.push_back(&d);
    SimCanRobot sim(config, robot, device_ptrs);
    NodeFaults corrupt;
    corrupt.corrupt = true;
    sim.set_drive_faults(kBadJoint, corrupt);

    Host host;
    const std::vector<JointCommand> commands = commands_for(lying);
    {
      DeviceThread thread(devices, [&] { sim.serve(); });
      for (int t = 1; t <= kTicks; ++t) {
        out.complete_ticks += host.tick(&commands) ? 1 : 0;
        if (t == kTicks / 2) {
          // Bad frames for drive 0 (can0 node 1), straight on the host's socket.
          const std::uint8_t last = host.robot().command_counter(0);
          protocol::DriveCommand c;
          c.counter = static_cast<std::uint8_t>(last + 1);
          c.mode = protocol::Mode::kDamping;
          CanFrame good;
          (void)protocol::encode_drive_command(c, 1, good);
          CanFrame bad_checksum = good;
          bad_checksum.data[2] ^= 0x01;
          CanFrame wrong_length = good;
          wrong_length.len = 16;
          reseal(wrong_length);
          CanFrame unknown_node = good;
          unknown_node.id = protocol::make_id(protocol::Function::kDriveCommand, 9);
          reseal(unknown_node);
          CanFrame stale = good;
          stale.data[0] = last;  // the counter just applied
          reseal(stale);
          const std::array<CanFrame, 4> bad{bad_checksum, wrong_length, unknown_node, stale};
          host.socket(0).send(bad);
        }
      }
      // Silence: no more commands; within the watchdog every drive damps.
      const std::uint32_t timeout = protocol::periods_in(config.drives.watchdog_timeout, config.loop.period());
      // Tick-exact timing is checked over in-memory buses (test_sim_can); here, with
      // threads and a kernel in between, allow one period more.
      for (std::uint32_t k = 0; k <= timeout + 1; ++k) {
        out.silent_ticks += host.tick(nullptr) ? 1 : 0;
      }
      thread.stop();
    }
    for (std::size_t j = 0; j < 12; ++j) {
      out.target[j] = commands[j].position;
      out.start[j] = lying.q[j];
      out.truth[j] = robot.truth().q[j];
      out.reported[j] = host.states_[kTicks - 1].joints[j].state.position;
      out.mode_after_silence[j] = host.robot().state().joints[j].state.mode;
    }
    out.host_bad_checksums = host.robot().rejected_total(RejectReason::kBadChecksum);
    for (std::size_t r = 0; r < drivers::kRejectReasonCount; ++r) {
      if (static_cast<RejectReason>(r) != RejectReason::kBadChecksum) {
        out.host_other_rejects += host.robot().rejected_total(static_cast<RejectReason>(r));
      }
    }
    out.injected = sim.drive_counters(0);
    out.unknown_id = sim.counters().unknown_id;
    out.sim = sim.counters();
    out.host_bus = host.socket(1).counters();
    out.received = host.received_;
    out.states = host.states_;
    out.log = host.recorder().records(bus_names());
    EXPECT_EQ(host.recorder().dropped(), 0u);
    return out;
  }();
  return s;
}

TEST(SimCanVcan, HostSyncsTheSimulatedRobotAndEveryReplyDecodes) {
  const Session& s = session();
  EXPECT_EQ(s.complete_ticks, kTicks);
  EXPECT_EQ(s.sim.ticks, static_cast<std::uint64_t>(kTicks + 10));
  EXPECT_EQ(s.sim.syncs_served, 4u * (kTicks + 10));
  // Commands moved the joints to the new posture (what the host reads, and the truth).
  for (std::size_t j = 0; j < 12; ++j) {
    if (j != kBadJoint) {
      EXPECT_NEAR(s.reported[j], s.target[j], 0.03) << j;
    }
    EXPECT_NEAR(s.truth[j], s.target[j], 0.03) << j;
    EXPECT_GT(std::abs(s.truth[j] - s.start[j]), 0.25) << j;
  }
  // Every good command but the last tick's (in flight when the silence began) was applied.
  EXPECT_EQ(s.sim.drives.applied, static_cast<std::uint64_t>(12 * kTicks));
  EXPECT_EQ(s.host_bus.rx_overflow, 0u);
  EXPECT_EQ(s.host_bus.tx_dropped, 0u);
}

TEST(SimCanVcan, BadFramesAreCountedOnBothSides) {
  const Session& s = session();
  // Drive side: the injected frames, by reason.
  EXPECT_EQ(s.injected.rejected(protocol::DecodeStatus::kBadChecksum), 1u);
  EXPECT_EQ(s.injected.rejected(protocol::DecodeStatus::kWrongLength), 1u);
  EXPECT_EQ(s.injected.stale, 1u);
  EXPECT_EQ(s.unknown_id, 1u);
  // Host side: the corrupted drive, every tick, and nothing else.
  EXPECT_EQ(s.host_bad_checksums, static_cast<std::uint64_t>(kTicks + 10));
  EXPECT_EQ(s.host_other_rejects, 0u);
  EXPECT_EQ(s.sim.replies_corrupted, static_cast<std::uint64_t>(kTicks + 10));
}

TEST(SimCanVcan, SilencedDrivesDampWithinTheirWatchdog) {
  const Session& s = session();
  EXPECT_EQ(s.silent_ticks, 10);
  for (std::size_t j = 0; j < 12; ++j) {
    if (j == kBadJoint) continue;
    EXPECT_EQ(s.mode_after_silence[j], protocol::Mode::kDamping) << j;
  }
}

std::string write_log_file(const std::string& name, int ticks) {
  // The first `ticks` ticks: records up to the (ticks + 1)-th SYNC on can0.
  const auto& log = session().log;
  std::vector<canlog::LogRecord> part;
  int syncs = 0;
  for (const auto& r : log) {
    if (r.interface == "can0" && r.frame.id == 0 && !r.frame.extended && ++syncs > ticks) break;
    part.push_back(r);
  }
  std::ofstream out(name);
  canlog::write_log(out, part);
  return name;
}

// Runs `command` with stderr into the pipe; returns once a line containing "ready" came.
std::FILE* start_child(const std::string& command) {
  std::FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return nullptr;
  char line[512];
  while (std::fgets(line, sizeof line, pipe) != nullptr) {
    if (std::string(line).find("ready") != std::string::npos) return pipe;
    std::fputs(line, stderr);
  }
  ::pclose(pipe);
  return nullptr;
}

std::string finish_child(std::FILE* pipe, int& status) {
  std::string output;
  char line[512];
  while (std::fgets(line, sizeof line, pipe) != nullptr) output += line;
  status = ::pclose(pipe);
  return output;
}

TEST(SimCanVcan, TheRecordersLogPlaysThroughCanplayer) {
  const std::string file = write_log_file("sim_can_vcan_canplayer.log", kLogTicks);
  std::ifstream in(file);
  const auto log = canlog::read_log(in);
  ASSERT_GT(log.size(), static_cast<std::size_t>(kLogTicks * 16));
  std::array<std::vector<CanFrame>, 4> expected;
  for (const auto& r : log) expected[static_cast<std::size_t>(r.interface[3] - '0')].push_back(r.frame);

  std::vector<drivers::SocketCanBus> listeners = device_sockets();
  // legd-can-record listens too, under the log's names.
  std::FILE* recorder = start_child(std::string(LEGD_CAN_RECORD_EXE) + " -o sim_can_vcan_recorded.log --count " +
                                    std::to_string(log.size()) + " --duration 120" +
                                    " --iface can0=vcan0 --iface can1=vcan1 --iface can2=vcan2 --iface can3=vcan3");
  ASSERT_NE(recorder, nullptr);
  std::atomic<int> status{-1};
  std::thread player([&] {
    status.store(std::system(("canplayer -I " + file + " vcan0=can0 vcan1=can1 vcan2=can2 vcan3=can3").c_str()));
  });
  std::array<std::vector<CanFrame>, 4> got;
  std::vector<pollfd> fds;
  for (auto& l : listeners) fds.push_back({l.native_handle(), POLLIN, 0});
  std::array<CanFrame, 64> batch;
  const auto deadline = Clock::now() + std::chrono::seconds(60);
  auto all_in = [&] {
    for (std::size_t b = 0; b < 4; ++b) {
      if (got[b].size() < expected[b].size()) return false;
    }
    return true;
  };
  while (!all_in() && Clock::now() < deadline) {
    if (::poll(fds.data(), fds.size(), 200) <= 0) continue;
    for (std::size_t b = 0; b < 4; ++b) {
      const std::size_t n = listeners[b].receive(batch);
      got[b].insert(got[b].end(), batch.begin(), batch.begin() + static_cast<std::ptrdiff_t>(n));
    }
  }
  player.join();
  EXPECT_EQ(status.load(), 0);
  for (std::size_t b = 0; b < 4; ++b) {
    EXPECT_EQ(got[b].size(), expected[b].size()) << b;
    EXPECT_TRUE(got[b] == expected[b]) << "vcan" << b << ": frames differ";
    EXPECT_EQ(listeners[b].counters().rx_overflow, 0u);
  }
  // legd-can-record wrote the same frames under the same names (its own timestamps).
  int record_status = -1;
  const std::string record_output = finish_child(recorder, record_status);
  EXPECT_EQ(record_status, 0) << record_output;
  EXPECT_NE(record_output.find("FIGURE canlog.record.frames " + std::to_string(log.size()) + " count\n"),
            std::string::npos) << record_output;
  std::ifstream recorded_in("sim_can_vcan_recorded.log");
  const auto recorded = canlog::read_log(recorded_in);
  std::array<std::vector<CanFrame>, 4> recorded_frames;
  for (const auto& r : recorded) {
    ASSERT_EQ(r.interface.substr(0, 3), "can");
    recorded_frames[static_cast<std::size_t>(r.interface[3] - '0')].push_back(r.frame);
  }
  for (std::size_t b = 0; b < 4; ++b) EXPECT_TRUE(recorded_frames[b] == expected[b]) << b;
  // log2asc (can-utils) converts it: one ASC line per frame.
  ASSERT_EQ(std::system(("log2asc -I " + file + " -O sim_can_vcan.asc can0 can1 can2 can3").c_str()), 0);
  std::ifstream asc("sim_can_vcan.asc");
  std::string line;
  std::size_t frame_lines = 0;
  while (std::getline(asc, line)) {
    if (line.find(" Rx ") != std::string::npos || line.find("CANFD") != std::string::npos) ++frame_lines;
  }
  EXPECT_EQ(frame_lines, log.size());
}

// Compares a replay host's ticks with the recorded session's.
void expect_same_as_recorded(const Host& host, int ticks) {
  const Session& s = session();
  ASSERT_GE(host.received_.size(), static_cast<std::size_t>(ticks));
  int frames_differ = 0;
  int states_differ = 0;
  // Per tick and bus, in order (how the buses' frames interleave depends on timing).
  const auto by_bus = [](std::vector<std::pair<std::uint16_t, CanFrame>> frames) {
    std::stable_sort(frames.begin(), frames.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    return frames;
  };
  for (int t = 0; t < ticks; ++t) {
    if (by_bus(host.received_[static_cast<std::size_t>(t)]) != by_bus(s.received[static_cast<std::size_t>(t)])) {
      ++frames_differ;
    }
    const auto& a = host.states_[static_cast<std::size_t>(t)];
    const auto& b = s.states[static_cast<std::size_t>(t)];
    bool same = a.imu.state == b.imu.state && a.imu.age_ticks == b.imu.age_ticks;
    for (std::size_t j = 0; j < 12; ++j) {
      same = same && a.joints[j].state == b.joints[j].state && a.joints[j].age_ticks == b.joints[j].age_ticks;
    }
    if (!same) ++states_differ;
  }
  EXPECT_EQ(frames_differ, 0);
  EXPECT_EQ(states_differ, 0);
}

TEST(SimCanVcan, OurReplayerAnswersWithTheRecordedRepliesByteForByte) {
  std::ostringstream text;
  canlog::write_log(text, session().log);
  std::istringstream in(text.str());
  canlog::ReplayScript script = canlog::make_script(canlog::read_log(in));
  auto devices = device_sockets();
  std::vector<drivers::CanBus*> device_ptrs;
  for (auto& d : devices) device_ptrs.push_back(&d);
  canlog::Replayer replayer(std::move(script), device_ptrs);
  Host host;
  const std::vector<JointCommand> commands = commands_for(sim::InitialState{});  // ignored by the replayer
  int complete = 0;
  {
    DeviceThread thread(devices, [&] { replayer.serve_all(); });
    for (int t = 1; t <= kTicks + 10; ++t) complete += host.tick(t <= kTicks ? &commands : nullptr) ? 1 : 0;
    thread.stop();
  }
  EXPECT_EQ(complete, kTicks + 10);
  expect_same_as_recorded(host, kTicks + 10);
  const canlog::ReplayReport r = replayer.report();
  EXPECT_EQ(r.syncs_answered, 4u * (kTicks + 10));
  EXPECT_TRUE(r.clean());
  EXPECT_EQ(host.robot().rejected_total(RejectReason::kBadChecksum), session().host_bad_checksums);
}

TEST(SimCanVcan, LegdCanReplayCliAnswersTheRecordedTicks) {
  const std::string file = write_log_file("sim_can_vcan_replay.log", kLogTicks);
  std::FILE* child = start_child(std::string(LEGD_CAN_REPLAY_EXE) +
                                 " --iface can0=vcan0 --iface can1=vcan1 --iface can2=vcan2"
                                 " --iface can3=vcan3 --exit-when-done --idle-exit 20 " + file);
  ASSERT_NE(child, nullptr);
  Host host;
  const std::vector<JointCommand> commands = commands_for(sim::InitialState{});
  int complete = 0;
  for (int t = 1; t <= kLogTicks; ++t) complete += host.tick(&commands) ? 1 : 0;
  int status = -1;
  const std::string output = finish_child(child, status);
  EXPECT_EQ(complete, kLogTicks);
  expect_same_as_recorded(host, kLogTicks);
  EXPECT_EQ(status, 0) << output;
  EXPECT_NE(output.find("FIGURE canlog.replay.syncs_answered 400 count\n"), std::string::npos) << output;
  EXPECT_NE(output.find("FIGURE canlog.replay.tick_mismatches 0 count\n"), std::string::npos) << output;
  std::printf("%s", output.c_str());
}

TEST(SimCanVcan, LegdSimCliServesAHostAndPrintsFigures) {
  std::FILE* child = start_child(std::string(LEGD_SIM_EXE) + " --config " +
                                 testing::source_path("config/legd.yaml").string() +
                                 " --iface-prefix vcan --start lying --seed 7 --ticks 200");
  ASSERT_NE(child, nullptr);
  Host host;
  const std::vector<JointCommand> commands = commands_for(sim::InitialState{});
  int complete = 0;
  for (int t = 1; t <= 200; ++t) complete += host.tick(&commands, /*bad_joint=*/false) ? 1 : 0;
  int status = -1;
  const std::string output = finish_child(child, status);
  EXPECT_EQ(complete, 200);
  EXPECT_EQ(status, 0) << output;
  EXPECT_NE(output.find("FIGURE sim_can.ticks 200\n"), std::string::npos) << output;
  EXPECT_NE(output.find("FIGURE sim_can.syncs_served 800\n"), std::string::npos) << output;
  // The commands of all 200 ticks (the last ones after the 200th SYNC) reached the drives.
  EXPECT_NE(output.find("FIGURE sim_can.commands_applied 2400\n"), std::string::npos) << output;
  EXPECT_NE(output.find("FIGURE sim_can.commands_rejected.bad_checksum 0\n"), std::string::npos) << output;
  std::printf("%s", output.c_str());
}

}  // namespace
}  // namespace legd::sim_can
