#pragma once
// CRC-16/CCITT-FALSE (polynomial 0x1021, initial value 0xFFFF, no reflection, no final
// XOR; check value of "123456789" is 0x29B1), the end-to-end checksum of every frame of
// legd's CAN protocol. The bus's own CRC-17/21 protects the wire; this one catches what
// happens above it (a driver, a gateway, a buffer overrun, a misrouted payload).
//
// Real-time safe: constexpr, table-driven, no allocation.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace legd::drivers::protocol {

namespace detail {
constexpr std::array<std::uint16_t, 256> make_crc16_table() {
  std::array<std::uint16_t, 256> table{};
  for (std::size_t byte = 0; byte < 256; ++byte) {
    auto crc = static_cast<std::uint16_t>(byte << 8);
    for (int bit = 0; bit < 8; ++bit) {
      crc = (crc & 0x8000U) != 0 ? static_cast<std::uint16_t>((crc << 1) ^ 0x1021U)
                                 : static_cast<std::uint16_t>(crc << 1);
    }
    table[byte] = crc;
  }
  return table;
}
inline constexpr std::array<std::uint16_t, 256> kCrc16Table = make_crc16_table();
}  // namespace detail

inline constexpr std::uint16_t kCrc16Init = 0xFFFF;

/// Continues a CRC-16/CCITT-FALSE over `bytes` from `crc` (kCrc16Init to start).
[[nodiscard]] constexpr std::uint16_t crc16_update(std::uint16_t crc,
                                                   std::span<const std::uint8_t> bytes) noexcept {
  for (std::uint8_t byte : bytes) {
    crc = static_cast<std::uint16_t>((crc << 8) ^
                                     detail::kCrc16Table[((crc >> 8) ^ byte) & 0xFFU]);
  }
  return crc;
}

/// CRC-16/CCITT-FALSE of `bytes`.
[[nodiscard]] constexpr std::uint16_t crc16(std::span<const std::uint8_t> bytes) noexcept {
  return crc16_update(kCrc16Init, bytes);
}

/// The checksum of a frame of legd's protocol: the CRC over the 11-bit identifier as two
/// little-endian bytes, then the payload up to (not including) its last two bytes, which
/// carry the CRC itself (little-endian). Covering the identifier means a payload that
/// arrives under another node's or function's identifier fails the check.
[[nodiscard]] constexpr std::uint16_t frame_crc(std::uint32_t id,
                                                std::span<const std::uint8_t> covered) noexcept {
  const std::array<std::uint8_t, 2> id_bytes = {static_cast<std::uint8_t>(id & 0xFFU),
                                                static_cast<std::uint8_t>((id >> 8) & 0x07U)};
  return crc16_update(crc16(id_bytes), covered);
}

}  // namespace legd::drivers::protocol
