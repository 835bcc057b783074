#pragma once
// A legd_msgs message as the bytes LCM sends (fingerprint first), for tests that publish
// or log raw bytes, or break them on purpose.

#include <cstdint>
#include <vector>

namespace legd::lcm_tools::testing {

template <class Message>
std::vector<std::uint8_t> encode(const Message& message) {
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(message.getEncodedSize()));
  message.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  return bytes;
}

/// Byte offset of event_t.source's length field: fingerprint 8, utime 8, sequence 8,
/// severity 1, code 4. Zeroing it makes a message lcm-gen's decode throws on.
inline constexpr std::size_t kEventSourceLengthOffset = 29;

}  // namespace legd::lcm_tools::testing
