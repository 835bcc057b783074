// The replayer over in-memory buses: a session of the simulated robot (legd::sim_can) is
// recorded from the host's side, written and read back in candump's format, and
// replayed; a host syncing the replayer receives exactly the recorded replies, tick by
// tick, byte for byte, and ends in exactly the recorded states. The same comparison
// fails for a replay shifted by one tick (so it catches a replayer answering with the
// wrong tick). Matching by order and by tick number, and the mismatch report.
#include "legd/canlog/replayer.hpp"

#include <gtest/gtest.h>

#include <array>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "legd/canlog/log_format.hpp"
#include "legd/canlog/recorder.hpp"
#include "legd/config/config.hpp"
#include "legd/drivers/in_memory_bus.hpp"
#include "legd/drivers/protocol/messages.hpp"
#include "legd/drivers/robot_interface.hpp"
#include "legd/sim/sim_robot.hpp"
#include "legd/sim_can/sim_can_robot.hpp"
#include "legd/testing/paths.hpp"

namespace legd::canlog {
namespace {

namespace protocol = drivers::protocol;
using drivers::CanFrame;
using drivers::RejectReason;

constexpr int kTicks = 60;

const config::Config& default_config() {
  static const config::Config config = config::load_config(testing::source_path("config/legd.yaml"));
  return config;
}

std::vector<std::string> bus_names(const config::Config& config) {
  std::vector<std::string> names;
  for (const auto& bus : config.can.buses) names.push_back(bus.name);
  return names;
}

std::vector<drivers::JointCommand> commands_for(int tick) {
  std::vector<drivers::JointCommand> commands(12);
  for (std::size_t j = 0; j < commands.size(); ++j) {
    commands[j].mode = protocol::Mode::kJointImpedance;
    commands[j].arm = true;  // the drives start unarmed
    commands[j].position = 0.01 * tick;
    commands[j].kp = 50.0;
    commands[j].kd = 1.0;
  }
  return commands;
}

// What a host saw in one session: per tick, the frames it received (bus, bytes), and its
// state after collect().
struct Session {
  std::vector<std::vector<std::pair<std::uint16_t, CanFrame>>> received;  // per tick
  std::vector<drivers::RobotState> states;
  std::uint64_t bad_checksums = 0;
  std::uint64_t stale = 0;
  std::vector<LogRecord> log;  // everything, as the host's recorder wrote it
};

// Runs a host (RobotInterface over recording in-memory buses) for kTicks ticks; `serve`
// answers on the devices' ends between begin_tick() and collect().
template <typename Serve>
Session run_host(std::vector<drivers::InMemoryCanBus>& host, Serve serve) {
  const config::Config& config = default_config();
  Recorder recorder(100000);
  std::vector<std::unique_ptr<RecordingBus>> recording;
  std::vector<drivers::CanBus*> pointers;
  for (std::size_t b = 0; b < host.size(); ++b) {
    recording.push_back(std::make_unique<RecordingBus>(host[b], recorder, b));
    pointers.push_back(recording.back().get());
  }
  drivers::RobotInterface robot(config, pointers);
  Session session;
  std::size_t seen = 0;
  for (int t = 1; t <= kTicks; ++t) {
    robot.begin_tick();
    serve();
    robot.collect();
    auto& got = session.received.emplace_back();
    for (; seen < recorder.frames().size(); ++seen) {
      const RecordedFrame& f = recorder.frames()[seen];
      if (f.direction == Direction::kReceived) got.emplace_back(f.bus, f.frame);
    }
    session.states.push_back(robot.state());
    EXPECT_TRUE(robot.send_commands(commands_for(t)).ok());
  }
  session.bad_checksums = robot.rejected_total(RejectReason::kBadChecksum);
  session.stale = robot.rejected_total(RejectReason::kStaleCounter);
  session.log = recorder.records(bus_names(config));
  EXPECT_EQ(recorder.dropped(), 0u);
  return session;
}

std::pair<std::vector<drivers::InMemoryCanBus>, std::vector<drivers::InMemoryCanBus>> bus_pairs() {
  std::vector<drivers::InMemoryCanBus> host;
  std::vector<drivers::InMemoryCanBus> devices;
  for (std::size_t b = 0; b < default_config().can.buses.size(); ++b) {
    auto [h, d] = drivers::make_in_memory_bus_pair();
    host.push_back(std::move(h));
    devices.push_back(std::move(d));
  }
  return {std::move(host), std::move(devices)};
}

// A session of the simulated robot, with one drive sending bad checksums and one late.
const Session& recorded_session() {
  static const Session session = [] {
    const config::Config& config = default_config();
    sim::SimRobot robot(sim::sim_config_from(config));
    robot.reset(robot.standing_state());
    auto [host, devices] = bus_pairs();
    std::vector<drivers::CanBus*> device_ptrs;
    for (auto& d : devices) device_ptrs.push_back(&d);
    sim_can::SimCanRobot sim(config, robot, device_ptrs);
    sim_can::NodeFaults corrupt;
    corrupt.corrupt = true;
    sim.set_drive_faults(5, corrupt);
    sim_can::NodeFaults late;
    late.delay_ticks = 1;
    sim.set_drive_faults(7, late);
    return run_host(host, [&] { sim.serve(); });
  }();
  return session;
}

// Replays `script` to a fresh host; true if it saw exactly what the recorded host saw.
struct ReplayOutcome {
  bool same_frames = true;
  bool same_states = true;
  Session session;
  ReplayReport report;
};
ReplayOutcome replay(ReplayScript script, MatchBy match = MatchBy::kOrder) {
  auto [host, devices] = bus_pairs();
  std::vector<drivers::CanBus*> device_ptrs;
  for (auto& d : devices) device_ptrs.push_back(&d);
  Replayer replayer(std::move(script), device_ptrs, match);
  ReplayOutcome out;
  out.session = run_host(host, [&] { replayer.serve_all(); });
  replayer.serve_all();  // the last commands
  out.report = replayer.report();
  const Session& recorded = recorded_session();
  for (int t = 0; t < kTicks; ++t) {
    const auto& a = recorded.received[static_cast<std::size_t>(t)];
    const auto& b = out.session.received[static_cast<std::size_t>(t)];
    if (a != b) out.same_frames = false;
    const auto& sa = recorded.states[static_cast<std::size_t>(t)];
    const auto& sb = out.session.states[static_cast<std::size_t>(t)];
    for (std::size_t j = 0; j < 12; ++j) {
      if (!(sa.joints[j].state == sb.joints[j].state) || sa.joints[j].age_ticks != sb.joints[j].age_ticks) {
        out.same_states = false;
      }
    }
    if (!(sa.imu.state == sb.imu.state) || sa.imu.age_ticks != sb.imu.age_ticks) out.same_states = false;
  }
  return out;
}

ReplayScript script_from_text() {
  std::ostringstream text;
  write_log(text, recorded_session().log);
  std::istringstream in(text.str());
  return make_script(read_log(in));
}

TEST(Replayer, ScriptCutsTheLogIntoTicksPerInterface) {
  const ReplayScript script = script_from_text();
  ASSERT_EQ(script.interfaces, (std::vector<std::string>{"can0", "can1", "can2", "can3"}));
  for (std::size_t b = 0; b < 4; ++b) {
    ASSERT_EQ(script.ticks[b].size(), static_cast<std::size_t>(kTicks));
    for (std::size_t t = 0; t < script.ticks[b].size(); ++t) {
      EXPECT_EQ(script.ticks[b][t].sync_tick, t + 1);
      // can0: 3 drives + IMU; can2: drive 7 is one tick late, so none in its first tick.
      const std::size_t expected = b == 0 ? 4 : (b == 2 && t == 0) ? 2 : 3;
      EXPECT_EQ(script.ticks[b][t].replies.size(), expected) << b << " " << t;
    }
  }
  EXPECT_EQ(script.frames_before_first_sync, 0u);
  EXPECT_EQ(script.host_frames, static_cast<std::size_t>(kTicks * (4 + 12)));
}

TEST(Replayer, HostSeesExactlyTheRecordedRepliesTickByTick) {
  const Session& recorded = recorded_session();
  ASSERT_GT(recorded.bad_checksums, 0u);  // the recording has faults to reproduce
  ASSERT_GT(recorded.stale, 0u);
  const ReplayOutcome out = replay(script_from_text());
  EXPECT_TRUE(out.same_frames);
  EXPECT_TRUE(out.same_states);
  EXPECT_EQ(out.session.bad_checksums, recorded.bad_checksums);
  EXPECT_EQ(out.session.stale, recorded.stale);
  EXPECT_EQ(out.report.syncs_answered, static_cast<std::uint64_t>(4 * kTicks));
  EXPECT_EQ(out.report.host_frames, static_cast<std::uint64_t>(12 * kTicks));
  EXPECT_TRUE(out.report.clean());
  // The host's own recording of the replay is the recorded one, but for the timestamps.
  ASSERT_EQ(out.session.log.size(), recorded.log.size());
  for (std::size_t i = 0; i < recorded.log.size(); ++i) {
    ASSERT_EQ(out.session.log[i].frame, recorded.log[i].frame) << i;
    ASSERT_EQ(out.session.log[i].interface, recorded.log[i].interface) << i;
  }
}

TEST(Replayer, AReplayOffByOneTickIsCaught) {
  // The comparison above would fail if the replayer answered a SYNC with another tick's
  // replies: shift every interface by one tick and see it fail.
  ReplayScript shifted = script_from_text();
  for (auto& ticks : shifted.ticks) ticks.erase(ticks.begin());
  const ReplayOutcome out = replay(std::move(shifted));
  EXPECT_FALSE(out.same_frames);
  EXPECT_FALSE(out.same_states);
  EXPECT_GT(out.report.tick_mismatches, 0u);  // and the replayer reports it
  EXPECT_GT(out.session.stale, recorded_session().stale);  // the host finds the echoes stale
}

// A small hand-made log: ticks 1..3 on can0, each with one reply naming its tick.
std::vector<LogRecord> small_log() {
  std::vector<LogRecord> log;
  const auto add = [&](const CanFrame& f) {
    LogRecord r;
    r.interface = "can0";
    r.frame = f;
    log.push_back(r);
  };
  add(drivers::make_fd_frame(0x101, std::vector<std::uint8_t>{0xEE}));  // before any SYNC
  for (std::uint32_t t = 1; t <= 3; ++t) {
    CanFrame sync;
    (void)protocol::encode_sync({t}, sync);
    add(sync);
    add(drivers::make_fd_frame(0x101, std::vector<std::uint8_t>{static_cast<std::uint8_t>(t)}));
    add(drivers::make_fd_frame(0x081, std::vector<std::uint8_t>{0}));  // a command: host side
  }
  return log;
}

std::vector<std::uint8_t> sync_and_read(drivers::InMemoryCanBus& host, Replayer& replayer, std::uint32_t tick) {
  CanFrame sync;
  (void)protocol::encode_sync({tick}, sync);
  host.send({&sync, 1});
  replayer.serve_all();
  std::array<CanFrame, 8> rx;
  const std::size_t n = host.receive(rx);
  std::vector<std::uint8_t> got;
  for (std::size_t i = 0; i < n; ++i) got.push_back(rx[i].data[0]);
  return got;
}

TEST(Replayer, MatchesByOrderOrByTickAndReportsMismatches) {
  const ReplayScript script = make_script(small_log());
  EXPECT_EQ(script.frames_before_first_sync, 1u);
  EXPECT_EQ(script.host_frames, 6u);
  {
    auto [host, device] = drivers::make_in_memory_bus_pair();
    std::vector<drivers::CanBus*> buses{&device};
    Replayer replayer(script, buses, MatchBy::kOrder);
    EXPECT_EQ(sync_and_read(host, replayer, 7), std::vector<std::uint8_t>{1});  // order: tick 1
    EXPECT_EQ(sync_and_read(host, replayer, 2), std::vector<std::uint8_t>{2});
    EXPECT_FALSE(replayer.done());
    EXPECT_EQ(replayer.report().ticks_unplayed, 1u);
    EXPECT_EQ(sync_and_read(host, replayer, 3), std::vector<std::uint8_t>{3});
    EXPECT_TRUE(replayer.done());
    EXPECT_TRUE(sync_and_read(host, replayer, 4).empty());  // beyond the recording
    const ReplayReport r = replayer.report();
    EXPECT_EQ(r.syncs_answered, 3u);
    EXPECT_EQ(r.tick_mismatches, 1u);
    EXPECT_EQ(r.extra_syncs, 1u);
    EXPECT_FALSE(r.clean());
  }
  {
    auto [host, device] = drivers::make_in_memory_bus_pair();
    std::vector<drivers::CanBus*> buses{&device};
    Replayer replayer(script, buses, MatchBy::kTick);
    EXPECT_EQ(sync_and_read(host, replayer, 3), std::vector<std::uint8_t>{3});
    EXPECT_EQ(sync_and_read(host, replayer, 1), std::vector<std::uint8_t>{1});
    EXPECT_TRUE(sync_and_read(host, replayer, 3).empty());  // tick 3 was played
    EXPECT_TRUE(sync_and_read(host, replayer, 9).empty());  // never recorded
    CanFrame bad_sync;
    (void)protocol::encode_sync({2}, bad_sync);
    bad_sync.data[2] ^= 1;
    host.send({&bad_sync, 1});
    replayer.serve_all();
    const ReplayReport r = replayer.report();
    EXPECT_EQ(r.syncs_answered, 2u);
    EXPECT_EQ(r.extra_syncs, 2u);
    EXPECT_EQ(r.bad_syncs, 1u);
    EXPECT_EQ(r.ticks_unplayed, 1u);
    EXPECT_EQ(r.tick_mismatches, 0u);
  }
}

TEST(Replayer, RefusesTheWrongNumberOfBuses) {
  auto [host, device] = drivers::make_in_memory_bus_pair();
  std::vector<drivers::CanBus*> two{&device, &device};
  EXPECT_THROW(Replayer(make_script(small_log()), two), std::invalid_argument);
  std::vector<drivers::CanBus*> null{nullptr};
  EXPECT_THROW(Replayer(make_script(small_log()), null), std::invalid_argument);
}

}  // namespace
}  // namespace legd::canlog
