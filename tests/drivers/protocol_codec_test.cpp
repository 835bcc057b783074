// legd's CAN protocol codec: expected bytes, round trips over random values, and every
// refusal of the encoders and decoders. Pure code: runs on any host.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>

#include "hex.hpp"
#include "legd/drivers/protocol/crc16.hpp"
#include "legd/drivers/protocol/ids.hpp"
#include "legd/drivers/protocol/messages.hpp"

namespace legd::drivers::protocol {
namespace {

using test::hex;
using test::reseal;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kRandomCases = 5000;

// --- identifiers and checksum ---------------------------------------------------------------

TEST(ProtocolIds, LayoutAndPriority) {
  EXPECT_EQ(make_id(Function::kSync, 0), 0x000u);
  EXPECT_EQ(make_id(Function::kDriveCommand, 3), 0x083u);
  EXPECT_EQ(make_id(Function::kDriveState, 2), 0x102u);
  EXPECT_EQ(make_id(Function::kImuState, 10), 0x18Au);
  EXPECT_EQ(make_id(Function::kImuState, 127), 0x1FFu);
  EXPECT_EQ(function_bits(0x18A), 3);
  EXPECT_EQ(node_bits(0x18A), 10);
  // Lower id wins arbitration: SYNC < every command < every drive reply < every IMU reply.
  EXPECT_LT(kSyncId, make_id(Function::kDriveCommand, 1));
  EXPECT_LT(make_id(Function::kDriveCommand, 127), make_id(Function::kDriveState, 1));
  EXPECT_LT(make_id(Function::kDriveState, 127), make_id(Function::kImuState, 1));
  EXPECT_FALSE(is_device_node(0));
  EXPECT_TRUE(is_device_node(1));
  EXPECT_TRUE(is_device_node(127));
  EXPECT_FALSE(is_device_node(128));
}

TEST(ProtocolCrc, Crc16CcittFalseCheckValue) {
  const std::string check = "123456789";
  const std::span<const std::uint8_t> bytes(reinterpret_cast<const std::uint8_t*>(check.data()),
                                            check.size());
  EXPECT_EQ(crc16(bytes), 0x29B1);
  EXPECT_EQ(crc16({}), 0xFFFF);
  // The identifier is covered: same payload, other id, other CRC.
  const std::array<std::uint8_t, 4> payload = {1, 2, 3, 4};
  EXPECT_NE(frame_crc(0x102, payload), frame_crc(0x103, payload));
}

// --- expected bytes (CRCs cross-checked with Python's binascii.crc_hqx(data, 0xFFFF)) ------

TEST(ProtocolBytes, Sync) {
  CanFrame frame;
  ASSERT_EQ(encode_sync({0x12345678}, frame), EncodeStatus::kOk);
  EXPECT_EQ(frame.id, 0x000u);
  EXPECT_TRUE(frame.fd);
  EXPECT_TRUE(frame.brs);
  EXPECT_FALSE(frame.extended);
  // version 01, reserved 00, tick 78 56 34 12, CRC a4 64 (little-endian 0x64A4)
  EXPECT_EQ(hex(frame), "01007856341264a4");
}

TEST(ProtocolBytes, DriveCommand) {
  DriveCommand command;
  command.counter = 0x2A;
  command.mode = Mode::kJointImpedance;
  command.torque = 12.5;     // 2500 = 0x09C4
  command.position = -1.5;   // -1500000 = 0xFFE91CA0
  command.velocity = 2.0;    // 20000 = 0x004E20
  command.kp = 80.0;         // 4000 = 0x0FA0
  command.kd = 2.0;          // 1000 = 0x03E8
  CanFrame frame;
  ASSERT_EQ(encode_drive_command(command, 3, frame), EncodeStatus::kOk);
  EXPECT_EQ(frame.id, 0x083u);
  EXPECT_EQ(frame.len, 20);
  EXPECT_EQ(hex(frame), "2a04c409a01ce9ff204e00a00fe803000000e825");
}

TEST(ProtocolBytes, DriveCommandUnusedFieldsAreZero) {
  DriveCommand command;
  command.counter = 1;
  command.mode = Mode::kDamping;
  command.torque = 5.0;  // not used by damping: sent as 0
  command.position = kNaN;
  command.kp = -1.0;
  command.kd = 3.0;  // 1500 = 0x05DC
  CanFrame frame;
  ASSERT_EQ(encode_drive_command(command, 1, frame), EncodeStatus::kOk);
  // counter 01, mode 02, torque/position/velocity/kp 0, kd dc05, reserved 000000
  EXPECT_EQ(hex(frame).substr(0, 36), std::string("0102") + std::string(22, '0') + "dc05000000");
  DriveCommand decoded;
  ASSERT_EQ(decode_drive_command(frame, 1, decoded), DecodeStatus::kOk);
  EXPECT_EQ(decoded.torque, 0.0);
  EXPECT_EQ(decoded.position, 0.0);
  EXPECT_EQ(decoded.kp, 0.0);
  EXPECT_DOUBLE_EQ(decoded.kd, 3.0);
}

TEST(ProtocolBytes, DriveState) {
  DriveState state;
  state.counter = 0x07;
  state.mode = Mode::kTorque;
  state.status = drive_status::kOverTemperature | drive_status::kWatchdogTripped;  // 0x0011
  state.position = 0.4;     // 400000 = 0x00061A80
  state.velocity = -0.25;   // -2500 = 0xFFF63C
  state.torque = -20.0;     // -4000 = 0xF060
  state.temperature = 45;   // 0x2D
  CanFrame frame;
  ASSERT_EQ(encode_drive_state(state, 2, frame), EncodeStatus::kOk);
  EXPECT_EQ(frame.id, 0x102u);
  EXPECT_EQ(frame.len, 16);
  EXPECT_EQ(hex(frame), "07031100801a06003cf6ff60f02dfa37");
}

TEST(ProtocolBytes, ImuState) {
  ImuState state;
  state.counter = 0xFF;
  state.status = imu_status::kOrientationInvalid;
  state.quaternion = {0.5, -0.5, 0.5, -0.5};       // +-16000 = 0x3E80 / 0xC180
  state.angular_velocity = {1.0, -2.5, 0.0};       // 800 = 0x0320, -2000 = 0xF830
  state.linear_acceleration = {0.0, 0.0, 9.81};    // 1962 = 0x07AA
  CanFrame frame;
  ASSERT_EQ(encode_imu_state(state, 10, frame), EncodeStatus::kOk);
  EXPECT_EQ(frame.id, 0x18Au);
  EXPECT_EQ(frame.len, 24);
  EXPECT_EQ(hex(frame), "ff01803e80c1803e80c1200330f8000000000000aa0746ae");
}

// --- round trips over random values within range ---------------------------------------------

class RoundTrip : public ::testing::Test {
 protected:
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  std::uint64_t bits() { return rng_(); }
  Mode mode() { return static_cast<Mode>(bits() % kModeCount); }
  std::mt19937_64 rng_{20261213};
};

// Quantisation error within half a step (and a hair of floating-point rounding).
#define EXPECT_QUANTISED(decoded, original, scale) \
  EXPECT_LE(std::abs((decoded) - (original)), (scale) * 0.5 * (1 + 1e-9)) << #original

TEST_F(RoundTrip, Sync) {
  for (int i = 0; i < kRandomCases; ++i) {
    const Sync sync{static_cast<std::uint32_t>(bits())};
    CanFrame frame;
    ASSERT_EQ(encode_sync(sync, frame), EncodeStatus::kOk);
    Sync decoded;
    ASSERT_EQ(decode_sync(frame, decoded), DecodeStatus::kOk);
    EXPECT_EQ(decoded, sync);
  }
}

TEST_F(RoundTrip, DriveCommand) {
  for (int i = 0; i < kRandomCases; ++i) {
    DriveCommand command;
    command.counter = static_cast<std::uint8_t>(bits());
    command.mode = Mode::kJointImpedance;  // every field carried
    command.torque = uniform(-163.8, 163.8);
    command.position = uniform(-2147.0, 2147.0);
    command.velocity = uniform(-838.0, 838.0);
    command.kp = uniform(0.0, 1310.0);
    command.kd = uniform(0.0, 131.0);
    const auto node = static_cast<std::uint8_t>(1 + bits() % 127);
    CanFrame frame;
    ASSERT_EQ(encode_drive_command(command, node, frame), EncodeStatus::kOk);
    DriveCommand decoded;
    ASSERT_EQ(decode_drive_command(frame, node, decoded), DecodeStatus::kOk);
    EXPECT_EQ(decoded.counter, command.counter);
    EXPECT_EQ(decoded.mode, command.mode);
    EXPECT_QUANTISED(decoded.torque, command.torque, kTorqueScale);
    EXPECT_QUANTISED(decoded.position, command.position, kPositionScale);
    EXPECT_QUANTISED(decoded.velocity, command.velocity, kVelocityScale);
    EXPECT_QUANTISED(decoded.kp, command.kp, kKpScale);
    EXPECT_QUANTISED(decoded.kd, command.kd, kKdScale);
    // Encoding the decoded command gives the same bytes: quantisation is idempotent.
    CanFrame again;
    ASSERT_EQ(encode_drive_command(decoded, node, again), EncodeStatus::kOk);
    EXPECT_EQ(again, frame);
  }
}

TEST_F(RoundTrip, DriveState) {
  for (int i = 0; i < kRandomCases; ++i) {
    DriveState state;
    state.counter = static_cast<std::uint8_t>(bits());
    state.mode = mode();
    state.status = static_cast<std::uint16_t>(bits());
    state.position = uniform(-2147.0, 2147.0);
    state.velocity = uniform(-838.0, 838.0);
    state.torque = uniform(-163.8, 163.8);
    state.temperature = static_cast<std::int8_t>(bits());
    const auto node = static_cast<std::uint8_t>(1 + bits() % 127);
    CanFrame frame;
    ASSERT_EQ(encode_drive_state(state, node, frame), EncodeStatus::kOk);
    DriveState decoded;
    ASSERT_EQ(decode_drive_state(frame, node, decoded), DecodeStatus::kOk);
    EXPECT_EQ(decoded.counter, state.counter);
    EXPECT_EQ(decoded.mode, state.mode);
    EXPECT_EQ(decoded.status, state.status);
    EXPECT_EQ(decoded.temperature, state.temperature);
    EXPECT_QUANTISED(decoded.position, state.position, kPositionScale);
    EXPECT_QUANTISED(decoded.velocity, state.velocity, kVelocityScale);
    EXPECT_QUANTISED(decoded.torque, state.torque, kTorqueScale);
  }
}

TEST_F(RoundTrip, ImuState) {
  for (int i = 0; i < kRandomCases; ++i) {
    ImuState state;
    state.counter = static_cast<std::uint8_t>(bits());
    state.status = static_cast<std::uint8_t>(bits());
    for (double& q : state.quaternion) q = uniform(-1.0, 1.0);
    for (double& w : state.angular_velocity) w = uniform(-40.9, 40.9);
    for (double& a : state.linear_acceleration) a = uniform(-163.8, 163.8);
    const auto node = static_cast<std::uint8_t>(1 + bits() % 127);
    CanFrame frame;
    ASSERT_EQ(encode_imu_state(state, node, frame), EncodeStatus::kOk);
    ImuState decoded;
    ASSERT_EQ(decode_imu_state(frame, node, decoded), DecodeStatus::kOk);
    EXPECT_EQ(decoded.counter, state.counter);
    EXPECT_EQ(decoded.status, state.status);
    for (std::size_t k = 0; k < 4; ++k) {
      EXPECT_QUANTISED(decoded.quaternion[k], state.quaternion[k], kQuaternionScale);
    }
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_QUANTISED(decoded.angular_velocity[k], state.angular_velocity[k], kGyroScale);
      EXPECT_QUANTISED(decoded.linear_acceleration[k], state.linear_acceleration[k], kAccelScale);
    }
  }
}

// Every bit pattern of the fields decodes and encodes back to the same bytes: the
// scalings lose nothing on the way from the bus and back, at the ends of every range too.
TEST_F(RoundTrip, EveryRawPatternSurvivesDecodeThenEncode) {
  for (int i = 0; i < kRandomCases; ++i) {
    const auto node = static_cast<std::uint8_t>(1 + bits() % 127);
    CanFrame frame;
    const auto randomise = [&](std::uint32_t id, std::size_t len) {
      frame = make_fd_frame(id, {});
      frame.len = static_cast<std::uint8_t>(len);
      for (std::size_t k = 0; k < len; ++k) frame.data[k] = static_cast<std::uint8_t>(bits());
    };
    randomise(make_id(Function::kDriveState, node), kDriveStateLength);
    frame.data[1] = static_cast<std::uint8_t>(mode());
    reseal(frame);
    DriveState state;
    ASSERT_EQ(decode_drive_state(frame, node, state), DecodeStatus::kOk);
    CanFrame again;
    ASSERT_EQ(encode_drive_state(state, node, again), EncodeStatus::kOk);
    EXPECT_EQ(hex(again), hex(frame));

    randomise(make_id(Function::kImuState, node), kImuStateLength);
    reseal(frame);
    ImuState imu;
    ASSERT_EQ(decode_imu_state(frame, node, imu), DecodeStatus::kOk);
    ASSERT_EQ(encode_imu_state(imu, node, again), EncodeStatus::kOk);
    EXPECT_EQ(hex(again), hex(frame));

    randomise(make_id(Function::kDriveCommand, node), kDriveCommandLength);
    frame.data[1] = static_cast<std::uint8_t>(Mode::kJointImpedance);
    frame.data[15] = frame.data[16] = frame.data[17] = 0;
    reseal(frame);
    DriveCommand command;
    ASSERT_EQ(decode_drive_command(frame, node, command), DecodeStatus::kOk);
    ASSERT_EQ(encode_drive_command(command, node, again), EncodeStatus::kOk);
    EXPECT_EQ(hex(again), hex(frame));
  }
}

// Random bytes under every protocol id and length: decoders never read out of bounds
// (UBSan/ASan builds) and accept only what carries a valid checksum.
TEST_F(RoundTrip, RandomFramesAreRefusedUnlessSealed) {
  int accepted = 0;
  for (int i = 0; i < 20 * kRandomCases; ++i) {
    CanFrame frame = make_fd_frame(static_cast<std::uint32_t>(bits() % 0x200), {});
    frame.len = kCanFdLengthByDlc[bits() % 16];
    for (std::size_t k = 0; k < frame.len; ++k) frame.data[k] = static_cast<std::uint8_t>(bits());
    const std::uint8_t node = node_bits(frame.id);
    DriveState state;
    DriveCommand command;
    ImuState imu;
    Sync sync;
    const DecodeStatus statuses[] = {decode_drive_state(frame, node, state),
                                     decode_drive_command(frame, node, command),
                                     decode_imu_state(frame, node, imu), decode_sync(frame, sync)};
    for (DecodeStatus status : statuses) {
      if (status == DecodeStatus::kOk) {
        ++accepted;
        EXPECT_EQ(frame_crc(frame.id, {frame.data.data(), frame.len - 2U}),
                  frame.data[frame.len - 2U] | (frame.data[frame.len - 1U] << 8));
      }
    }
  }
  EXPECT_LT(accepted, 10);  // about 1 in 65536 of the right id and length
}

// The ranges cover the robot's limits (shared/robot/anymal-b.md) and the margins.
TEST(ProtocolRanges, CoverTheRobotWithMargin) {
  EXPECT_LE(kPositionScale, 2e-5);
  EXPECT_LE(kVelocityScale, 1e-3);
  EXPECT_LE(kTorqueScale, 1e-2);
  EXPECT_GE(2147483647 * kPositionScale, 9.42 * 100);
  EXPECT_GE(8388607 * kVelocityScale, 50.0);
  EXPECT_GE(32767 * kTorqueScale, 80.0);
  EXPECT_GE(32767 * kGyroScale, 2000.0 * M_PI / 180.0);  // +-2000 deg/s gyro
  EXPECT_GE(32767 * kAccelScale, 16 * 9.80665);          // +-16 g accelerometer
  EXPECT_GE(32767 * kQuaternionScale, 1.0);
}

// --- encoders refuse ---------------------------------------------------------------------

DriveCommand impedance_command() {
  DriveCommand command;
  command.counter = 9;
  command.mode = Mode::kJointImpedance;
  command.torque = 1.0;
  command.position = 0.5;
  command.velocity = 0.1;
  command.kp = 50.0;
  command.kd = 1.0;
  return command;
}

EncodeStatus encode_with(void (*edit)(DriveCommand&)) {
  DriveCommand command = impedance_command();
  edit(command);
  CanFrame frame;
  frame.id = 0x555;  // sentinel: a refused encode leaves the frame alone
  const EncodeStatus status = encode_drive_command(command, 1, frame);
  if (status != EncodeStatus::kOk) {
    EXPECT_EQ(frame.id, 0x555u);
  }
  return status;
}

TEST(ProtocolEncode, CommandRefusesNonFiniteAndOutOfRange) {
  EXPECT_EQ(encode_with([](DriveCommand&) {}), EncodeStatus::kOk);
  EXPECT_EQ(encode_with([](DriveCommand& c) { c.torque = kNaN; }), EncodeStatus::kNotFinite);
  EXPECT_EQ(encode_with([](DriveCommand& c) { c.position = kInf; }), EncodeStatus::kNotFinite);
  EXPECT_EQ(encode_with([](DriveCommand& c) { c.velocity = -kInf; }), EncodeStatus::kNotFinite);
  EXPECT_EQ(encode_with([](DriveCommand& c) { c.kp = kNaN; }), EncodeStatus::kNotFinite);
  EXPECT_EQ(encode_with([](DriveCommand& c) { c.kd = kNaN; }), EncodeStatus::kNotFinite);
  // The largest value of a field is accepted, the next step is refused: no saturation.
  EXPECT_EQ(encode_with([](DriveCommand& c) { c.torque = 163.835; }), EncodeStatus::kOk);
  EXPECT_EQ(encode_with([](DriveCommand& c) { c.torque = 163.845; }), EncodeStatus::kOutOfRange);
  EXPECT_EQ(encode_with([](DriveCommand& c) { c.torque = -163.84; }), EncodeStatus::kOk);
  EXPECT_EQ(encode_with([](DriveCommand& c) { c.torque = -163.85; }), EncodeStatus::kOutOfRange);
  EXPECT_EQ(encode_with([](DriveCommand& c) { c.position = 2147.5; }), EncodeStatus::kOutOfRange);
  EXPECT_EQ(encode_with([](DriveCommand& c) { c.position = -1e300; }), EncodeStatus::kOutOfRange);
  EXPECT_EQ(encode_with([](DriveCommand& c) { c.velocity = 838.9; }), EncodeStatus::kOutOfRange);
  EXPECT_EQ(encode_with([](DriveCommand& c) { c.kp = -0.5; }), EncodeStatus::kOutOfRange);
  EXPECT_EQ(encode_with([](DriveCommand& c) { c.kp = 1311.0; }), EncodeStatus::kOutOfRange);
  EXPECT_EQ(encode_with([](DriveCommand& c) { c.kd = -0.01; }), EncodeStatus::kOutOfRange);
  EXPECT_EQ(encode_with([](DriveCommand& c) { c.kd = 131.1; }), EncodeStatus::kOutOfRange);
  EXPECT_EQ(encode_with([](DriveCommand& c) { c.mode = static_cast<Mode>(5); }),
            EncodeStatus::kUnknownMode);
  // A field the mode does not carry is not checked (and is sent as 0).
  EXPECT_EQ(encode_with([](DriveCommand& c) { c.mode = Mode::kTorque; c.kp = kNaN; }),
            EncodeStatus::kOk);
  EXPECT_EQ(encode_with([](DriveCommand& c) { c.mode = Mode::kOff; c.torque = 1e9; }),
            EncodeStatus::kOk);
}

TEST(ProtocolEncode, RefusesBadNodeIds) {
  CanFrame frame;
  EXPECT_EQ(encode_drive_command(impedance_command(), 0, frame), EncodeStatus::kBadNodeId);
  EXPECT_EQ(encode_drive_command(impedance_command(), 128, frame), EncodeStatus::kBadNodeId);
  EXPECT_EQ(encode_drive_state({}, 0, frame), EncodeStatus::kBadNodeId);
  EXPECT_EQ(encode_imu_state({}, 200, frame), EncodeStatus::kBadNodeId);
}

TEST(ProtocolEncode, StateRefusesNonFiniteAndOutOfRange) {
  CanFrame frame;
  DriveState state;
  state.position = kNaN;
  EXPECT_EQ(encode_drive_state(state, 1, frame), EncodeStatus::kNotFinite);
  state.position = 0.0;
  state.torque = 200.0;
  EXPECT_EQ(encode_drive_state(state, 1, frame), EncodeStatus::kOutOfRange);
  state.torque = 0.0;
  state.velocity = -900.0;
  EXPECT_EQ(encode_drive_state(state, 1, frame), EncodeStatus::kOutOfRange);
  state.velocity = 0.0;
  state.mode = static_cast<Mode>(200);
  EXPECT_EQ(encode_drive_state(state, 1, frame), EncodeStatus::kUnknownMode);

  ImuState imu;
  imu.quaternion[2] = 1.03;
  EXPECT_EQ(encode_imu_state(imu, 1, frame), EncodeStatus::kOutOfRange);
  imu.quaternion[2] = 0.0;
  imu.angular_velocity[0] = 41.0;  // beyond +-40.96 rad/s
  EXPECT_EQ(encode_imu_state(imu, 1, frame), EncodeStatus::kOutOfRange);
  imu.angular_velocity[0] = 0.0;
  imu.linear_acceleration[1] = kNaN;
  EXPECT_EQ(encode_imu_state(imu, 1, frame), EncodeStatus::kNotFinite);
}

// --- decoders refuse -----------------------------------------------------------------------

struct Sample {
  const char* name;
  CanFrame frame;
  std::uint8_t node;
  std::size_t mode_byte;  // 0: none
};

DecodeStatus decode_any(const CanFrame& frame, std::uint8_t node) {
  switch (function_bits(frame.id)) {
    case 0: { Sync out; return decode_sync(frame, out); }
    case 1: { DriveCommand out; return decode_drive_command(frame, node, out); }
    case 2: { DriveState out; return decode_drive_state(frame, node, out); }
    default: { ImuState out; return decode_imu_state(frame, node, out); }
  }
}

std::vector<Sample> samples() {
  std::vector<Sample> out;
  CanFrame frame;
  EXPECT_EQ(encode_sync({77}, frame), EncodeStatus::kOk);
  out.push_back({"sync", frame, 0, 0});
  EXPECT_EQ(encode_drive_command(impedance_command(), 5, frame), EncodeStatus::kOk);
  out.push_back({"command", frame, 5, 1});
  DriveState state;
  state.position = 1.0;
  EXPECT_EQ(encode_drive_state(state, 6, frame), EncodeStatus::kOk);
  out.push_back({"state", frame, 6, 1});
  EXPECT_EQ(encode_imu_state({}, 10, frame), EncodeStatus::kOk);
  out.push_back({"imu", frame, 10, 0});
  return out;
}

TEST(ProtocolDecode, AcceptsTheSamples) {
  for (const Sample& s : samples()) EXPECT_EQ(decode_any(s.frame, s.node), DecodeStatus::kOk) << s.name;
}

TEST(ProtocolDecode, RefusesWrongLength) {
  for (const Sample& s : samples()) {
    for (std::size_t len : kCanFdLengthByDlc) {  // every other valid FD length
      if (len == s.frame.len) continue;
      CanFrame frame = s.frame;
      frame.len = static_cast<std::uint8_t>(len);
      if (len >= 2) reseal(frame);  // a consistent CRC: only the length is wrong
      EXPECT_EQ(decode_any(frame, s.node), DecodeStatus::kWrongLength) << s.name << " " << len;
    }
  }
}

TEST(ProtocolDecode, RefusesWrongId) {
  for (const Sample& s : samples()) {
    // Another node's frame, resealed so the CRC matches its id.
    CanFrame other = s.frame;
    other.id = s.frame.id + 1;
    reseal(other);
    EXPECT_EQ(decode_any(other, s.node), DecodeStatus::kWrongId) << s.name;
  }
  // A drive reply is not an IMU reply, even with the right length and a valid CRC.
  CanFrame frame;
  ASSERT_EQ(encode_drive_state({}, 10, frame), EncodeStatus::kOk);
  frame.len = kImuStateLength;
  ImuState imu;
  EXPECT_EQ(decode_imu_state(frame, 10, imu), DecodeStatus::kWrongId);
  DriveCommand command;
  ASSERT_EQ(encode_drive_command(impedance_command(), 5, frame), EncodeStatus::kOk);
  EXPECT_EQ(decode_drive_command(frame, 4, command), DecodeStatus::kWrongId);
}

TEST(ProtocolDecode, RefusesEverySingleByteCorruption) {
  for (const Sample& s : samples()) {
    for (std::size_t i = 0; i < s.frame.len; ++i) {
      for (std::uint8_t flip : {0x01, 0x80, 0xFF}) {
        CanFrame frame = s.frame;
        frame.data[i] ^= flip;
        EXPECT_EQ(decode_any(frame, s.node), DecodeStatus::kBadChecksum)
            << s.name << " byte " << i << " ^ " << int{flip};
      }
    }
  }
}

TEST(ProtocolDecode, RefusesUnknownMode) {
  for (const Sample& s : samples()) {
    if (s.mode_byte == 0) continue;
    for (std::uint8_t mode : {5, 6, 0x80, 0xFF}) {
      CanFrame frame = s.frame;
      frame.data[s.mode_byte] = mode;
      reseal(frame);
      EXPECT_EQ(decode_any(frame, s.node), DecodeStatus::kUnknownMode) << s.name;
    }
  }
}

TEST(ProtocolDecode, RefusesClassicExtendedAndErrorFrames) {
  for (const Sample& s : samples()) {
    CanFrame classic = s.frame;
    classic.fd = false;
    classic.brs = false;
    EXPECT_EQ(decode_any(classic, s.node), DecodeStatus::kWrongFormat) << s.name;
    CanFrame extended = s.frame;
    extended.extended = true;
    EXPECT_EQ(decode_any(extended, s.node), DecodeStatus::kWrongFormat) << s.name;
    CanFrame error = s.frame;
    error.error = true;
    EXPECT_EQ(decode_any(error, s.node), DecodeStatus::kWrongFormat) << s.name;
    // Without bit rate switch it is still the same frame.
    CanFrame slow = s.frame;
    slow.brs = false;
    EXPECT_EQ(decode_any(slow, s.node), DecodeStatus::kOk) << s.name;
  }
}

TEST(ProtocolDecode, RefusesReservedBytesAndOtherVersions) {
  CanFrame frame;
  ASSERT_EQ(encode_drive_command(impedance_command(), 5, frame), EncodeStatus::kOk);
  // Byte 15 is the flags (bit 0 ARM, the rest reserved), 16 and 17 are reserved.
  for (std::size_t i = 15; i < 18; ++i) {
    CanFrame bad = frame;
    bad.data[i] = i == 15 ? 0x02 : 1;
    reseal(bad);
    DriveCommand out;
    EXPECT_EQ(decode_drive_command(bad, 5, out), DecodeStatus::kReservedNotZero) << i;
  }
  ASSERT_EQ(encode_sync({1}, frame), EncodeStatus::kOk);
  CanFrame version = frame;
  version.data[0] = 2;
  reseal(version);
  Sync sync;
  EXPECT_EQ(decode_sync(version, sync), DecodeStatus::kBadVersion);
  CanFrame reserved = frame;
  reserved.data[1] = 1;
  reseal(reserved);
  EXPECT_EQ(decode_sync(reserved, sync), DecodeStatus::kReservedNotZero);
}

TEST(ProtocolDecode, LeavesOutputUntouchedOnRefusal) {
  CanFrame frame;
  DriveState state;
  state.position = 2.0;
  ASSERT_EQ(encode_drive_state(state, 6, frame), EncodeStatus::kOk);
  frame.data[4] ^= 1;
  DriveState out;
  out.position = -7.0;
  out.temperature = 99;
  EXPECT_EQ(decode_drive_state(frame, 6, out), DecodeStatus::kBadChecksum);
  EXPECT_EQ(out.position, -7.0);
  EXPECT_EQ(out.temperature, 99);
}

TEST(ProtocolStrings, EveryStatusHasAName) {
  EXPECT_STREQ(to_string(DecodeStatus::kBadChecksum), "bad checksum");
  EXPECT_STREQ(to_string(EncodeStatus::kOutOfRange), "value out of the field's range");
  EXPECT_STREQ(to_string(Mode::kJointImpedance), "joint_impedance");
}

}  // namespace
}  // namespace legd::drivers::protocol
