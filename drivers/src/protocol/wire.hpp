#pragma once
// Private to legd::drivers: little-endian field access and quantisation for the protocol
// codec. Real-time safe: no allocation, no exception.

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "legd/drivers/can_frame.hpp"
#include "legd/drivers/protocol/crc16.hpp"
#include "legd/drivers/protocol/messages.hpp"

namespace legd::drivers::protocol::wire {

/// Bounds of a field's raw integer.
struct Range {
  std::int64_t min;
  std::int64_t max;
};
inline constexpr Range kInt16{-32768, 32767};
inline constexpr Range kInt24{-8388608, 8388607};
inline constexpr Range kInt32{-2147483648LL, 2147483647LL};
inline constexpr Range kUint16{0, 65535};

/// raw = round(value / scale), half away from zero. Refuses a value that is not finite or
/// whose raw integer falls outside `range`; `raw` is written only on kOk.
inline EncodeStatus quantise(double value, double scale, Range range, std::int64_t& raw) noexcept {
  if (!std::isfinite(value)) return EncodeStatus::kNotFinite;
  const double rounded = std::round(value / scale);
  if (!(rounded >= static_cast<double>(range.min) && rounded <= static_cast<double>(range.max))) {
    return EncodeStatus::kOutOfRange;
  }
  raw = static_cast<std::int64_t>(rounded);
  return EncodeStatus::kOk;
}

/// Writes the low `bytes` bytes of `value`, little-endian, at data[offset].
inline void put(std::uint8_t* data, std::size_t offset, std::size_t bytes, std::int64_t value) noexcept {
  const auto bits = static_cast<std::uint64_t>(value);
  for (std::size_t i = 0; i < bytes; ++i) {
    data[offset + i] = static_cast<std::uint8_t>((bits >> (8 * i)) & 0xFFU);
  }
}

/// Reads `bytes` bytes little-endian at data[offset], unsigned.
inline std::uint64_t get_unsigned(const std::uint8_t* data, std::size_t offset, std::size_t bytes) noexcept {
  std::uint64_t value = 0;
  for (std::size_t i = 0; i < bytes; ++i) value |= static_cast<std::uint64_t>(data[offset + i]) << (8 * i);
  return value;
}

/// Reads `bytes` bytes little-endian at data[offset], two's complement (sign-extended).
inline std::int64_t get_signed(const std::uint8_t* data, std::size_t offset, std::size_t bytes) noexcept {
  const std::uint64_t value = get_unsigned(data, offset, bytes);
  const std::uint64_t sign = 1ULL << (8 * bytes - 1);
  return static_cast<std::int64_t>((value ^ sign) - sign);
}

/// Completes `frame` (id and payload already written up to len - 2): appends the CRC.
inline void seal(CanFrame& frame) noexcept {
  const std::uint16_t crc =
      frame_crc(frame.id, {frame.data.data(), static_cast<std::size_t>(frame.len) - 2});
  put(frame.data.data(), frame.len - 2U, 2, crc);
}

/// A blank FD frame with bit rate switch, identifier `id` and `len` payload bytes of 0.
inline CanFrame blank_frame(std::uint32_t id, std::size_t len) noexcept {
  CanFrame frame;
  frame.id = id;
  frame.fd = true;
  frame.brs = true;
  frame.len = static_cast<std::uint8_t>(len);
  return frame;
}

/// The checks every decoder starts with, in order: format, identifier, length, checksum.
inline DecodeStatus check_frame(const CanFrame& frame, std::uint32_t id, std::size_t len) noexcept {
  if (!frame.fd || frame.extended || frame.error) return DecodeStatus::kWrongFormat;
  if (frame.id != id) return DecodeStatus::kWrongId;
  if (frame.len != len) return DecodeStatus::kWrongLength;
  const auto stored = static_cast<std::uint16_t>(get_unsigned(frame.data.data(), len - 2, 2));
  if (frame_crc(frame.id, {frame.data.data(), len - 2}) != stored) return DecodeStatus::kBadChecksum;
  return DecodeStatus::kOk;
}

}  // namespace legd::drivers::protocol::wire
