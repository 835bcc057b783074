#pragma once
// legd's CAN protocol: the four frames, their scalings, and pure encoders/decoders
// (docs/can-protocol.md has the byte layouts).
//
// Everything here is real-time safe: no I/O, no allocation, no exception (noexcept), no
// global state. Encoders refuse (return a status, leave `out` untouched) any value that
// is not finite or does not fit its field, so nothing unsafe is ever put on the bus;
// they never saturate. Decoders check the frame's format, identifier, length, checksum,
// reserved bytes and enumerations, and write `out` only when everything holds.
//
// Units are SI: rad, rad/s, Nm, Nm/rad, Nm s/rad, m/s^2; temperature in degC.

#include <array>
#include <cstddef>
#include <cstdint>

#include "legd/drivers/can_frame.hpp"
#include "legd/drivers/protocol/ids.hpp"

namespace legd::drivers::protocol {

/// Protocol version carried by SYNC.
inline constexpr std::uint8_t kProtocolVersion = 1;

// --- payload lengths [bytes] (all valid CAN FD lengths) ---------------------------------
inline constexpr std::size_t kSyncLength = 8;
inline constexpr std::size_t kDriveCommandLength = 20;
inline constexpr std::size_t kDriveStateLength = 16;
inline constexpr std::size_t kImuStateLength = 24;

// --- scalings: physical value = raw integer * scale --------------------------------------
inline constexpr double kPositionScale = 1e-6;      ///< [rad] int32: +-2147.48 rad
inline constexpr double kVelocityScale = 1e-4;      ///< [rad/s] int24: +-838.86 rad/s
inline constexpr double kTorqueScale = 5e-3;        ///< [Nm] int16: +-163.835 Nm
inline constexpr double kKpScale = 2e-2;            ///< [Nm/rad] uint16: 0..1310.7
inline constexpr double kKdScale = 2e-3;            ///< [Nm s/rad] uint16: 0..131.07
inline constexpr double kQuaternionScale = 1.0 / 32000.0;  ///< [-] int16: +-1.0240
inline constexpr double kGyroScale = 1.25e-3;       ///< [rad/s] int16: +-40.96 rad/s (2347 deg/s)
inline constexpr double kAccelScale = 5e-3;         ///< [m/s^2] int16: +-163.8 m/s^2 (16.7 g)

/// Drive control modes, as commanded and as reported in force.
enum class Mode : std::uint8_t {
  kOff = 0,             ///< power stage off, no torque
  kFreeze = 1,          ///< hold the position at the moment of entry with the drive's own gains
  kDamping = 2,         ///< tau = -kd * dq
  kTorque = 3,          ///< tau = tau_ff
  kJointImpedance = 4,  ///< tau = tau_ff + kp (q_des - q) + kd (dq_des - dq)
};
inline constexpr std::uint8_t kModeCount = 5;

[[nodiscard]] constexpr bool is_known_mode(std::uint8_t raw) noexcept { return raw < kModeCount; }

/// Drive status/fault bits (DriveState::status).
namespace drive_status {
inline constexpr std::uint16_t kOverTemperature = 1U << 0;
inline constexpr std::uint16_t kOverCurrent = 1U << 1;
inline constexpr std::uint16_t kSupplyVoltage = 1U << 2;    ///< under- or over-voltage
inline constexpr std::uint16_t kEncoderFault = 1U << 3;
/// Not armed: the watchdog tripped (commands stopped) or the drive never was armed since
/// power-up. It then obeys off and damping commands only, until a command with the ARM
/// flag (DriveCommand::arm) re-arms it (docs/can-protocol.md, "Re-arm").
inline constexpr std::uint16_t kWatchdogTripped = 1U << 4;
inline constexpr std::uint16_t kCommandRejected = 1U << 5;  ///< last command malformed or stale
inline constexpr std::uint16_t kPositionLimit = 1U << 6;
inline constexpr std::uint16_t kSaturated = 1U << 7;        ///< a reading hit its field's range
}  // namespace drive_status

/// IMU status bits (ImuState::status).
namespace imu_status {
inline constexpr std::uint8_t kOrientationInvalid = 1U << 0;  ///< filter not converged
inline constexpr std::uint8_t kGyroSaturated = 1U << 1;
inline constexpr std::uint8_t kAccelSaturated = 1U << 2;
inline constexpr std::uint8_t kSensorFault = 1U << 3;
}  // namespace imu_status

/// host -> all devices of a bus, once per tick.
struct Sync {
  std::uint32_t tick = 0;  ///< the host's tick counter; replies echo its low 8 bits
  friend constexpr bool operator==(const Sync&, const Sync&) = default;
};

/// Drive command byte 15: flags. Bit 0: ARM (re-arm a drive whose watchdog tripped).
inline constexpr std::uint8_t kCommandFlagArm = 0x01;

/// host -> one drive. Fields a mode does not use are sent as 0 and decoded as 0:
/// off, freeze: none; damping: kd; torque: torque; joint impedance: all.
struct DriveCommand {
  std::uint8_t counter = 0;  ///< incremented per command; the drive applies only newer ones
  Mode mode = Mode::kOff;
  /// ARM: the host re-arms a drive that is not armed (watchdog tripped, or since
  /// power-up); an explicit decision, never sent by default.
  bool arm = false;
  double torque = 0.0;    ///< [Nm] feed-forward joint torque
  double position = 0.0;  ///< [rad] q_des
  double velocity = 0.0;  ///< [rad/s] dq_des
  double kp = 0.0;        ///< [Nm/rad] >= 0
  double kd = 0.0;        ///< [Nm s/rad] >= 0
  friend constexpr bool operator==(const DriveCommand&, const DriveCommand&) = default;
};

/// drive -> host, the answer to a SYNC.
struct DriveState {
  std::uint8_t counter = 0;  ///< low 8 bits of the SYNC tick this answers
  Mode mode = Mode::kOff;    ///< mode in force
  std::uint16_t status = 0;  ///< drive_status bits
  double position = 0.0;     ///< [rad] joint (output-side) position
  double velocity = 0.0;     ///< [rad/s]
  double torque = 0.0;       ///< [Nm] joint torque from the spring deflection
  std::int8_t temperature = 0;  ///< [degC] winding temperature, whole degrees
  friend constexpr bool operator==(const DriveState&, const DriveState&) = default;
};

/// IMU -> host, the answer to a SYNC. Vectors in the IMU frame I (imu_link).
struct ImuState {
  std::uint8_t counter = 0;  ///< low 8 bits of the SYNC tick this answers
  std::uint8_t status = 0;   ///< imu_status bits
  std::array<double, 4> quaternion{1.0, 0.0, 0.0, 0.0};  ///< R_WI as (w, x, y, z)
  std::array<double, 3> angular_velocity{};   ///< [rad/s] of I relative to W, in I
  std::array<double, 3> linear_acceleration{};  ///< [m/s^2] specific force in I
  friend constexpr bool operator==(const ImuState&, const ImuState&) = default;
};

enum class EncodeStatus : std::uint8_t {
  kOk = 0,
  kNotFinite,    ///< NaN or infinity in a field the frame carries
  kOutOfRange,   ///< a value that does not fit its field (or kp/kd < 0)
  kUnknownMode,  ///< a Mode outside the enumeration
  kBadNodeId,    ///< node id not 1..127
};

enum class DecodeStatus : std::uint8_t {
  kOk = 0,
  kWrongFormat,      ///< not a CAN FD frame with an 11-bit identifier (or an error frame)
  kWrongId,          ///< identifier is not this frame type for this node
  kWrongLength,      ///< payload length is not the frame type's
  kBadChecksum,      ///< CRC-16 mismatch
  kUnknownMode,      ///< mode byte outside the enumeration
  kBadVersion,       ///< SYNC of another protocol version
  kReservedNotZero,  ///< a reserved byte is not 0
};

[[nodiscard]] const char* to_string(EncodeStatus status) noexcept;
[[nodiscard]] const char* to_string(DecodeStatus status) noexcept;
[[nodiscard]] const char* to_string(Mode mode) noexcept;

// --- encoders: CAN FD frames with bit rate switch; `out` is written only on kOk ---------
[[nodiscard]] EncodeStatus encode_sync(const Sync& sync, CanFrame& out) noexcept;
[[nodiscard]] EncodeStatus encode_drive_command(const DriveCommand& command, std::uint8_t node_id,
                                                CanFrame& out) noexcept;
[[nodiscard]] EncodeStatus encode_drive_state(const DriveState& state, std::uint8_t node_id,
                                              CanFrame& out) noexcept;
[[nodiscard]] EncodeStatus encode_imu_state(const ImuState& state, std::uint8_t node_id,
                                            CanFrame& out) noexcept;

// --- decoders: `out` is written only on kOk ---------------------------------------------
[[nodiscard]] DecodeStatus decode_sync(const CanFrame& frame, Sync& out) noexcept;
/// `node_id`: the drive the frame must be addressed to.
[[nodiscard]] DecodeStatus decode_drive_command(const CanFrame& frame, std::uint8_t node_id,
                                                DriveCommand& out) noexcept;
/// `node_id`: the drive the frame must come from.
[[nodiscard]] DecodeStatus decode_drive_state(const CanFrame& frame, std::uint8_t node_id,
                                              DriveState& out) noexcept;
/// `node_id`: the IMU the frame must come from.
[[nodiscard]] DecodeStatus decode_imu_state(const CanFrame& frame, std::uint8_t node_id,
                                            ImuState& out) noexcept;

}  // namespace legd::drivers::protocol
