#pragma once
// Received bytes of any legd channel, decoded safely (legd::msgs::try_decode, never
// LCM's typed subscribe: see lcmtypes/include/legd/lcm/decode.hpp). Not real-time code.

#include <cstddef>
#include <ostream>
#include <string>
#include <string_view>

namespace legd::lcm_tools {

/// The legd_msgs type carried on a legd channel ("robot_state_t" on "LEGD_STATE"), or ""
/// for a channel that is not legd's.
std::string_view channel_type(std::string_view channel);

/// The legd_msgs type whose fingerprint the first 8 bytes are, or "".
std::string_view fingerprint_type(const void* data, std::size_t size);

/// What summarize_message() made of one message.
struct DecodedSummary {
  std::string type;     ///< legd_msgs type name; "" when neither channel nor bytes say
  bool ok = false;      ///< decoded exactly; otherwise `summary` says why not
  std::string summary;  ///< summary() of the message, or the reason it did not decode
};

/// Decodes `size` bytes received on `channel`: as the channel's type on a legd channel,
/// as the type its fingerprint names on any other. Never throws for bad bytes.
DecodedSummary summarize_message(std::string_view channel, const void* data, std::size_t size);

/// Writes every field of the message (print_fields), or one line saying why it cannot
/// be decoded. Returns whether it decoded.
bool print_message(std::ostream& out, std::string_view channel, const void* data, std::size_t size);

}  // namespace legd::lcm_tools
