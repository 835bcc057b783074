#pragma once
// legd's CAN protocol: 11-bit arbitration identifiers (docs/can-protocol.md).
//
//   id = function << 7 | node_id      function: 4 bits (0..15), node_id: 7 bits (0..127)
//
// A lower identifier wins arbitration, so the function code sets the priority: SYNC
// (0x000) first, then commands (0x080 | node), drive replies (0x100 | node), IMU replies
// (0x180 | node). Within a function, the lower node id goes first.
//
// Real-time safe: constexpr, no allocation, no exception.

#include <cstdint>

namespace legd::drivers::protocol {

/// The function code: the high 4 bits of the 11-bit identifier.
enum class Function : std::uint8_t {
  kSync = 0,          ///< host -> all: the tick counter (node id 0, broadcast)
  kDriveCommand = 1,  ///< host -> drive
  kDriveState = 2,    ///< drive -> host, answer to a SYNC
  kImuState = 3,      ///< IMU -> host, answer to a SYNC
};

/// Node ids of devices: 1..127. 0 is the broadcast address of SYNC.
inline constexpr std::uint8_t kMinNodeId = 1;
inline constexpr std::uint8_t kMaxNodeId = 127;
inline constexpr std::uint8_t kBroadcastNode = 0;

[[nodiscard]] constexpr bool is_device_node(std::uint8_t node_id) noexcept {
  return node_id >= kMinNodeId && node_id <= kMaxNodeId;
}

/// The 11-bit identifier of `function` addressed to / sent by `node_id` (0..127).
[[nodiscard]] constexpr std::uint32_t make_id(Function function, std::uint8_t node_id) noexcept {
  return (static_cast<std::uint32_t>(function) << 7) | (node_id & 0x7FU);
}

/// The SYNC identifier, 0x000: the highest priority on the bus.
inline constexpr std::uint32_t kSyncId = 0x000;

/// The function field (0..15) of an 11-bit identifier; may name no Function.
[[nodiscard]] constexpr std::uint8_t function_bits(std::uint32_t id) noexcept {
  return static_cast<std::uint8_t>((id >> 7) & 0xFU);
}

/// The node field (0..127) of an 11-bit identifier.
[[nodiscard]] constexpr std::uint8_t node_bits(std::uint32_t id) noexcept {
  return static_cast<std::uint8_t>(id & 0x7FU);
}

}  // namespace legd::drivers::protocol
