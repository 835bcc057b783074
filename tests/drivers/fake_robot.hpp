#pragma once
// Fake drives and IMU for the robot interface tests: the devices' side of legd's CAN
// protocol, on the device ends of the buses. Each drive runs the drive-side command path
// (DriveWatchdog: decode, freshness, watchdog) and answers every SYNC with its state;
// the IMU answers with a slowly turning orientation. A device can be told to misbehave.
//
// Deterministic values (so tests can check what arrived): drive j at SYNC tick t reports
// position fake_position(j, t), velocity fake_velocity(j), the torque of the command in
// force (0 unless torque or joint impedance), temperature 30 + j.
//
// Allocation-free after construction (fixed arrays), so it may run inside an
// AllocationCounter scope. Not thread-safe: one thread serves all buses.

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "hex.hpp"
#include "legd/config/config.hpp"
#include "legd/drivers/can_bus.hpp"
#include "legd/drivers/protocol/drive_watchdog.hpp"
#include "legd/drivers/protocol/messages.hpp"

namespace legd::drivers::test {

enum class Fault : std::uint8_t {
  kNone,
  kSilent,         ///< no reply
  kBadChecksum,    ///< one payload byte flipped after the CRC
  kWrongLength,    ///< payload cut to 12 bytes (CRC recomputed)
  kStaleCounter,   ///< echoes the previous SYNC's counter
  kUnknownMode,    ///< mode byte 9 (CRC recomputed)
  kClassicFrame,   ///< sent as a classic CAN frame
};

inline double fake_position(std::size_t joint, std::uint32_t tick) {
  return 0.1 * static_cast<double>(joint) - 0.5 + 1e-3 * static_cast<double>(tick % 1000);
}
inline double fake_velocity(std::size_t joint) { return 0.25 * static_cast<double>(joint) - 1.0; }
inline double fake_yaw(std::uint32_t tick) { return 1e-3 * static_cast<double>(tick % 1000); }

class FakeRobot {
 public:
  FakeRobot(const config::Config& config, const protocol::WatchdogConfig& watchdog)
      : config_(&config) {
    for (std::size_t j = 0; j < config.num_joints(); ++j) {
      drives_.emplace_back(config.can.joints[j].node_id, watchdog);
    }
    faults_.assign(config.num_joints(), Fault::kNone);
  }

  /// Handles every frame waiting on the device end of bus `bus`; answers SYNCs.
  /// @return SYNC frames served.
  std::size_t serve(std::size_t bus, CanBus& devices) {
    std::size_t syncs = 0;
    for (;;) {
      const std::size_t n = devices.receive(rx_);
      for (std::size_t i = 0; i < n; ++i) {
        const CanFrame& frame = rx_[i];
        protocol::Sync sync;
        if (protocol::decode_sync(frame, sync) == protocol::DecodeStatus::kOk) {
          answer(bus, devices, sync.tick);
          ++syncs;
          continue;
        }
        for (std::size_t j : config_->can.buses[bus].joints) {
          const auto verdict = drives_[j].offer(frame);
          if (verdict == protocol::CommandVerdict::kApplied) ++applied_[j];
        }
      }
      if (n < rx_.size()) return syncs;
    }
  }

  void set_fault(std::size_t joint, Fault fault) { faults_[joint] = fault; }
  void set_imu_fault(Fault fault) { imu_fault_ = fault; }
  [[nodiscard]] const protocol::DriveWatchdog& drive(std::size_t joint) const { return drives_[joint]; }
  [[nodiscard]] std::uint64_t commands_applied(std::size_t joint) const { return applied_[joint]; }

 private:
  void answer(std::size_t bus, CanBus& devices, std::uint32_t tick) {
    std::size_t count = 0;
    for (std::size_t j : config_->can.buses[bus].joints) {
      // One drive period per SYNC: the command in force for it.
      const protocol::DriveCommand& command = drives_[j].step();
      if (faults_[j] == Fault::kSilent) continue;
      protocol::DriveState state;
      state.counter = static_cast<std::uint8_t>(tick);
      state.mode = command.mode;
      state.status = drives_[j].status_bits();
      state.position = fake_position(j, tick);
      state.velocity = fake_velocity(j);
      state.torque = command.torque;
      state.temperature = static_cast<std::int8_t>(30 + j);
      if (faults_[j] == Fault::kStaleCounter) state.counter = static_cast<std::uint8_t>(tick - 1);
      CanFrame& frame = tx_[count++];
      (void)protocol::encode_drive_state(state, config_->can.joints[j].node_id, frame);
      spoil(frame, faults_[j], /*mode_byte=*/1);
    }
    if (config_->can.imu.bus == bus && imu_fault_ != Fault::kSilent) {
      protocol::ImuState imu;
      imu.counter = static_cast<std::uint8_t>(imu_fault_ == Fault::kStaleCounter ? tick - 1 : tick);
      imu.quaternion = {std::cos(fake_yaw(tick) / 2), 0.0, 0.0, std::sin(fake_yaw(tick) / 2)};
      imu.angular_velocity = {0.1, -0.2, 0.3};
      imu.linear_acceleration = {0.0, 0.0, 9.81};
      CanFrame& frame = tx_[count++];
      (void)protocol::encode_imu_state(imu, config_->can.imu.node_id, frame);
      spoil(frame, imu_fault_, /*mode_byte=*/0);
    }
    (void)devices.send({tx_.data(), count});
  }

  static void spoil(CanFrame& frame, Fault fault, std::size_t mode_byte) {
    switch (fault) {
      case Fault::kBadChecksum: frame.data[5] ^= 0x10; break;
      case Fault::kWrongLength: frame.len = 12; reseal(frame); break;
      case Fault::kUnknownMode:
        if (mode_byte != 0) frame.data[mode_byte] = 9;
        reseal(frame);
        break;
      case Fault::kClassicFrame: frame.fd = false; frame.brs = false; frame.len = 8; break;
      default: break;
    }
  }

  const config::Config* config_;
  std::vector<protocol::DriveWatchdog> drives_;
  std::vector<Fault> faults_;
  Fault imu_fault_ = Fault::kNone;
  std::array<std::uint64_t, 64> applied_{};
  std::array<CanFrame, 64> rx_{};
  std::array<CanFrame, 64> tx_{};
};

}  // namespace legd::drivers::test
