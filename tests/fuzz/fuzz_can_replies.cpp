// Fuzz target: the pure CAN protocol decoders (drive state, IMU state, SYNC, drive
// command) on any frame. Properties, beyond "no crash, no UB, no read past len":
//   - a decoder writes its output only when it returns kOk (a sentinel survives);
//   - what decodes is in range: a known mode, finite values within the field ranges of
//     docs/can-protocol.md;
//   - decoding is exact: encoding the decoded value for the same node gives the same id,
//     length and payload bytes (so no two frames decode alike and nothing is lost).
// Input: flags byte (fd, brs, extended, error), id (u32), len (u8, any value up to 255),
// the node to decode for, then the payload.
#include <cmath>

#include "fuzz_support.hpp"
#include "legd/drivers/protocol/messages.hpp"

namespace {

using namespace legd::drivers;
using namespace legd::drivers::protocol;

bool same_wire(const CanFrame& a, const CanFrame& b) {
  return a.id == b.id && a.extended == b.extended && a.fd == b.fd && a.len == b.len &&
         std::equal(a.payload().begin(), a.payload().end(), b.payload().begin());
}

bool within(double v, double bound) { return std::isfinite(v) && std::abs(v) <= bound; }

void drive_state(const CanFrame& frame, std::uint8_t node) {
  DriveState sentinel;
  sentinel.temperature = 99;
  sentinel.position = 12345.0;
  DriveState out = sentinel;
  if (decode_drive_state(frame, node, out) != DecodeStatus::kOk) {
    LEGD_FUZZ_CHECK(out == sentinel);
    return;
  }
  LEGD_FUZZ_CHECK(is_known_mode(static_cast<std::uint8_t>(out.mode)));
  LEGD_FUZZ_CHECK(within(out.position, 2147.483648));
  LEGD_FUZZ_CHECK(within(out.velocity, 838.8608));
  LEGD_FUZZ_CHECK(within(out.torque, 163.84));
  CanFrame again;
  LEGD_FUZZ_CHECK(encode_drive_state(out, node, again) == EncodeStatus::kOk);
  LEGD_FUZZ_CHECK(same_wire(frame, again));
}

void imu_state(const CanFrame& frame, std::uint8_t node) {
  ImuState sentinel;
  sentinel.status = 0xEE;
  ImuState out = sentinel;
  if (decode_imu_state(frame, node, out) != DecodeStatus::kOk) {
    LEGD_FUZZ_CHECK(out == sentinel);
    return;
  }
  for (double q : out.quaternion) LEGD_FUZZ_CHECK(within(q, 1.025));
  for (double w : out.angular_velocity) LEGD_FUZZ_CHECK(within(w, 40.97));
  for (double a : out.linear_acceleration) LEGD_FUZZ_CHECK(within(a, 163.85));
  CanFrame again;
  LEGD_FUZZ_CHECK(encode_imu_state(out, node, again) == EncodeStatus::kOk);
  LEGD_FUZZ_CHECK(same_wire(frame, again));
}

void sync(const CanFrame& frame) {
  Sync out{0xDEADBEEF};
  if (decode_sync(frame, out) != DecodeStatus::kOk) {
    LEGD_FUZZ_CHECK(out.tick == 0xDEADBEEF);
    return;
  }
  CanFrame again;
  LEGD_FUZZ_CHECK(encode_sync(out, again) == EncodeStatus::kOk);
  LEGD_FUZZ_CHECK(same_wire(frame, again));
}

void drive_command(const CanFrame& frame, std::uint8_t node) {
  DriveCommand sentinel;
  sentinel.kp = -1.0;
  DriveCommand out = sentinel;
  if (decode_drive_command(frame, node, out) != DecodeStatus::kOk) {
    LEGD_FUZZ_CHECK(out == sentinel);
    return;
  }
  LEGD_FUZZ_CHECK(is_known_mode(static_cast<std::uint8_t>(out.mode)));
  LEGD_FUZZ_CHECK(within(out.torque, 163.84) && within(out.position, 2147.483648) &&
                  within(out.velocity, 838.8608));
  LEGD_FUZZ_CHECK(std::isfinite(out.kp) && out.kp >= 0.0 && std::isfinite(out.kd) && out.kd >= 0.0);
  // Fields the mode does not use decode as 0 (docs/can-protocol.md), so a drive never
  // acts on a value its mode was not meant to carry.
  if (out.mode != Mode::kJointImpedance) {
    LEGD_FUZZ_CHECK(out.position == 0.0 && out.velocity == 0.0 && out.kp == 0.0);
    if (out.mode != Mode::kTorque) LEGD_FUZZ_CHECK(out.torque == 0.0);
    if (out.mode != Mode::kDamping) LEGD_FUZZ_CHECK(out.kd == 0.0);
  }
  // Unused fields are not compared byte for byte: the encoder writes 0 there, and a
  // decoder that reads only what the mode uses may accept other bytes in them.
  CanFrame again;
  LEGD_FUZZ_CHECK(encode_drive_command(out, node, again) == EncodeStatus::kOk);
  DriveCommand twice;
  LEGD_FUZZ_CHECK(decode_drive_command(again, node, twice) == DecodeStatus::kOk && twice == out);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  legd::fuzz::Bytes in(data, size);
  const std::uint8_t flags = in.u8();
  CanFrame frame;
  frame.fd = (flags & 1U) == 0;  // mostly FD frames, as the protocol's
  frame.brs = (flags & 2U) == 0;
  frame.extended = (flags & 4U) != 0;
  frame.error = (flags & 8U) != 0;
  // Mostly ids of the protocol's functions; sometimes any 32-bit value.
  frame.id = (flags & 16U) != 0 ? in.u32() : in.u16() & 0x7FFU;
  frame.len = in.u8();
  const std::uint8_t node = (flags & 32U) != 0 ? in.u8() : node_bits(frame.id);
  in.copy(frame.data);

  drive_state(frame, node);
  imu_state(frame, node);
  sync(frame);
  drive_command(frame, node);
  return 0;
}
