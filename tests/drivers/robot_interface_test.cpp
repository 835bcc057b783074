// RobotInterface over in-memory buses with fake drives and IMU (fake_robot.hpp) on the
// default configuration: state and ages, stale-not-zero, rejects per reason and node,
// command validation and double buffering, the drives' watchdog, zero allocations.
#include "legd/drivers/robot_interface.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "fake_robot.hpp"
#include "legd/config/config.hpp"
#include "legd/drivers/in_memory_bus.hpp"
#include "legd/testing/alloc_counter.hpp"
#include "legd/testing/paths.hpp"

namespace legd::drivers {
namespace {

using protocol::Mode;
using test::Fault;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const config::Config& default_config() {
  static const config::Config config = config::load_config(testing::source_path("config/legd.yaml"));
  return config;
}

protocol::WatchdogConfig drive_watchdog(const config::Config& config) {
  protocol::WatchdogConfig watchdog;
  watchdog.timeout_periods = protocol::periods_in(config.drives.watchdog_timeout, config.loop.period());
  watchdog.off_periods = 400;
  watchdog.damping_kd = 1.0;
  return watchdog;
}

class RobotInterfaceTest : public ::testing::Test {
 protected:
  RobotInterfaceTest() : config_(default_config()), fake_(config_, drive_watchdog(config_)) {
    for (std::size_t b = 0; b < config_.can.buses.size(); ++b) {
      auto [host, devices] = make_in_memory_bus_pair();
      host_.push_back(std::move(host));
      devices_.push_back(std::move(devices));
    }
    for (auto& bus : host_) pointers_.push_back(&bus);
    robot_ = std::make_unique<RobotInterface>(config_, pointers_);
    commands_.assign(config_.num_joints(), JointCommand{});
  }

  /// SYNC, devices answer, collect; @return replies accepted.
  std::size_t sync_and_collect() {
    robot_->begin_tick();
    serve();
    return robot_->collect();
  }
  void serve() {
    for (std::size_t b = 0; b < devices_.size(); ++b) fake_.serve(b, devices_[b]);
  }
  /// A whole tick with commands_.
  CommandResult tick() {
    sync_and_collect();
    return robot_->send_commands(commands_);
  }
  void torque_commands() {
    for (std::size_t j = 0; j < commands_.size(); ++j) {
      commands_[j].mode = Mode::kTorque;
      commands_[j].arm = true;  // the fake drives start unarmed (docs/can-protocol.md, "Re-arm")
      commands_[j].torque = 0.5 * static_cast<double>(j) - 2.0;
    }
  }
  std::uint64_t host_tx_frames() const {
    std::uint64_t total = 0;
    for (const auto& bus : host_) total += bus.counters().tx_frames;
    return total;
  }
  const JointSignal& joint(std::size_t j) const { return robot_->state().joints[j]; }

