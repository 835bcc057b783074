#pragma once
// LcmBridge: the daemon's two LCM threads, never the real-time one.
//
//   receive thread   its own lcm::LCM; raw subscriptions to LEGD_MODE, LEGD_PARAM_SET,
//                    LEGD_PARAM_GET; every message checked by daemon/core's intake
//                    (decode, age, content) and either queued for the tick
//                    (IntakeRing) or refused at once: a param_ack_t with the reason, or
//                    for a mode command an event_t with code 400 + the refusal
//   telemetry thread its own lcm::LCM; drains the tick's rings every millisecond and
//                    publishes LEGD_STATE / LEGD_COMMAND / LEGD_STATUS (decimated as
//                    lcm.channels says), LEGD_EVENT, LEGD_PARAM_ACK, LEGD_TIMING, and at
//                    1 Hz LEGD_ROBOT_INFO and LEGD_PARAM_LIST
//
// Each lcm::LCM is used by one thread only. Publishing may block on a full socket: it
// only ever delays this thread, whose rings then fill and count drops.
#include <atomic>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "legd/daemon/app/daemon.hpp"

namespace lcm {
class LCM;
}

namespace legd::config {
struct Config;
}

namespace legd::daemon {

struct BridgeCounters {
  std::atomic<std::uint64_t> published{0};       ///< messages published
  std::atomic<std::uint64_t> requests_accepted{0};
  std::atomic<std::uint64_t> requests_refused{0};
  std::atomic<std::uint64_t> events_published{0};
  std::atomic<std::uint64_t> publish_failures{0};
  std::atomic<std::uint64_t> last_tick{0};       ///< tick of the newest record drained
};

/// Attaches a socket filter to the UDP socket `fd` that passes only datagrams that arrived
/// on lo: what processes of this host send to the group routed on lo. Anything from
/// another host (multicast or unicast to the LCM port, whatever its source address) came
/// in on another interface and is dropped by the kernel, unanswered. Throws
/// std::system_error. Not real-time safe.
void accept_only_loopback_sources(int fd);

/// The same for the receive socket of `lcm` (udpm; LCM does not hand out that socket, its
/// getFileno() is a notify pipe): the UDP sockets bound to `port` that appear when LCM
/// sets up its receive side. Returns how many were restricted; throws std::runtime_error
/// when none appeared (fail closed). Call before anything else made `lcm` receive.
int restrict_lcm_to_this_host(lcm::LCM& lcm, int port);

class LcmBridge {
 public:
  /// `core` must outlive the bridge. Throws std::runtime_error if LCM cannot be
  /// initialised with the configured URL.
  LcmBridge(DaemonCore& core, const config::Config& config);
  ~LcmBridge();
  LcmBridge(const LcmBridge&) = delete;
  LcmBridge& operator=(const LcmBridge&) = delete;

  void start();
  /// Drains what is left in the rings, then stops and joins both threads.
  void stop();
  /// Publishes an event_t (and logs it) from a thread that is neither of the bridge's
  /// nor the real-time one, e.g. the main thread's reload result. Any thread; not
  /// real-time safe (takes the receive thread's event mutex).
  void post_event(std::int8_t severity, std::int32_t code, const std::string& source,
                  const std::string& text);
  /// The controller name robot_info_t carries from now on (after a switch). Any thread.
  void set_controller_name(const std::string& name);
  [[nodiscard]] const BridgeCounters& counters() const noexcept { return counters_; }
  /// Monotonic time in microseconds (the clock of every utime).
  static std::int64_t now_us() noexcept;

 private:
  struct Impl;
  void receive_loop();
  void telemetry_loop();
  void drain_once();
  DaemonCore& core_;
  std::unique_ptr<Impl> impl_;
  BridgeCounters counters_;
  std::atomic<bool> stop_{false};
  std::thread rx_, tx_;
};

}  // namespace legd::daemon
