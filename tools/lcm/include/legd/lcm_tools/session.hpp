#pragma once
// Talking to the daemon over LCM, shared by the tools: opening the URL, raw (bytes)
// subscriptions, bounded waiting, request ids. Not real-time code.

#include <lcm/lcm-cpp.hpp>

#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>

namespace legd::lcm_tools {

/// lcm::LCM on `url`; throws std::runtime_error naming the URL if it cannot be opened.
std::unique_ptr<lcm::LCM> open_lcm(const std::string& url);

/// A subscription that hands the raw bytes to a function (never LCM's typed subscribe,
/// whose decode exceptions poison the LCM instance). Unsubscribes when destroyed.
/// Made through LCM's C API, which, unlike lcm-cpp 1.3.1, reports a refused channel
/// regex (as NULL), so a bad --channel is an error instead of a silent no-op.
class RawSubscription {
 public:
  using Handler = std::function<void(const lcm::ReceiveBuffer& buffer, const std::string& channel)>;
  /// `channel` is an LCM channel regex, e.g. "LEGD_.*". Throws if LCM refuses it.
  RawSubscription(lcm::LCM& lcm, const std::string& channel, Handler handler);
  ~RawSubscription();
  RawSubscription(const RawSubscription&) = delete;
  RawSubscription& operator=(const RawSubscription&) = delete;

 private:
  static void on_message(const lcm_recv_buf_t* buffer, const char* channel, void* self) noexcept;
  lcm::LCM& lcm_;
  Handler handler_;
  lcm_subscription_t* subscription_ = nullptr;
};

/// Handles incoming messages until `done()` is true (checked after each one and before
/// the first), the CLOCK_MONOTONIC deadline `deadline_s` (monotonic_s()) passes, or a
/// stop signal arrives. Returns done()'s last value. Throws if LCM's handle fails.
bool handle_until(lcm::LCM& lcm, double deadline_s, const std::function<bool()>& done);

/// A positive request id that another run of a tool will not pick (random, 62 bits).
std::int64_t fresh_request_id();

/// Publishes `message` on `channel`; throws std::runtime_error if LCM reports a failure.
template <class Message>
void publish_or_throw(lcm::LCM& lcm, const std::string& channel, const Message& message) {
  if (lcm.publish(channel, &message) != 0) {
    throw std::runtime_error("cannot publish " + std::string(Message::getTypeName()) + " on " +
                             channel);
  }
}

}  // namespace legd::lcm_tools
