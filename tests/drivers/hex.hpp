#pragma once
// Test helpers for protocol frames: payload as a hex string, re-sealing a tampered frame.

#include <cstdio>
#include <string>

#include "legd/drivers/can_frame.hpp"
#include "legd/drivers/protocol/crc16.hpp"

namespace legd::drivers::test {

/// The payload as lowercase hex, e.g. "01007856341264a4".
inline std::string hex(const CanFrame& frame) {
  std::string text;
  char byte[3];
  for (std::uint8_t value : frame.payload()) {
    std::snprintf(byte, sizeof(byte), "%02x", value);
    text += byte;
  }
  return text;
}

/// Rewrites the CRC of a protocol frame after a test changed its bytes, so that only the
/// change itself (not the checksum) is what a decoder sees.
inline void reseal(CanFrame& frame) {
  const std::uint16_t crc = protocol::frame_crc(frame.id, {frame.data.data(), frame.len - 2U});
  frame.data[frame.len - 2U] = static_cast<std::uint8_t>(crc & 0xFFU);
  frame.data[frame.len - 1U] = static_cast<std::uint8_t>(crc >> 8);
}

}  // namespace legd::drivers::test
