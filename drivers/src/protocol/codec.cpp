// Encoders and decoders of legd's CAN protocol (byte layouts: docs/can-protocol.md).
// Real-time safe: no allocation, no exception, no I/O.
#include <cstdint>

#include "legd/drivers/protocol/messages.hpp"
#include "wire.hpp"

namespace legd::drivers::protocol {
namespace {

using wire::get_signed;
using wire::get_unsigned;
using wire::put;
using wire::quantise;

// Field offsets [bytes]; the last two bytes of every payload are the CRC.
namespace sync_at {
constexpr std::size_t kVersion = 0, kReserved = 1, kTick = 2;
}
namespace command_at {
constexpr std::size_t kCounter = 0, kMode = 1, kTorque = 2, kPosition = 4, kVelocity = 8,
                      kKp = 11, kKd = 13, kFlags = 15, kReserved = 16, kReservedEnd = 18;
}
namespace state_at {
constexpr std::size_t kCounter = 0, kMode = 1, kStatus = 2, kPosition = 4, kVelocity = 8,
                      kTorque = 11, kTemperature = 13;
}
namespace imu_at {
constexpr std::size_t kCounter = 0, kStatus = 1, kQuaternion = 2, kGyro = 10, kAccel = 16;
}

// Quantises `value` into `raw`, remembering the first failure in `status`.
void field(EncodeStatus& status, double value, double scale, wire::Range range,
           std::int64_t& raw) noexcept {
  if (status != EncodeStatus::kOk) return;
  status = quantise(value, scale, range, raw);
}

bool uses_torque(Mode mode) { return mode == Mode::kTorque || mode == Mode::kJointImpedance; }
bool uses_kd(Mode mode) { return mode == Mode::kDamping || mode == Mode::kJointImpedance; }
bool uses_stiffness(Mode mode) { return mode == Mode::kJointImpedance; }

}  // namespace

const char* to_string(EncodeStatus status) noexcept {
  switch (status) {
    case EncodeStatus::kOk: return "ok";
    case EncodeStatus::kNotFinite: return "value not finite";
    case EncodeStatus::kOutOfRange: return "value out of the field's range";
    case EncodeStatus::kUnknownMode: return "unknown mode";
    case EncodeStatus::kBadNodeId: return "node id not 1..127";
  }
  return "unknown encode status";
}

const char* to_string(DecodeStatus status) noexcept {
  switch (status) {
    case DecodeStatus::kOk: return "ok";
    case DecodeStatus::kWrongFormat: return "not a CAN FD frame with an 11-bit id";
    case DecodeStatus::kWrongId: return "wrong identifier";
    case DecodeStatus::kWrongLength: return "wrong length";
    case DecodeStatus::kBadChecksum: return "bad checksum";
    case DecodeStatus::kUnknownMode: return "unknown mode";
    case DecodeStatus::kBadVersion: return "unsupported protocol version";
    case DecodeStatus::kReservedNotZero: return "reserved byte not zero";
  }
  return "unknown decode status";
}

const char* to_string(Mode mode) noexcept {
  switch (mode) {
    case Mode::kOff: return "off";
    case Mode::kFreeze: return "freeze";
    case Mode::kDamping: return "damping";
    case Mode::kTorque: return "torque";
    case Mode::kJointImpedance: return "joint_impedance";
  }
  return "unknown";
}

// --- SYNC ---------------------------------------------------------------------------------

EncodeStatus encode_sync(const Sync& sync, CanFrame& out) noexcept {
  CanFrame frame = wire::blank_frame(kSyncId, kSyncLength);
  frame.data[sync_at::kVersion] = kProtocolVersion;
  put(frame.data.data(), sync_at::kTick, 4, sync.tick);
  wire::seal(frame);
  out = frame;
  return EncodeStatus::kOk;
}

DecodeStatus decode_sync(const CanFrame& frame, Sync& out) noexcept {
  const DecodeStatus status = wire::check_frame(frame, kSyncId, kSyncLength);
  if (status != DecodeStatus::kOk) return status;
  if (frame.data[sync_at::kVersion] != kProtocolVersion) return DecodeStatus::kBadVersion;
  if (frame.data[sync_at::kReserved] != 0) return DecodeStatus::kReservedNotZero;
  out.tick = static_cast<std::uint32_t>(get_unsigned(frame.data.data(), sync_at::kTick, 4));
  return DecodeStatus::kOk;
}

// --- drive command --------------------------------------------------------------------------

EncodeStatus encode_drive_command(const DriveCommand& command, std::uint8_t node_id,
                                  CanFrame& out) noexcept {
  if (!is_device_node(node_id)) return EncodeStatus::kBadNodeId;
  const auto raw_mode = static_cast<std::uint8_t>(command.mode);
  if (!is_known_mode(raw_mode)) return EncodeStatus::kUnknownMode;
  const Mode mode = command.mode;

  EncodeStatus status = EncodeStatus::kOk;
  std::int64_t torque = 0, position = 0, velocity = 0, kp = 0, kd = 0;
  if (uses_torque(mode)) field(status, command.torque, kTorqueScale, wire::kInt16, torque);
  if (uses_stiffness(mode)) {
    field(status, command.position, kPositionScale, wire::kInt32, position);
    field(status, command.velocity, kVelocityScale, wire::kInt24, velocity);
    field(status, command.kp, kKpScale, wire::kUint16, kp);
  }
  if (uses_kd(mode)) field(status, command.kd, kKdScale, wire::kUint16, kd);
  if (status != EncodeStatus::kOk) return status;

  CanFrame frame = wire::blank_frame(make_id(Function::kDriveCommand, node_id), kDriveCommandLength);
  std::uint8_t* data = frame.data.data();
  data[command_at::kCounter] = command.counter;
  data[command_at::kMode] = raw_mode;
  put(data, command_at::kTorque, 2, torque);
  put(data, command_at::kPosition, 4, position);
  put(data, command_at::kVelocity, 3, velocity);
  put(data, command_at::kKp, 2, kp);
  put(data, command_at::kKd, 2, kd);
  data[command_at::kFlags] = command.arm ? kCommandFlagArm : 0;
  wire::seal(frame);
  out = frame;
  return EncodeStatus::kOk;
}

DecodeStatus decode_drive_command(const CanFrame& frame, std::uint8_t node_id,
                                  DriveCommand& out) noexcept {
  const DecodeStatus status =
      wire::check_frame(frame, make_id(Function::kDriveCommand, node_id), kDriveCommandLength);
  if (status != DecodeStatus::kOk) return status;
  if (!is_device_node(node_id)) return DecodeStatus::kWrongId;
  const std::uint8_t* data = frame.data.data();
  if (!is_known_mode(data[command_at::kMode])) return DecodeStatus::kUnknownMode;
  if ((data[command_at::kFlags] & ~kCommandFlagArm) != 0) return DecodeStatus::kReservedNotZero;
  for (std::size_t i = command_at::kReserved; i < command_at::kReservedEnd; ++i) {
    if (data[i] != 0) return DecodeStatus::kReservedNotZero;
  }
  DriveCommand command;
  command.counter = data[command_at::kCounter];
  command.arm = (data[command_at::kFlags] & kCommandFlagArm) != 0;
  command.mode = static_cast<Mode>(data[command_at::kMode]);
  // Fields the mode does not use are 0 whatever the bytes say.
  if (uses_torque(command.mode)) {
    command.torque = static_cast<double>(get_signed(data, command_at::kTorque, 2)) * kTorqueScale;
  }
  if (uses_stiffness(command.mode)) {
    command.position =
        static_cast<double>(get_signed(data, command_at::kPosition, 4)) * kPositionScale;
    command.velocity =
        static_cast<double>(get_signed(data, command_at::kVelocity, 3)) * kVelocityScale;
    command.kp = static_cast<double>(get_unsigned(data, command_at::kKp, 2)) * kKpScale;
  }
  if (uses_kd(command.mode)) {
    command.kd = static_cast<double>(get_unsigned(data, command_at::kKd, 2)) * kKdScale;
  }
  out = command;
  return DecodeStatus::kOk;
}

// --- drive state ----------------------------------------------------------------------------

EncodeStatus encode_drive_state(const DriveState& state, std::uint8_t node_id,
                                CanFrame& out) noexcept {
  if (!is_device_node(node_id)) return EncodeStatus::kBadNodeId;
  const auto raw_mode = static_cast<std::uint8_t>(state.mode);
  if (!is_known_mode(raw_mode)) return EncodeStatus::kUnknownMode;
  EncodeStatus status = EncodeStatus::kOk;
  std::int64_t position = 0, velocity = 0, torque = 0;
  field(status, state.position, kPositionScale, wire::kInt32, position);
  field(status, state.velocity, kVelocityScale, wire::kInt24, velocity);
  field(status, state.torque, kTorqueScale, wire::kInt16, torque);
  if (status != EncodeStatus::kOk) return status;

  CanFrame frame = wire::blank_frame(make_id(Function::kDriveState, node_id), kDriveStateLength);
  std::uint8_t* data = frame.data.data();
  data[state_at::kCounter] = state.counter;
  data[state_at::kMode] = raw_mode;
  put(data, state_at::kStatus, 2, state.status);
  put(data, state_at::kPosition, 4, position);
  put(data, state_at::kVelocity, 3, velocity);
  put(data, state_at::kTorque, 2, torque);
  put(data, state_at::kTemperature, 1, state.temperature);
  wire::seal(frame);
  out = frame;
  return EncodeStatus::kOk;
}

DecodeStatus decode_drive_state(const CanFrame& frame, std::uint8_t node_id,
                                DriveState& out) noexcept {
  const DecodeStatus status =
      wire::check_frame(frame, make_id(Function::kDriveState, node_id), kDriveStateLength);
  if (status != DecodeStatus::kOk) return status;
  if (!is_device_node(node_id)) return DecodeStatus::kWrongId;
  const std::uint8_t* data = frame.data.data();
  if (!is_known_mode(data[state_at::kMode])) return DecodeStatus::kUnknownMode;
  DriveState state;
  state.counter = data[state_at::kCounter];
  state.mode = static_cast<Mode>(data[state_at::kMode]);
  state.status = static_cast<std::uint16_t>(get_unsigned(data, state_at::kStatus, 2));
  state.position = static_cast<double>(get_signed(data, state_at::kPosition, 4)) * kPositionScale;
  state.velocity = static_cast<double>(get_signed(data, state_at::kVelocity, 3)) * kVelocityScale;
  state.torque = static_cast<double>(get_signed(data, state_at::kTorque, 2)) * kTorqueScale;
  state.temperature = static_cast<std::int8_t>(get_signed(data, state_at::kTemperature, 1));
  out = state;
  return DecodeStatus::kOk;
}

// --- IMU state ------------------------------------------------------------------------------

EncodeStatus encode_imu_state(const ImuState& state, std::uint8_t node_id, CanFrame& out) noexcept {
  if (!is_device_node(node_id)) return EncodeStatus::kBadNodeId;
  EncodeStatus status = EncodeStatus::kOk;
  std::array<std::int64_t, 4> quaternion{};
  std::array<std::int64_t, 3> gyro{}, accel{};
  for (std::size_t i = 0; i < 4; ++i) {
    field(status, state.quaternion[i], kQuaternionScale, wire::kInt16, quaternion[i]);
  }
  for (std::size_t i = 0; i < 3; ++i) {
    field(status, state.angular_velocity[i], kGyroScale, wire::kInt16, gyro[i]);
    field(status, state.linear_acceleration[i], kAccelScale, wire::kInt16, accel[i]);
  }
  if (status != EncodeStatus::kOk) return status;

  CanFrame frame = wire::blank_frame(make_id(Function::kImuState, node_id), kImuStateLength);
  std::uint8_t* data = frame.data.data();
  data[imu_at::kCounter] = state.counter;
  data[imu_at::kStatus] = state.status;
  for (std::size_t i = 0; i < 4; ++i) put(data, imu_at::kQuaternion + 2 * i, 2, quaternion[i]);
  for (std::size_t i = 0; i < 3; ++i) {
    put(data, imu_at::kGyro + 2 * i, 2, gyro[i]);
    put(data, imu_at::kAccel + 2 * i, 2, accel[i]);
  }
  wire::seal(frame);
  out = frame;
  return EncodeStatus::kOk;
}

DecodeStatus decode_imu_state(const CanFrame& frame, std::uint8_t node_id, ImuState& out) noexcept {
  const DecodeStatus status =
      wire::check_frame(frame, make_id(Function::kImuState, node_id), kImuStateLength);
  if (status != DecodeStatus::kOk) return status;
  if (!is_device_node(node_id)) return DecodeStatus::kWrongId;
  const std::uint8_t* data = frame.data.data();
  ImuState state;
  state.counter = data[imu_at::kCounter];
  state.status = data[imu_at::kStatus];
  for (std::size_t i = 0; i < 4; ++i) {
    state.quaternion[i] =
        static_cast<double>(get_signed(data, imu_at::kQuaternion + 2 * i, 2)) * kQuaternionScale;
  }
  for (std::size_t i = 0; i < 3; ++i) {
    state.angular_velocity[i] =
        static_cast<double>(get_signed(data, imu_at::kGyro + 2 * i, 2)) * kGyroScale;
    state.linear_acceleration[i] =
        static_cast<double>(get_signed(data, imu_at::kAccel + 2 * i, 2)) * kAccelScale;
  }
  out = state;
  return DecodeStatus::kOk;
}

}  // namespace legd::drivers::protocol
