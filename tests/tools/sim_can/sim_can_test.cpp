// The simulated robot on the bus (legd::sim_can) over in-memory bus pairs, with the real
// host side (legd::drivers::RobotInterface) syncing it: every reply decodes, commands move
// the simulated joints, bad commands are rejected and counted by the drives, the
// watchdog damps then switches off, and each misbehaviour does what it says.
#include "legd/sim_can/sim_can_robot.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <initializer_list>
#include <memory>
#include <vector>

#include "legd/config/config.hpp"
#include "legd/drivers/in_memory_bus.hpp"
#include "legd/drivers/protocol/crc16.hpp"
#include "legd/drivers/protocol/ids.hpp"
#include "legd/drivers/robot_interface.hpp"
#include "legd/sim/sim_robot.hpp"
#include "legd/testing/alloc_counter.hpp"
#include "legd/testing/paths.hpp"

namespace legd::sim_can {
namespace {

namespace protocol = drivers::protocol;
using drivers::CanFrame;
using drivers::JointCommand;
using drivers::RejectReason;
using protocol::DecodeStatus;
using protocol::Mode;

const config::Config& default_config() {
  static const config::Config config = config::load_config(testing::source_path("config/legd.yaml"));
  return config;
}

// Re-seals a payload's CRC after editing it (for frames that must pass the checksum).
void reseal(CanFrame& frame) {
  const std::size_t n = frame.len;
  const std::uint16_t crc = protocol::frame_crc(frame.id, {frame.data.data(), n - 2});
  frame.data[n - 2] = static_cast<std::uint8_t>(crc & 0xFF);
  frame.data[n - 1] = static_cast<std::uint8_t>(crc >> 8);
}

class SimCanTest : public ::testing::Test {
 protected:
  explicit SimCanTest(bool lying = false, SimCanOptions options = {})
      : config_(default_config()), buses_(config_.can.buses.size()) {
    sim::SimConfig sim_config = sim::sim_config_from(config_);
    robot_ = std::make_unique<sim::SimRobot>(sim_config);
    robot_->reset(lying ? robot_->lying_state() : robot_->standing_state());
    host_robot_ = std::make_unique<drivers::RobotInterface>(config_, buses_.host_ptrs);
    sim_ = std::make_unique<SimCanRobot>(config_, *robot_, buses_.device_ptrs, options);
    commands_.assign(config_.num_joints(), JointCommand{});
  }

  /// SYNC, the simulated robot answers, the host collects. @return replies accepted.
  std::size_t sync_and_collect() {
    host_robot_->begin_tick();
    sim_->serve();
    return host_robot_->collect();
  }
  /// A whole tick with commands_. @return replies accepted.
  std::size_t tick() {
    const std::size_t accepted = sync_and_collect();
    EXPECT_TRUE(host_robot_->send_commands(commands_).ok());
    return accepted;
  }
  const drivers::JointSignal& joint(std::size_t j) const { return host_robot_->state().joints[j]; }
  std::size_t replies_expected() const { return config_.num_joints() + 1; }

  /// A well-formed command frame for `joint` with counter `counter`.
  CanFrame command_frame(std::size_t joint, std::uint8_t counter) const {
    protocol::DriveCommand command;
    command.counter = counter;
    command.mode = Mode::kDamping;
    command.kd = 1.0;
    CanFrame frame;
    EXPECT_EQ(protocol::encode_drive_command(command, config_.can.joints[joint].node_id, frame),
              protocol::EncodeStatus::kOk);
    return frame;
  }
  void send_raw(std::size_t joint, const CanFrame& frame) {
    buses_.host[config_.can.joints[joint].bus].send({&frame, 1});
  }

