#pragma once
// A stand-in for the legd daemon's LCM side, in a thread of the test, for the tool tests:
// it answers param_get_t / param_set_t per lcmtypes/README.md ("Parameters"), takes
// mode_command_t and reports the requested mode in robot_state_t at 50 Hz, with an
// event_t quoting the request_id. It records every request it received. Test code.
//
// Protocol behaviour (what the tools are tested against):
//   - get "" -> param_list_t on LEGD_PARAM_LIST, then an ok ack.
//   - get NAME -> ok ack with the current value; unknown name -> refused, "unknown parameter".
//   - set NAME VALUE -> refused when unknown, outside [min, max] ("out of range ..."), or
//     when the request's utime is more than 1 s from this process's CLOCK_MONOTONIC
//     ("stale or future request"); otherwise in force, ack ok with the new value, and
//     the list republished.
//   - names starting with "silent/", and everything while `silent` is set: no answer.

#include <legd_msgs/mode_command_t.hpp>
#include <legd_msgs/param_desc_t.hpp>
#include <legd_msgs/param_get_t.hpp>
#include <legd_msgs/param_set_t.hpp>

#include <lcm/lcm-cpp.hpp>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace legd::lcm_tools::testing {

class FakeDaemon {
 public:
  /// Subscribed before it returns, so a tool started afterwards is heard.
  explicit FakeDaemon(std::vector<legd_msgs::param_desc_t> params);
  ~FakeDaemon();
  FakeDaemon(const FakeDaemon&) = delete;
  FakeDaemon& operator=(const FakeDaemon&) = delete;

  /// Three parameters with distinct values, sorted by name.
  static std::vector<legd_msgs::param_desc_t> sample_params();

  std::atomic<bool> silent{false};  ///< answer no parameter request at all
  /// Mode requests it follows; a request for another mode is ignored (no state change).
  std::atomic<bool> follow_modes{true};
  /// The next N mode requests are recorded but otherwise ignored, as if lost on the way.
  std::atomic<int> lose_modes{0};
  /// The next N parameter sets are refused as stale, as the daemon words it (a datagram
  /// delayed past its age limit on a loaded machine).
  std::atomic<int> stale_sets{0};

  std::vector<legd_msgs::param_get_t> gets() const;
  std::vector<legd_msgs::param_set_t> sets() const;
  std::vector<legd_msgs::mode_command_t> modes() const;
  std::optional<double> current(const std::string& name) const;

  /// Waits (bounded) until `ready()` (which may call the accessors above) holds.
  bool wait_for(const std::function<bool()>& ready, std::chrono::milliseconds timeout) const;

 private:
  void run();
  void on_get(const lcm::ReceiveBuffer* buffer, const std::string& channel);
  void on_set(const lcm::ReceiveBuffer* buffer, const std::string& channel);
  void on_mode(const lcm::ReceiveBuffer* buffer, const std::string& channel);
  void publish_list();
  void publish_state();

  lcm::LCM lcm_;
  mutable std::mutex mutex_;
  std::vector<legd_msgs::param_desc_t> params_;
  std::vector<legd_msgs::param_get_t> gets_;
  std::vector<legd_msgs::param_set_t> sets_;
  std::vector<legd_msgs::mode_command_t> modes_;
  std::int8_t mode_;
  std::int64_t tick_ = 0;
  std::int64_t event_sequence_ = 0;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace legd::lcm_tools::testing