  const config::Config& config_;
  std::vector<InMemoryCanBus> host_;
  std::vector<InMemoryCanBus> devices_;
  std::vector<CanBus*> pointers_;
  test::FakeRobot fake_;
  std::unique_ptr<RobotInterface> robot_;
  std::vector<JointCommand> commands_;
};

TEST_F(RobotInterfaceTest, NothingReceivedBeforeTheFirstTick) {
  EXPECT_EQ(robot_->state().num_joints, 12u);
  EXPECT_EQ(robot_->state().tick, 0u);
  for (std::size_t j = 0; j < 12; ++j) EXPECT_EQ(joint(j).age_ticks, kNeverReceived);
  EXPECT_EQ(robot_->state().imu.age_ticks, kNeverReceived);
  EXPECT_TRUE(std::isinf(robot_->age_us(kNeverReceived)));
}

TEST_F(RobotInterfaceTest, OneTickGathersEveryDriveAndTheImu) {
  EXPECT_EQ(sync_and_collect(), 13u);
  const RobotState& state = robot_->state();
  EXPECT_EQ(state.tick, 1u);
  for (std::size_t j = 0; j < 12; ++j) {
    EXPECT_EQ(joint(j).age_ticks, 0u) << j;
    EXPECT_NEAR(joint(j).state.position, test::fake_position(j, 1), 0.5e-6) << j;
    EXPECT_NEAR(joint(j).state.velocity, test::fake_velocity(j), 0.5e-4) << j;
    EXPECT_EQ(joint(j).state.temperature, 30 + static_cast<int>(j));
    EXPECT_EQ(joint(j).state.mode, Mode::kOff);  // no command yet: the drives are off
    EXPECT_NE(joint(j).state.status & protocol::drive_status::kWatchdogTripped, 0);
    EXPECT_EQ(robot_->node_counters(config_.can.joints[j].bus, config_.can.joints[j].node_id).accepted, 1u);
  }
  EXPECT_EQ(state.imu.age_ticks, 0u);
  EXPECT_NEAR(state.imu.state.quaternion[3], std::sin(test::fake_yaw(1) / 2), 1.0 / 32000);
  EXPECT_NEAR(state.imu.state.linear_acceleration[2], 9.81, 5e-3);
  for (std::size_t r = 0; r < kRejectReasonCount; ++r) {
    EXPECT_EQ(robot_->rejected_total(static_cast<RejectReason>(r)), 0u);
  }
}

TEST_F(RobotInterfaceTest, CommandsReachTheDrivesAndComeBackInTheirState) {
  torque_commands();
  for (int t = 0; t < 10; ++t) ASSERT_TRUE(tick().ok());
  sync_and_collect();
  for (std::size_t j = 0; j < 12; ++j) {
    EXPECT_EQ(joint(j).state.mode, Mode::kTorque) << j;
    EXPECT_NEAR(joint(j).state.torque, commands_[j].torque, 2.5e-3) << j;
    EXPECT_EQ(joint(j).state.status & protocol::drive_status::kWatchdogTripped, 0) << j;
    EXPECT_EQ(fake_.commands_applied(j), 10u) << j;
    EXPECT_EQ(robot_->command_counter(j), 10u);
  }
  EXPECT_EQ(robot_->last_commands().size(), 12u);
  EXPECT_EQ(robot_->last_commands()[3].torque, commands_[3].torque);
}

TEST_F(RobotInterfaceTest, MissingReplyLeavesTheSignalStaleNeverZero) {
  sync_and_collect();
  sync_and_collect();
  const protocol::DriveState before = joint(4).state;
  fake_.set_fault(4, Fault::kSilent);
  fake_.set_imu_fault(Fault::kSilent);
  for (std::uint32_t t = 1; t <= 5; ++t) {
    EXPECT_EQ(sync_and_collect(), 11u);
    EXPECT_EQ(joint(4).age_ticks, t);
    EXPECT_EQ(robot_->state().imu.age_ticks, t);
    EXPECT_EQ(joint(4).state, before);  // value kept, not zeroed
    EXPECT_EQ(joint(3).age_ticks, 0u);
  }
  EXPECT_DOUBLE_EQ(robot_->age_us(joint(4).age_ticks), 5 * 2500.0);
  EXPECT_NE(joint(4).state.position, 0.0);
  fake_.set_fault(4, Fault::kNone);
  sync_and_collect();
  EXPECT_EQ(joint(4).age_ticks, 0u);
  EXPECT_NEAR(joint(4).state.position, test::fake_position(4, robot_->state().tick), 0.5e-6);
}

TEST_F(RobotInterfaceTest, RejectedFramesAreCountedPerReasonAndNode) {
  sync_and_collect();  // one good tick: every signal has a value
  std::array<protocol::DriveState, 12> good{};
  for (std::size_t j = 0; j < 12; ++j) good[j] = joint(j).state;
  const protocol::ImuState good_imu = robot_->state().imu.state;

  // Joint j sits on bus j / 3 with node id j % 3 + 1 (config/legd.yaml).
  fake_.set_fault(1, Fault::kBadChecksum);    // can0 node 2
  fake_.set_fault(2, Fault::kClassicFrame);   // can0 node 3
  fake_.set_fault(4, Fault::kWrongLength);    // can1 node 2
  fake_.set_fault(7, Fault::kStaleCounter);   // can2 node 2
  fake_.set_fault(10, Fault::kUnknownMode);   // can3 node 2
  fake_.set_imu_fault(Fault::kBadChecksum);   // can0 node 10
  constexpr int kTicks = 3;
  for (int t = 0; t < kTicks; ++t) {
    robot_->begin_tick();
    serve();
    // Frames no configured device sends, straight from the device ends.
    protocol::DriveState state;
    state.counter = static_cast<std::uint8_t>(robot_->state().tick);
    CanFrame frame;
    ASSERT_EQ(protocol::encode_drive_state(state, 50, frame), protocol::EncodeStatus::kOk);
    devices_[1].send({&frame, 1});  // a drive reply from node 50, not on can1
    protocol::DriveCommand command;
    ASSERT_EQ(protocol::encode_drive_command(command, 1, frame), protocol::EncodeStatus::kOk);
    devices_[2].send({&frame, 1});  // a command: not a reply
    ASSERT_EQ(protocol::encode_imu_state({}, 1, frame), protocol::EncodeStatus::kOk);
    devices_[3].send({&frame, 1});  // an IMU reply from node 1, which is a drive
    frame = make_fd_frame(0x1000102, {}, /*brs=*/true, /*extended=*/true);
    devices_[3].send({&frame, 1});
    EXPECT_EQ(robot_->collect(), 7u);  // 12 drives + IMU - 6 spoiled
  }
  const auto rejected = [&](std::size_t bus, std::uint8_t node, RejectReason reason) {
    return robot_->node_counters(bus, node).rejected_for(reason);
  };
  EXPECT_EQ(rejected(0, 2, RejectReason::kBadChecksum), kTicks);
  EXPECT_EQ(rejected(0, 3, RejectReason::kWrongFormat), kTicks);
  EXPECT_EQ(rejected(0, 10, RejectReason::kBadChecksum), kTicks);
  EXPECT_EQ(rejected(1, 2, RejectReason::kWrongLength), kTicks);
  EXPECT_EQ(rejected(2, 2, RejectReason::kStaleCounter), kTicks);
  EXPECT_EQ(rejected(3, 2, RejectReason::kUnknownMode), kTicks);
  EXPECT_EQ(rejected(1, 50, RejectReason::kUnknownId), kTicks);
  EXPECT_EQ(rejected(2, 1, RejectReason::kUnknownId), kTicks);
  EXPECT_EQ(rejected(3, 1, RejectReason::kUnknownId), kTicks);
  EXPECT_EQ(rejected(3, 0, RejectReason::kWrongFormat), kTicks);
  EXPECT_EQ(robot_->rejected_total(RejectReason::kBadChecksum), 2u * kTicks);
  EXPECT_EQ(robot_->rejected_total(RejectReason::kUnknownId), 3u * kTicks);
  EXPECT_EQ(robot_->rejected_total(RejectReason::kWrongFormat), 2u * kTicks);
  // Good nodes next to bad ones are unaffected; bad ones keep their last good value.
  EXPECT_EQ(rejected(0, 1, RejectReason::kBadChecksum), 0u);
  EXPECT_EQ(robot_->node_counters(0, 1).accepted, 1u + kTicks);
  for (std::size_t j : {1, 2, 4, 7, 10}) {
    EXPECT_EQ(joint(j).age_ticks, static_cast<std::uint32_t>(kTicks)) << j;
    EXPECT_EQ(joint(j).state, good[j]) << j;
  }
  EXPECT_EQ(robot_->state().imu.age_ticks, static_cast<std::uint32_t>(kTicks));
  EXPECT_EQ(robot_->state().imu.state, good_imu);
  EXPECT_EQ(joint(0).age_ticks, 0u);
}

TEST_F(RobotInterfaceTest, ALateReplyIsStaleNextTick) {
  robot_->begin_tick();
  serve();  // replies to tick 1 wait in the host queues, not collected this tick
  robot_->begin_tick();
  EXPECT_EQ(robot_->collect(), 0u);  // they echo tick 1; this is tick 2
  EXPECT_EQ(robot_->rejected_total(RejectReason::kStaleCounter), 13u);
  serve();
  EXPECT_EQ(robot_->collect(), 13u);
}

TEST_F(RobotInterfaceTest, RefusedCommandsSendNothingAndKeepTheCurrentBuffer) {
  torque_commands();
  ASSERT_TRUE(tick().ok());
  const std::uint64_t sent = host_tx_frames();
  const std::vector<JointCommand> good = commands_;
  const auto refused = [&](std::size_t joint_index, auto edit, CommandError error) {
    std::vector<JointCommand> bad = good;
    edit(bad[joint_index]);
    const CommandResult result = robot_->send_commands(bad);
    EXPECT_EQ(result.error, error) << to_string(error);
    EXPECT_EQ(result.joint, joint_index);
    EXPECT_EQ(result.frames_sent, 0u);
  };
  refused(5, [](JointCommand& c) { c.torque = kNaN; }, CommandError::kNotFinite);
  refused(0, [](JointCommand& c) { c.torque = 40.5; }, CommandError::kTorqueLimit);
  refused(11, [](JointCommand& c) { c.torque = -41.0; }, CommandError::kTorqueLimit);
  refused(3, [](JointCommand& c) { c.mode = Mode::kJointImpedance; c.torque = 0; c.position = 9.5; },
          CommandError::kPositionLimit);
  refused(3, [](JointCommand& c) { c.mode = Mode::kJointImpedance; c.torque = 0; c.kp = -1.0; },
          CommandError::kOutOfRange);
  refused(7, [](JointCommand& c) { c.mode = static_cast<Mode>(42); }, CommandError::kUnknownMode);
  EXPECT_EQ(robot_->send_commands(std::span<const JointCommand>(good.data(), 11)).error,
            CommandError::kWrongCount);
  EXPECT_EQ(robot_->commands_refused(), 7u);
  // Nothing went out, counters did not advance, the buffer in force is the last good one.
  EXPECT_EQ(host_tx_frames(), sent);
  for (std::size_t j = 0; j < 12; ++j) {
    EXPECT_EQ(robot_->command_counter(j), 1u);
    EXPECT_EQ(robot_->last_commands()[j].torque, good[j].torque);
  }
  // A good set goes out with the next counter, and every drive applies it.
  commands_[0].torque = 1.25;
  const CommandResult result = tick();
  ASSERT_TRUE(result.ok());
  EXPECT_EQ(result.frames_sent, 12u);
  EXPECT_EQ(robot_->command_counter(0), 2u);
  EXPECT_EQ(robot_->last_commands()[0].torque, 1.25);
  sync_and_collect();
  EXPECT_EQ(fake_.commands_applied(0), 2u);
  EXPECT_NEAR(joint(0).state.torque, 1.25, 2.5e-3);
}

TEST_F(RobotInterfaceTest, DrivesGoToDampingWhenCommandsStop) {
  torque_commands();
  for (int t = 0; t < 5; ++t) ASSERT_TRUE(tick().ok());
  const std::uint32_t timeout = drive_watchdog(config_).timeout_periods;  // 8 at 20 ms / 400 Hz
  ASSERT_EQ(timeout, 8u);
  // No more commands. The last one (sent after tick 5) is applied at the next SYNC; after
  // `timeout` more SYNCs without a fresh one the drives damp.
  for (std::uint32_t t = 1; t <= timeout; ++t) {
    sync_and_collect();
    EXPECT_EQ(joint(0).state.mode, Mode::kTorque) << t;
  }
  sync_and_collect();
  for (std::size_t j = 0; j < 12; ++j) {
    EXPECT_EQ(joint(j).state.mode, Mode::kDamping) << j;
    EXPECT_NE(joint(j).state.status & protocol::drive_status::kWatchdogTripped, 0);
    EXPECT_EQ(joint(j).age_ticks, 0u);
  }
}

TEST_F(RobotInterfaceTest, ATickMakesNoHeapAllocation) {
  torque_commands();
  fake_.set_fault(2, Fault::kBadChecksum);   // the reject paths too
  fake_.set_fault(6, Fault::kStaleCounter);
  fake_.set_fault(9, Fault::kSilent);
  for (int t = 0; t < 5; ++t) ASSERT_TRUE(tick().ok());
  std::size_t allocations = 0;
  for (int t = 0; t < 200; ++t) {
    commands_[0].torque = 0.01 * t;
    std::size_t accepted = 0;
    CommandResult result;
    {
      testing::AllocationCounter counter;
      robot_->begin_tick();
      serve();
      accepted = robot_->collect();
      result = robot_->send_commands(commands_);
      allocations += counter.allocations();
    }
    ASSERT_EQ(accepted, 10u);
    ASSERT_TRUE(result.ok());
  }
  EXPECT_EQ(allocations, 0u);
}

TEST_F(RobotInterfaceTest, ConstructorRefusesWrongBuses) {
  std::vector<CanBus*> three(pointers_.begin(), pointers_.begin() + 3);
  EXPECT_THROW(RobotInterface(config_, three), std::invalid_argument);
  std::vector<CanBus*> with_null = pointers_;
  with_null[2] = nullptr;
  EXPECT_THROW(RobotInterface(config_, with_null), std::invalid_argument);
}

}  // namespace
}  // namespace legd::drivers