  const config::Config& config_;
  std::unique_ptr<sim::SimRobot> robot_;
  drivers::InMemoryBusSet buses_;
  std::unique_ptr<drivers::RobotInterface> host_robot_;
  std::unique_ptr<SimCanRobot> sim_;
  std::vector<JointCommand> commands_;
};

class SimCanLying : public SimCanTest {
 protected:
  SimCanLying() : SimCanTest(/*lying=*/true) {}
};

TEST_F(SimCanTest, EveryReplyDecodesAndMatchesTheSimulatedSensors) {
  constexpr int kTicks = 300;
  std::size_t accepted = 0;
  int saturated_ticks = 0;
  for (int t = 1; t <= kTicks; ++t) {
    accepted += sync_and_collect();
    // Every signal is this tick's, and equals the simulator's reading to the resolution.
    const drivers::RobotState& s = host_robot_->state();
    ASSERT_EQ(s.imu.age_ticks, 0u) << t;
    for (std::size_t j = 0; j < config_.num_joints(); ++j) {
      ASSERT_EQ(joint(j).age_ticks, 0u) << t << " joint " << j;
      EXPECT_NEAR(joint(j).state.position, robot_->sensors().q[j], 0.6e-6);
      EXPECT_NEAR(joint(j).state.velocity, robot_->sensors().dq[j], 0.6e-4);
      EXPECT_NEAR(joint(j).state.torque, robot_->sensors().tau[j], 2.6e-3);
      EXPECT_EQ(joint(j).state.counter, static_cast<std::uint8_t>(t));
      EXPECT_EQ(joint(j).state.mode, Mode::kOff);  // never commanded
      EXPECT_NE(joint(j).state.status & protocol::drive_status::kWatchdogTripped, 0);
    }
    // The IMU saturates its own readings (impacts of the fall exceed +-163.8 m/s^2) and
    // says so; below the range it reports the reading.
    const double accel_z = robot_->sensors().accel_I[2];
    const bool saturated = (s.imu.state.status & protocol::imu_status::kAccelSaturated) != 0;
    if (std::abs(accel_z) <= 163.8 && std::abs(robot_->sensors().accel_I[0]) <= 163.8 &&
        std::abs(robot_->sensors().accel_I[1]) <= 163.8) {
      EXPECT_NEAR(s.imu.state.linear_acceleration[2], accel_z, 2.6e-3);
      EXPECT_FALSE(saturated) << t;
    } else {
      EXPECT_TRUE(saturated) << t;
      if (std::abs(accel_z) > 163.8) {
        EXPECT_NEAR(s.imu.state.linear_acceleration[2], std::copysign(163.8, accel_z), 2.6e-3);
      }
      ++saturated_ticks;
    }
    EXPECT_NEAR(s.imu.state.quaternion[0], robot_->sensors().quat_WI[0], 1.6e-5);
  }
  EXPECT_EQ(accepted, kTicks * replies_expected());
  EXPECT_EQ(sim_->counters().ticks, static_cast<std::uint64_t>(kTicks));
  EXPECT_EQ(sim_->counters().syncs_served, kTicks * config_.can.buses.size());
  // Lock step: simulated time is ticks * period exactly.
  EXPECT_NEAR(robot_->time(), kTicks * 0.0025, 1e-9);
  for (std::size_t r = 0; r < drivers::kRejectReasonCount; ++r) {
    EXPECT_EQ(host_robot_->rejected_total(static_cast<RejectReason>(r)), 0u);
  }
  EXPECT_LT(saturated_ticks, 10);
  // Drives off: the standing robot has fallen onto its belly box.
  EXPECT_LT(robot_->truth().p_WB.z(), 0.15);
}

TEST_F(SimCanTest, ServingAllocatesNothing) {
  for (int t = 0; t < 5; ++t) tick();  // warm up
  std::size_t allocations = 0;
  for (int t = 0; t < 100; ++t) {
    host_robot_->begin_tick();
    testing::AllocationCounter counter;
    sim_->serve();
    allocations += counter.allocations();
    host_robot_->collect();
    (void)host_robot_->send_commands(commands_);
  }
  EXPECT_EQ(allocations, 0u);
}

TEST_F(SimCanLying, JointImpedanceMovesTheJointsToANewPosture) {
  // Lying on the belly, legs folded and off the ground: move every joint by +-0.3 rad.
  const sim::InitialState start = robot_->lying_state();
  std::array<double, sim::kNumJoints> target{};
  for (std::size_t j = 0; j < commands_.size(); ++j) {
    target[j] = start.q[j] + ((j % 2 == 0) ? 0.3 : -0.3);
    commands_[j].mode = Mode::kJointImpedance;
    commands_[j].arm = true;  // the drives start unarmed
    commands_[j].position = target[j];
    commands_[j].kp = 150.0;
    commands_[j].kd = 3.0;
  }
  for (int t = 0; t < 800; ++t) ASSERT_EQ(tick(), replies_expected());
  for (std::size_t j = 0; j < commands_.size(); ++j) {
    EXPECT_EQ(joint(j).state.mode, Mode::kJointImpedance) << j;
    EXPECT_EQ(joint(j).state.status & protocol::drive_status::kWatchdogTripped, 0) << j;
    EXPECT_NEAR(joint(j).state.position, target[j], 0.03) << j;   // what the host reads
    EXPECT_NEAR(robot_->truth().q[j], target[j], 0.03) << j;       // where the joint is
    EXPECT_GT(std::abs(robot_->truth().q[j] - start.q[j]), 0.25) << j;  // it moved
  }
  // Each tick's commands are applied at the next SYNC: the last ones are still in flight.
  EXPECT_EQ(sim_->counters().drives.applied, 799u * commands_.size());
}

TEST_F(SimCanTest, BadCommandsAreRejectedAndCountedByTheDrives) {
  for (std::size_t j = 0; j < commands_.size(); ++j) {
    commands_[j].mode = Mode::kTorque;
    commands_[j].arm = true;
    commands_[j].torque = 1.0;
  }
  for (int t = 0; t < 5; ++t) tick();
  sync_and_collect();  // the drives take the 5th commands; none are sent this tick
  const std::uint64_t applied_before = sim_->drive_counters(0).applied;
  ASSERT_EQ(applied_before, 5u);
  constexpr std::size_t kJoint = 0;  // LF_HAA: can0 node 1
  const std::uint8_t last = host_robot_->command_counter(kJoint);

  CanFrame bad_checksum = command_frame(kJoint, static_cast<std::uint8_t>(last + 1));
  bad_checksum.data[3] ^= 0x40;
  CanFrame wrong_length = command_frame(kJoint, static_cast<std::uint8_t>(last + 1));
  wrong_length.len = 16;
  reseal(wrong_length);
  CanFrame unknown_mode = command_frame(kJoint, static_cast<std::uint8_t>(last + 1));
  unknown_mode.data[1] = 7;
  reseal(unknown_mode);
  CanFrame classic = command_frame(kJoint, static_cast<std::uint8_t>(last + 1));
  classic.fd = false;
  classic.brs = false;
  classic.len = 8;
  const CanFrame stale = command_frame(kJoint, last);  // a repeat of the last counter
  const CanFrame older = command_frame(kJoint, static_cast<std::uint8_t>(last - 5));
  CanFrame unknown_node = command_frame(kJoint, 1);
  unknown_node.id = protocol::make_id(protocol::Function::kDriveCommand, 9);  // no node 9 on can0
  reseal(unknown_node);

  // Only bad frames reach the drive in this period.
  for (const CanFrame* f : std::initializer_list<const CanFrame*>{&bad_checksum, &wrong_length, &unknown_mode, &classic, &stale, &older,
                            &unknown_node}) {
    send_raw(kJoint, *f);
  }
  sync_and_collect();

  const DriveCounters& c = sim_->drive_counters(kJoint);
  EXPECT_EQ(c.rejected(DecodeStatus::kBadChecksum), 1u);
  EXPECT_EQ(c.rejected(DecodeStatus::kWrongLength), 1u);
  EXPECT_EQ(c.rejected(DecodeStatus::kUnknownMode), 1u);
  EXPECT_EQ(c.rejected(DecodeStatus::kWrongFormat), 1u);
  EXPECT_EQ(c.malformed, 4u);
  EXPECT_EQ(c.stale, 2u);
  EXPECT_EQ(c.applied, applied_before);  // none of them was applied
  EXPECT_EQ(sim_->counters().unknown_id, 1u);
  EXPECT_EQ(sim_->counters().drives.malformed, 4u);
  // The drive still holds the last good command and reports the refusal.
  EXPECT_EQ(sim_->watchdog(kJoint).command().mode, Mode::kTorque);
  EXPECT_EQ(joint(kJoint).state.mode, Mode::kTorque);
  EXPECT_NE(joint(kJoint).state.status & protocol::drive_status::kCommandRejected, 0);
  // A good command clears the refusal bit.
  ASSERT_TRUE(host_robot_->send_commands(commands_).ok());
  sync_and_collect();
  EXPECT_EQ(joint(kJoint).state.status & protocol::drive_status::kCommandRejected, 0);
  EXPECT_EQ(sim_->drive_counters(kJoint).applied, applied_before + 1);
}

TEST_F(SimCanTest, SilencedDrivesDampWithinTheirWatchdogThenSwitchOff) {
  SimCanOptions options;
  options.watchdog_off_periods = 40;
  sim_ = std::make_unique<SimCanRobot>(config_, *robot_, buses_.device_ptrs, options);
  for (std::size_t j = 0; j < commands_.size(); ++j) {
    commands_[j].mode = Mode::kJointImpedance;
    commands_[j].arm = true;  // the drives start unarmed
    commands_[j].position = robot_->sensors().q[j];
    commands_[j].kp = 80.0;
    commands_[j].kd = 2.0;
  }
  for (int t = 0; t < 20; ++t) tick();
  const std::uint32_t timeout = protocol::periods_in(config_.drives.watchdog_timeout, config_.loop.period());
  ASSERT_EQ(timeout, 8u);
  ASSERT_EQ(sim_->watchdog_config(0).timeout_periods, timeout);
  // Commands stop. Silent period k = 0 is the one in which the last commands arrived:
  // the drives hold them through periods 0..timeout-1 (timeout - 1 silent periods after
  // it) and damp from the timeout-th, every one of them; off 40 periods later.
  for (std::uint32_t k = 0; k <= timeout + 40; ++k) {
    sync_and_collect();
    for (std::size_t j = 0; j < commands_.size(); ++j) {
      const Mode expected = k < timeout        ? Mode::kJointImpedance
                            : k < timeout + 40 ? Mode::kDamping
                                               : Mode::kOff;
      ASSERT_EQ(joint(j).state.mode, expected) << "silent period " << k << " joint " << j;
      ASSERT_EQ(robot_->drive(j).command().mode,
                expected == Mode::kJointImpedance ? sim::DriveMode::kImpedance
                : expected == Mode::kDamping      ? sim::DriveMode::kDamping
                                                  : sim::DriveMode::kOff)
          << j;
      const bool tripped = (joint(j).state.status & protocol::drive_status::kWatchdogTripped) != 0;
      ASSERT_EQ(tripped, expected != Mode::kJointImpedance) << j;
    }
    if (k == timeout) {
      EXPECT_DOUBLE_EQ(robot_->drive(0).command().kd, config_.gains.damping.kd[0]);
    }
  }
  // The damping was the config's (gains.damping.kd, checked above); off has none.
  EXPECT_DOUBLE_EQ(robot_->drive(0).command().kd, 0.0);
  EXPECT_DOUBLE_EQ(sim_->watchdog_config(0).damping_kd, config_.gains.damping.kd[0]);
  // A fresh armed command is obeyed at once, whatever its counter.
  tick();
  sync_and_collect();
  EXPECT_EQ(joint(0).state.mode, Mode::kJointImpedance);
}

TEST_F(SimCanTest, EachMisbehaviourDoesWhatItSays) {
  NodeFaults drop_all;
  drop_all.drop_every = 1;
  NodeFaults drop_third;
  drop_third.drop_every = 3;
  NodeFaults delay;
  delay.delay_ticks = 2;
  NodeFaults corrupt;
  corrupt.corrupt = true;
  NodeFaults silent;
  silent.silent_from_tick = 50;
  NodeFaults fault;
  fault.status_bits = protocol::drive_status::kOverTemperature | protocol::drive_status::kEncoderFault;
  sim_->set_drive_faults(0, drop_all);     // can0 node 1
  sim_->set_drive_faults(4, drop_third);   // can1 node 2
  sim_->set_drive_faults(6, delay);        // can2 node 1
  sim_->set_drive_faults(9, silent);       // can3 node 1
  sim_->set_drive_faults(11, fault);       // can3 node 3
  sim_->set_imu_faults(corrupt);           // can0 node 10

  constexpr int kTicks = 120;
  int fresh_drop_third = 0;
  for (int t = 1; t <= kTicks; ++t) {
    sync_and_collect();
    if (joint(4).age_ticks == 0) ++fresh_drop_third;
    if (t < 50) {
      EXPECT_EQ(joint(9).age_ticks, 0u) << t;
    } else {
      EXPECT_EQ(joint(9).age_ticks, static_cast<std::uint32_t>(t - 49)) << t;  // silent since 50
    }
    EXPECT_EQ(joint(11).age_ticks, 0u);
  }
  // Dropped: never received.
  EXPECT_EQ(joint(0).age_ticks, drivers::kNeverReceived);
  // Every third dropped: 80 of 120 ticks fresh.
  EXPECT_EQ(fresh_drop_third, kTicks - kTicks / 3);
  // Delayed: every reply arrives two ticks late, with its own counter: stale, never accepted.
  EXPECT_EQ(joint(6).age_ticks, drivers::kNeverReceived);
  EXPECT_EQ(host_robot_->node_counters(2, 1).rejected_for(RejectReason::kStaleCounter),
            static_cast<std::uint64_t>(kTicks - 2));
  // Corrupted IMU: bad checksum every tick, never accepted.
  EXPECT_EQ(host_robot_->state().imu.age_ticks, drivers::kNeverReceived);
  EXPECT_EQ(host_robot_->node_counters(0, 10).rejected_for(RejectReason::kBadChecksum),
            static_cast<std::uint64_t>(kTicks));
  // Fault bits: reported with the watchdog's.
  EXPECT_EQ(joint(11).state.status & fault.status_bits, fault.status_bits);
  // Nothing else was lost or rejected.
  for (std::size_t j : {1, 2, 3, 5, 7, 8, 10}) EXPECT_EQ(joint(j).age_ticks, 0u) << j;
  EXPECT_EQ(host_robot_->rejected_total(RejectReason::kBadChecksum), static_cast<std::uint64_t>(kTicks));
  EXPECT_EQ(host_robot_->rejected_total(RejectReason::kStaleCounter), static_cast<std::uint64_t>(kTicks - 2));
  const SimCanCounters& c = sim_->counters();
  EXPECT_EQ(c.replies_corrupted, static_cast<std::uint64_t>(kTicks));
  EXPECT_EQ(c.replies_delayed, static_cast<std::uint64_t>(kTicks));
  EXPECT_EQ(c.replies_dropped, static_cast<std::uint64_t>(kTicks + kTicks / 3 + (kTicks - 49)));
}

TEST_F(SimCanTest, DelayedRepliesCarryTheirOwnTicksCounter) {
  NodeFaults delay;
  delay.delay_ticks = 3;
  sim_->set_drive_faults(3, delay);  // can1 node 1
  // Read can1's host end directly: the replies of drive 3 at SYNC t carry counter t - 3.
  std::vector<std::uint8_t> counters_seen;
  for (std::uint32_t t = 1; t <= 10; ++t) {
    protocol::Sync sync{t};
    CanFrame frame;
    ASSERT_EQ(protocol::encode_sync(sync, frame), protocol::EncodeStatus::kOk);
    buses_.host[1].send({&frame, 1});
    sim_->serve();
    std::array<CanFrame, 16> rx;
    const std::size_t n = buses_.host[1].receive(rx);
    for (std::size_t i = 0; i < n; ++i) {
      protocol::DriveState state;
      if (protocol::decode_drive_state(rx[i], 1, state) == DecodeStatus::kOk) {
        counters_seen.push_back(state.counter);
      }
    }
  }
  EXPECT_EQ(counters_seen, (std::vector<std::uint8_t>{1, 2, 3, 4, 5, 6, 7}));
}

TEST_F(SimCanTest, SameSeedSameRepliesByteForByte) {
  // Two simulated robots with the same seed, synced the same way, answer identically.
  auto run = [&](std::vector<CanFrame>& out) {
    sim::SimRobot robot(sim::sim_config_from(config_));
    robot.reset(robot.standing_state());
    drivers::InMemoryBusSet buses(config_.can.buses.size());
    std::vector<drivers::InMemoryCanBus>& host = buses.host;
    SimCanRobot sim(config_, robot, buses.device_ptrs);
    for (std::uint32_t t = 1; t <= 50; ++t) {
      for (auto& b : host) {
        CanFrame frame;
        (void)protocol::encode_sync({t}, frame);
        b.send({&frame, 1});
      }
      sim.serve();
      for (auto& b : host) {
        std::array<CanFrame, 16> rx;
        const std::size_t n = b.receive(rx);
        out.insert(out.end(), rx.begin(), rx.begin() + static_cast<std::ptrdiff_t>(n));
      }
    }
  };
  std::vector<CanFrame> a;
  std::vector<CanFrame> b;
  run(a);
  run(b);
  ASSERT_EQ(a.size(), 50u * replies_expected());
  EXPECT_TRUE(a == b);
}

TEST_F(SimCanTest, FreeRunningAnswersFromTheLatestSampleWithoutStepping) {
  sim_->set_lock_step(false);
  for (int t = 0; t < 10; ++t) ASSERT_EQ(sync_and_collect(), replies_expected());
  EXPECT_EQ(sim_->counters().ticks, 0u);
  EXPECT_DOUBLE_EQ(robot_->time(), 0.0);
  sim_->advance();
  sim_->advance();
  EXPECT_EQ(sim_->counters().ticks, 2u);
  EXPECT_NEAR(robot_->time(), 0.005, 1e-12);
}

TEST(SimCanConstruction, RefusesTheWrongNumberOfBuses) {
  const config::Config& config = default_config();
  sim::SimRobot robot(sim::sim_config_from(config));
  auto [a, b] = drivers::make_in_memory_bus_pair();
  std::vector<drivers::CanBus*> one{&b};
  EXPECT_THROW(SimCanRobot(config, robot, one), std::invalid_argument);
  std::vector<drivers::CanBus*> nulls(config.can.buses.size(), nullptr);
  EXPECT_THROW(SimCanRobot(config, robot, nulls), std::invalid_argument);
}

}  // namespace
}  // namespace legd::sim_can
