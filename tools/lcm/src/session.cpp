// Talking to the daemon over LCM (session.hpp).

#include "legd/lcm_tools/session.hpp"

#include "legd/lcm_tools/clock.hpp"
#include "legd/lcm_tools/cli.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

namespace legd::lcm_tools {

std::unique_ptr<lcm::LCM> open_lcm(const std::string& url) {
  auto lcm = std::make_unique<lcm::LCM>(url);
  if (!lcm->good()) {
    throw std::runtime_error("cannot open LCM at '" + url +
                             "' (bad URL, or no multicast route: see tools/README.md, netns-run)");
  }
  return lcm;
}

RawSubscription::RawSubscription(lcm::LCM& lcm, const std::string& channel, Handler handler)
    : lcm_(lcm), handler_(std::move(handler)) {
  subscription_ =
      lcm_subscribe(lcm_.getUnderlyingLCM(), channel.c_str(), &RawSubscription::on_message, this);
  if (subscription_ == nullptr) {
    throw std::runtime_error("cannot subscribe to '" + channel + "' (not a valid regex?)");
  }
}

RawSubscription::~RawSubscription() { lcm_unsubscribe(lcm_.getUnderlyingLCM(), subscription_); }

void RawSubscription::on_message(const lcm_recv_buf_t* buffer, const char* channel,
                                 void* self) noexcept {
  const lcm::ReceiveBuffer bytes{buffer->data, buffer->data_size, buffer->recv_utime};
  auto* subscription = static_cast<RawSubscription*>(self);
  // An exception must not unwind through LCM's C dispatch (it would leave LCM "inside a
  // handler"): noexcept, so a handler that throws ends the process here instead.
  subscription->handler_(bytes, channel);
}

bool handle_until(lcm::LCM& lcm, double deadline_s, const std::function<bool()>& done) {
  while (!done()) {
    const double left_s = deadline_s - monotonic_s();
    if (left_s <= 0.0 || stop_requested()) return false;
    // Short slices, so a stop signal is noticed within 100 ms.
    const int wait_ms = static_cast<int>(std::clamp(std::ceil(left_s * 1e3), 1.0, 100.0));
    if (lcm.handleTimeout(wait_ms) < 0) {
      // A signal interrupts LCM's select (EINTR): Ctrl-C is a stop, not a failure (it was
      // reported as one, and legd-ctl walk then ended without its zero-velocity command).
      if (errno == EINTR || stop_requested()) continue;
      throw std::runtime_error(std::string("LCM receive failed: ") + std::strerror(errno));
    }
  }
  return true;
}

std::int64_t fresh_request_id() {
  std::random_device entropy;
  std::uint64_t bits = (static_cast<std::uint64_t>(entropy()) << 32) ^ entropy();
  bits = (bits ^ static_cast<std::uint64_t>(monotonic_us())) >> 2;  // 62 bits, positive
  return static_cast<std::int64_t>(bits == 0 ? 1 : bits);
}

}  // namespace legd::lcm_tools
