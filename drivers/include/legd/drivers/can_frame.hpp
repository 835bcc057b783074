#pragma once
// One CAN or CAN FD frame as a plain value, and the length rules of CAN FD.
//
// Everything in this header is real-time safe: constexpr or inline, no allocation, no
// system call, no exception. It knows nothing of sockets; SocketCanBus turns a CanFrame
// into the kernel's struct can_frame / struct canfd_frame and back.

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <type_traits>

#include "legd/common/check.hpp"

namespace legd::drivers {

/// Largest payload of a classic CAN frame [bytes].
inline constexpr std::size_t kCanMaxLength = 8;
/// Largest payload of a CAN FD frame [bytes].
inline constexpr std::size_t kCanFdMaxLength = 64;
/// Largest standard (11-bit) identifier.
inline constexpr std::uint32_t kCanMaxStandardId = 0x7FF;
/// Largest extended (29-bit) identifier.
inline constexpr std::uint32_t kCanMaxExtendedId = 0x1FFFFFFF;

/// Payload length [bytes] for each CAN FD data length code (DLC 0..15). Classic CAN uses
/// DLC 0..8 with the same meaning.
inline constexpr std::array<std::uint8_t, 16> kCanFdLengthByDlc = {0,  1,  2,  3,  4,  5,
                                                                    6,  7,  8,  12, 16, 20,
                                                                    24, 32, 48, 64};

/// True if a CAN FD frame can carry exactly `length` bytes: 0..8, 12, 16, 20, 24, 32, 48, 64.
/// A CAN FD controller sends only these; any other length is padded up by hardware, so
/// SocketCanBus refuses to send it rather than let the receiver see a different length.
constexpr bool is_valid_fd_length(std::size_t length) {
  return std::find(kCanFdLengthByDlc.begin(), kCanFdLengthByDlc.end(), length) !=
         kCanFdLengthByDlc.end();
}

/// The smallest valid CAN FD length >= `length` [bytes], e.g. 9 -> 12, 33 -> 48.
/// Lengths above 64 give 64. Use it to pad a payload before sending.
constexpr std::size_t round_up_fd_length(std::size_t length) {
  for (std::uint8_t valid : kCanFdLengthByDlc) {
    if (valid >= length) return valid;
  }
  return kCanFdMaxLength;
}

/// Data length code (0..15) of a CAN FD payload of `length` bytes, rounding up to the next
/// valid length (as a controller does); lengths above 64 give 15.
constexpr std::uint8_t fd_dlc_from_length(std::size_t length) {
  for (std::uint8_t dlc = 0; dlc < kCanFdLengthByDlc.size(); ++dlc) {
    if (kCanFdLengthByDlc[dlc] >= length) return dlc;
  }
  return 15;
}

/// Payload length [bytes] of CAN FD data length code `dlc`; only its low 4 bits count.
constexpr std::size_t fd_length_from_dlc(std::uint8_t dlc) { return kCanFdLengthByDlc[dlc & 0xF]; }

/// One frame. Value type: trivially copyable, no heap.
struct CanFrame {
  /// Identifier: 11 bits (standard) or 29 bits (extended). For an error frame, the
  /// error class bits (CAN_ERR_* of <linux/can/error.h>).
  std::uint32_t id = 0;
  /// 29-bit identifier (CAN 2.0B) instead of 11-bit.
  bool extended = false;
  /// CAN FD frame (up to 64 bytes) instead of classic CAN (up to 8).
  bool fd = false;
  /// CAN FD bit rate switch: the payload goes at the data bit rate. Only with `fd`.
  bool brs = false;
  /// Error frame reported by the controller (receive only, when opted in); `data` then
  /// holds the error details of <linux/can/error.h>.
  bool error = false;
  /// Payload length [bytes]: 0..8 classic, 0..64 FD (see is_valid_fd_length).
  std::uint8_t len = 0;
  /// Payload; bytes at and after `len` are not part of the frame.
  std::array<std::uint8_t, kCanFdMaxLength> data{};

  /// The first `len` bytes of `data`.
  [[nodiscard]] constexpr std::span<const std::uint8_t> payload() const {
    return {data.data(), std::min<std::size_t>(len, data.size())};
  }

  /// Same header (id, flags, len) and same payload; bytes after `len` are ignored.
  friend constexpr bool operator==(const CanFrame& a, const CanFrame& b) {
    return a.id == b.id && a.extended == b.extended && a.fd == b.fd && a.brs == b.brs &&
           a.error == b.error && a.len == b.len &&
           std::equal(a.payload().begin(), a.payload().end(), b.payload().begin());
  }
};

static_assert(std::is_trivially_copyable_v<CanFrame>);

/// A classic CAN frame with `bytes` as payload. Precondition: bytes.size() <= 64 (more
/// than 8 is representable and then refused by validate()).
constexpr CanFrame make_classic_frame(std::uint32_t id, std::span<const std::uint8_t> bytes,
                                      bool extended = false) {
  LEGD_DASSERT(bytes.size() <= kCanFdMaxLength);
  CanFrame frame;
  frame.id = id;
  frame.extended = extended;
  frame.len = static_cast<std::uint8_t>(std::min(bytes.size(), kCanFdMaxLength));
  std::copy_n(bytes.begin(), frame.len, frame.data.begin());
  return frame;
}

/// A CAN FD frame with `bytes` as payload and bit rate switch `brs`. Precondition:
/// bytes.size() <= 64; a length that is not a valid FD length is refused by validate().
constexpr CanFrame make_fd_frame(std::uint32_t id, std::span<const std::uint8_t> bytes,
                                 bool brs = true, bool extended = false) {
  CanFrame frame = make_classic_frame(id, bytes, extended);
  frame.fd = true;
  frame.brs = brs;
  return frame;
}

/// Why a frame cannot be sent.
enum class FrameError : std::uint8_t {
  kNone = 0,
  kIdOutOfRange,     ///< id above 0x7FF (standard) or 0x1FFFFFFF (extended)
  kLengthTooLong,    ///< len above 8 (classic) or 64 (FD)
  kInvalidFdLength,  ///< FD len not one of 0..8, 12, 16, 20, 24, 32, 48, 64
  kBrsWithoutFd,     ///< bit rate switch set on a classic frame
  kErrorFrame,       ///< error frames are received, never sent
  kFdNotEnabled,     ///< FD frame on a bus opened without CAN FD
};

/// Checks a frame for sending: identifier range, length rules, flag combinations.
constexpr FrameError validate(const CanFrame& frame) {
  if (frame.error) return FrameError::kErrorFrame;
  if (frame.id > (frame.extended ? kCanMaxExtendedId : kCanMaxStandardId)) {
    return FrameError::kIdOutOfRange;
  }
  if (!frame.fd) {
    if (frame.brs) return FrameError::kBrsWithoutFd;
    if (frame.len > kCanMaxLength) return FrameError::kLengthTooLong;
    return FrameError::kNone;
  }
  if (frame.len > kCanFdMaxLength) return FrameError::kLengthTooLong;
  if (!is_valid_fd_length(frame.len)) return FrameError::kInvalidFdLength;
  return FrameError::kNone;
}

/// A short English description, e.g. "FD length not 0..8, 12, 16, 20, 24, 32, 48 or 64".
const char* to_string(FrameError error);

}  // namespace legd::drivers
