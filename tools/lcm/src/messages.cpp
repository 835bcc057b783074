// Decoding the bytes of any legd channel safely (messages.hpp).

#include "legd/lcm_tools/messages.hpp"

#include "legd/lcm_tools/summary.hpp"

#include <legd/lcm/decode.hpp>
#include <legd/lcm/defaults.hpp>

#include <cstdint>
#include <tuple>
#include <utility>

namespace legd::lcm_tools {

namespace {

namespace ch = legd::msgs::channel;

/// A legd_msgs type and the channel it is published on ("" for param_desc_t, which
/// never travels alone).
template <class Message>
struct Kind {
  using Type = Message;
  const char* channel;
};

constexpr std::tuple kKinds{
    Kind<legd_msgs::robot_state_t>{ch::kState},
    Kind<legd_msgs::joint_command_t>{ch::kCommand},
    Kind<legd_msgs::controller_status_t>{ch::kStatus},
    Kind<legd_msgs::loop_timing_t>{ch::kTiming},
    Kind<legd_msgs::event_t>{ch::kEvent},
    Kind<legd_msgs::robot_info_t>{ch::kRobotInfo},
    Kind<legd_msgs::param_list_t>{ch::kParamList},
    Kind<legd_msgs::param_get_t>{ch::kParamGet},
    Kind<legd_msgs::param_set_t>{ch::kParamSet},
    Kind<legd_msgs::param_ack_t>{ch::kParamAck},
    Kind<legd_msgs::mode_command_t>{ch::kMode},
    Kind<legd_msgs::can_health_t>{ch::kCanHealth},
    Kind<legd_msgs::param_desc_t>{""},
};

/// Calls `f(kind)` for the first kind `match(kind)` accepts; returns whether one did.
template <class Match, class F>
bool for_matching_kind(Match match, F f) {
  return std::apply([&](const auto&... kind) { return ((match(kind) && (f(kind), true)) || ...); },
                    kKinds);
}

std::int64_t read_fingerprint(const void* data, std::size_t size) {
  if (data == nullptr || size < 8) return 0;
  const auto* bytes = static_cast<const std::uint8_t*>(data);
  std::uint64_t value = 0;
  for (int i = 0; i < 8; ++i) value = (value << 8) | bytes[i];  // big-endian on the wire
  return static_cast<std::int64_t>(value);
}

/// Matchers for for_matching_kind: the kind published on `channel`, the kind whose
/// fingerprint opens the bytes.
auto on_channel(std::string_view channel) {
  return [channel](const auto& kind) { return *kind.channel != '\0' && channel == kind.channel; };
}

auto with_fingerprint(const void* data, std::size_t size) {
  return [fingerprint = read_fingerprint(data, size)](const auto& kind) {
    return fingerprint != 0 && fingerprint == std::decay_t<decltype(kind)>::Type::getHash();
  };
}

/// Calls `f(kind)` for the type the bytes on `channel` should be; false if none.
template <class F>
bool with_kind_of(std::string_view channel, const void* data, std::size_t size, F f) {
  return for_matching_kind(on_channel(channel), f) ||
         for_matching_kind(with_fingerprint(data, size), f);
}

template <class Match>
std::string_view type_name(Match match) {
  std::string_view type;
  for_matching_kind(
      match, [&](const auto& kind) { type = std::decay_t<decltype(kind)>::Type::getTypeName(); });
  return type;
}

}  // namespace

std::string_view channel_type(std::string_view channel) { return type_name(on_channel(channel)); }

std::string_view fingerprint_type(const void* data, std::size_t size) {
  return type_name(with_fingerprint(data, size));
}

DecodedSummary summarize_message(std::string_view channel, const void* data, std::size_t size) {
  DecodedSummary result;
  const bool known = with_kind_of(channel, data, size, [&](const auto& kind) {
    typename std::decay_t<decltype(kind)>::Type message{};
    result.type = message.getTypeName();
    result.ok = legd::msgs::try_decode(data, size, message);
    result.summary =
        result.ok ? summary(message)
                  : "does not decode as " + result.type + " (" + std::to_string(size) + " bytes)";
  });
  if (!known) result.summary = "unknown type (" + std::to_string(size) + " bytes)";
  return result;
}

bool print_message(std::ostream& out, std::string_view channel, const void* data,
                   std::size_t size) {
  bool ok = false;
  const bool known = with_kind_of(channel, data, size, [&](const auto& kind) {
    typename std::decay_t<decltype(kind)>::Type message{};
    ok = legd::msgs::try_decode(data, size, message);
    if (ok) {
      out << channel << " " << message.getTypeName() << "\n";
      print_fields(out, message, 2);
    } else {
      out << channel << " " << message.getTypeName() << ": does not decode (" << size
          << " bytes)\n";
    }
  });
  if (!known) out << channel << ": unknown type (" << size << " bytes)\n";
  return ok;
}

}  // namespace legd::lcm_tools
