// RobotInterface: SYNC, commands and replies over all buses (legd/drivers/robot_interface.hpp).
#include "legd/drivers/robot_interface.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "legd/config/config.hpp"

namespace legd::drivers {
namespace {

using protocol::DecodeStatus;
using protocol::EncodeStatus;
using protocol::Function;
using protocol::Mode;

// receive() calls per bus and collect(): bounds the work of a flooded bus.
constexpr int kMaxReceiveRounds = 4;

RejectReason reason_of(DecodeStatus status) {
  switch (status) {
    case DecodeStatus::kBadChecksum: return RejectReason::kBadChecksum;
    case DecodeStatus::kWrongLength: return RejectReason::kWrongLength;
    case DecodeStatus::kWrongId: return RejectReason::kUnknownId;
    case DecodeStatus::kUnknownMode: return RejectReason::kUnknownMode;
    default: return RejectReason::kWrongFormat;
  }
}

CommandError error_of(EncodeStatus status) {
  switch (status) {
    case EncodeStatus::kNotFinite: return CommandError::kNotFinite;
    case EncodeStatus::kUnknownMode: return CommandError::kUnknownMode;
    default: return CommandError::kOutOfRange;
  }
}

}  // namespace

const char* to_string(RejectReason reason) noexcept {
  switch (reason) {
    case RejectReason::kBadChecksum: return "bad_checksum";
    case RejectReason::kWrongLength: return "wrong_length";
    case RejectReason::kUnknownId: return "unknown_id";
    case RejectReason::kStaleCounter: return "stale_counter";
    case RejectReason::kUnknownMode: return "unknown_mode";
    case RejectReason::kWrongFormat: return "wrong_format";
  }
  return "unknown";
}

const char* to_string(CommandError error) noexcept {
  switch (error) {
    case CommandError::kNone: return "none";
    case CommandError::kWrongCount: return "wrong number of commands";
    case CommandError::kNotFinite: return "value not finite";
    case CommandError::kOutOfRange: return "value out of the protocol's range";
    case CommandError::kUnknownMode: return "unknown mode";
    case CommandError::kTorqueLimit: return "torque above the joint's limit";
    case CommandError::kPositionLimit: return "position outside the joint's limits";
  }
  return "unknown";
}

RobotInterface::RobotInterface(const config::Config& config, std::span<CanBus* const> buses) {
  const std::size_t joints = config.num_joints();
  if (buses.size() != config.can.buses.size()) {
    throw std::invalid_argument("RobotInterface: " + std::to_string(buses.size()) +
                                " buses given, the configuration has " +
                                std::to_string(config.can.buses.size()));
  }
  if (joints > kMaxJoints) {
    throw std::invalid_argument("RobotInterface: " + std::to_string(joints) +
                                " joints, at most " + std::to_string(kMaxJoints));
  }
  if (config.can.joints.size() != joints || config.drives.limits.size() != joints) {
    throw std::invalid_argument("RobotInterface: CAN or limit entries do not match the joints");
  }
  buses_.resize(buses.size());
  std::size_t largest = 0;
  std::size_t next_frame = 0;
  for (std::size_t b = 0; b < buses.size(); ++b) {
    if (buses[b] == nullptr) {
      throw std::invalid_argument("RobotInterface: no bus for " + config.can.buses[b].name);
    }
    Bus& bus = buses_[b];
    bus.bus = buses[b];
    bus.first = next_frame;
    for (std::size_t joint : config.can.buses[b].joints) {
      const config::CanNode& node = config.can.joints.at(joint);
      bus.nodes.at(node.node_id) = {Slot::kJoint, static_cast<std::uint8_t>(joint)};
      node_of_joint_[joint] = node.node_id;
      frame_of_joint_[joint] = next_frame++;
    }
    bus.count = next_frame - bus.first;
    std::size_t devices = bus.count;
    if (config.can.imu.bus == b) {
      bus.nodes.at(config.can.imu.node_id) = {Slot::kImu, 0};
      ++devices;
    }
    largest = std::max(largest, devices);
  }
  if (next_frame != joints) {
    throw std::invalid_argument("RobotInterface: not every joint is on exactly one bus");
  }
  for (std::size_t j = 0; j < joints; ++j) {
    const config::JointLimits& limit = config.drives.limits[j];
    limits_[j] = {limit.torque, limit.position_lower, limit.position_upper};
  }
  // Room for a few ticks' replies per receive() call.
  rx_.resize(4 * largest + 8);
  state_.num_joints = joints;
  period_us_ = static_cast<double>(config.loop.period().count()) / 1e3;
}

std::size_t RobotInterface::begin_tick() noexcept {
  ++state_.tick;
  for (std::size_t j = 0; j < state_.num_joints; ++j) {
    std::uint32_t& age = state_.joints[j].age_ticks;
    if (age < kNeverReceived - 1) ++age;
  }
  if (state_.imu.age_ticks < kNeverReceived - 1) ++state_.imu.age_ticks;

  CanFrame sync;
  (void)protocol::encode_sync({state_.tick}, sync);  // cannot fail
  std::size_t sent = 0;
  for (Bus& bus : buses_) sent += bus.bus->send({&sync, 1});
  return sent;
}

bool RobotInterface::reject(Bus& bus, std::uint8_t node, RejectReason reason) noexcept {
  ++bus.counters[node].rejected[static_cast<std::size_t>(reason)];
  return false;
}

bool RobotInterface::handle(Bus& bus, const CanFrame& frame) noexcept {
  if (frame.error) return false;  // the transport counts error frames (BusCounters)
  if (frame.extended) return reject(bus, 0, RejectReason::kWrongFormat);
  const std::uint8_t node = protocol::node_bits(frame.id);
  if (!frame.fd) return reject(bus, node, RejectReason::kWrongFormat);
  const std::uint8_t function = protocol::function_bits(frame.id);
  const Slot slot = bus.nodes[node];
  const auto counter = static_cast<std::uint8_t>(state_.tick & 0xFFU);

  if (function == static_cast<std::uint8_t>(Function::kDriveState) && slot.kind == Slot::kJoint) {
    protocol::DriveState reply;
    const DecodeStatus status = protocol::decode_drive_state(frame, node, reply);
    if (status != DecodeStatus::kOk) return reject(bus, node, reason_of(status));
    if (reply.counter != counter) return reject(bus, node, RejectReason::kStaleCounter);
    state_.joints[slot.index] = {reply, 0};
  } else if (function == static_cast<std::uint8_t>(Function::kImuState) &&
             slot.kind == Slot::kImu) {
    protocol::ImuState reply;
    const DecodeStatus status = protocol::decode_imu_state(frame, node, reply);
    if (status != DecodeStatus::kOk) return reject(bus, node, reason_of(status));
    if (reply.counter != counter) return reject(bus, node, RejectReason::kStaleCounter);
    state_.imu = {reply, 0};
  } else {
    return reject(bus, node, RejectReason::kUnknownId);
  }
  ++bus.counters[node].accepted;
  return true;
}

std::size_t RobotInterface::collect() noexcept {
  std::size_t accepted = 0;
  for (Bus& bus : buses_) {
    for (int round = 0; round < kMaxReceiveRounds; ++round) {
      const std::size_t n = bus.bus->receive(rx_);
      for (std::size_t i = 0; i < n; ++i) accepted += handle(bus, rx_[i]) ? 1 : 0;
      if (n < rx_.size()) break;
    }
  }
  return accepted;
}

CommandResult RobotInterface::send_commands(std::span<const JointCommand> commands) noexcept {
  CommandResult result;
  const std::size_t joints = state_.num_joints;
  if (commands.size() != joints) {
    ++commands_refused_;
    result.error = CommandError::kWrongCount;
    return result;
  }
  // Build and validate everything into `next`; the current buffer is untouched.
  CommandBuffer& next = buffers_[1 - current_];
  for (std::size_t j = 0; j < joints; ++j) {
    const JointCommand& command = commands[j];
    CommandError error = CommandError::kNone;
    const bool uses_torque = command.mode == Mode::kTorque || command.mode == Mode::kJointImpedance;
    if (uses_torque && std::isfinite(command.torque) &&
        std::abs(command.torque) > limits_[j].torque) {
      error = CommandError::kTorqueLimit;
    } else if (command.mode == Mode::kJointImpedance && std::isfinite(command.position) &&
               (command.position < limits_[j].position_lower ||
                command.position > limits_[j].position_upper)) {
      error = CommandError::kPositionLimit;
    } else {
      protocol::DriveCommand drive;
      drive.counter = static_cast<std::uint8_t>(counters_[j] + 1);
      drive.mode = command.mode;
      drive.torque = command.torque;
      drive.position = command.position;
      drive.velocity = command.velocity;
      drive.kp = command.kp;
      drive.kd = command.kd;
      drive.arm = command.arm;
      const EncodeStatus status =
          protocol::encode_drive_command(drive, node_of_joint_[j], next.frames[frame_of_joint_[j]]);
      if (status != EncodeStatus::kOk) error = error_of(status);
    }
    if (error != CommandError::kNone) {
      ++commands_refused_;
      result.error = error;
      result.joint = j;
      return result;
    }
    next.commands[j] = command;
  }
  // All valid: swap, advance the counters, send.
  current_ = 1 - current_;
  for (std::size_t j = 0; j < joints; ++j) ++counters_[j];
  const CommandBuffer& sent = buffers_[current_];
  for (Bus& bus : buses_) {
    if (bus.count == 0) continue;
    result.frames_sent += bus.bus->send({&sent.frames[bus.first], bus.count});
  }
  return result;
}

double RobotInterface::age_us(std::uint32_t age_ticks) const noexcept {
  if (age_ticks == kNeverReceived) return std::numeric_limits<double>::infinity();
  return static_cast<double>(age_ticks) * period_us_;
}

std::span<const JointCommand> RobotInterface::last_commands() const noexcept {
  return {buffers_[current_].commands.data(), state_.num_joints};
}

const NodeCounters& RobotInterface::node_counters(std::size_t bus,
                                                  std::uint8_t node_id) const noexcept {
  if (bus >= buses_.size() || node_id > protocol::kMaxNodeId) return none_;
  return buses_[bus].counters[node_id];
}

std::uint64_t RobotInterface::rejected_total(RejectReason reason) const noexcept {
  std::uint64_t total = 0;
  for (const Bus& bus : buses_) {
    for (const NodeCounters& node : bus.counters) total += node.rejected_for(reason);
  }
  return total;
}

}  // namespace legd::drivers
