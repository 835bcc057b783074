#pragma once
// Command and parameter intake: the LCM receive thread's half of "validated (type,
// range, age), applied at a tick boundary, acknowledged, with the reason when refused".
//
//   LCM thread (raw handler, bytes in):
//     IntakeResult r = intake_param_set(buf->data, buf->data_size, now_us, limits, table);
//     if (r.ok()) submit(r, ring);                  // may turn into kQueueFull
//     if (!r.ok()) publish(make_refusal_ack(r, now_us, current_value));
//   RT thread, at a tick boundary:
//     IntakeRequest q; while (ring.try_pop(q)) { ...apply (SafetyMachine::request,
//     ControllerInstance::set_param(q.param_index, q.value), ...) }
//
// Checks, in order: decodes (try_decode; a message of another type, truncated or
// corrupt is kMalformed: the LCM "type" check), age (utime older than now - max_age:
// kStale; newer than now + max_future: kFromFuture; both clocks are the one
// CLOCK_MONOTONIC, the URL has ttl=0), then the content (mode number, finite and
// bounded velocities; parameter known, writable, finite, in range, integral/boolean).
//
// Not real-time safe: everything here except the IntakeRequest/IntakeRing types and
// submit() (decoding allocates strings, the reasons are std::string). submit() itself
// is real-time safe but is meant for the LCM thread, the ring's only producer.

#include <cstddef>
#include <cstdint>
#include <legd_msgs/mode_command_t.hpp>
#include <legd_msgs/param_ack_t.hpp>
#include <legd_msgs/param_get_t.hpp>
#include <legd_msgs/param_set_t.hpp>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "legd/daemon/spsc_ring.hpp"

namespace legd::daemon {

enum class IntakeRefusal : std::uint8_t {
  kNone = 0,
  kMalformed,         ///< does not decode as the channel's type
  kStale,             ///< utime older than now - max_age_us
  kFromFuture,        ///< utime newer than now + max_future_us
  kUnknownMode,       ///< requested_mode not a mode_command_t::MODE_*
  kNotFinite,         ///< NaN or infinity (velocity or parameter value)
  kOutOfRange,        ///< velocity or parameter value outside its range
  kUnknownParameter,  ///< no parameter of that name
  kReadOnly,          ///< the parameter cannot be set
  kNotIntegral,       ///< an integer parameter given a fraction
  kNotBoolean,        ///< a boolean parameter given something but 0 or 1
  kQueueFull,         ///< accepted, but the ring to the RT thread was full
};
/// Short name, e.g. "stale". Real-time safe.
[[nodiscard]] const char* intake_refusal_name(IntakeRefusal r) noexcept;
/// event_t.code for an intake refusal: 400 + the enumerator (catalogue in docs/daemon.md).
[[nodiscard]] constexpr std::int32_t intake_event_code(IntakeRefusal r) noexcept {
  return 400 + static_cast<std::int32_t>(r);
}

struct IntakeLimits {
  std::int64_t max_age_us = 500'000;    ///< [us] older requests are stale
  std::int64_t max_future_us = 10'000;  ///< [us] tolerated lead of a request's utime
  double max_vx = 1.5;                  ///< [m/s] |vx| bound
  double max_vy = 1.0;                  ///< [m/s] |vy| bound
  double max_yaw_rate = 2.0;            ///< [rad/s] |yaw_rate| bound
};

/// Who owns a parameter (and so who applies it on the RT thread).
enum class ParamOwner : std::uint8_t { kDaemon = 0, kController = 1 };

/// Parameter flags (the values of LEGD_PARAM_*).
inline constexpr std::uint32_t kParamReadOnly = 0x1;
inline constexpr std::uint32_t kParamInteger = 0x2;
inline constexpr std::uint32_t kParamBoolean = 0x4;

struct ParamSpec {
  std::string name;  ///< as in param_desc_t.name, e.g. "controller/torso.kp_z"
  std::string unit;
  double min = 0.0;
  double max = 0.0;
  std::uint32_t flags = 0;  ///< kParam*
  ParamOwner owner = ParamOwner::kDaemon;
  std::uint32_t index = 0;  ///< the owner's own index (the plugin's parameter index)
};

/// The parameters the daemon accepts requests for. Built at configure time, then
/// immutable (read from the LCM thread).
class ParamTable {
 public:
  /// Throws std::invalid_argument for an empty or duplicate name or a bad range.
  void add(ParamSpec spec);
  /// Adds a controller plugin's table (legd::controller::ParamInfo, or anything with
  /// name, unit, min, max, flags, index), each name prefixed with `prefix`.
  template <class Range>
  void add_controller_params(const Range& params, std::string_view prefix) {
    for (const auto& p : params) {
      add(ParamSpec{std::string(prefix) + p.name, p.unit, p.min, p.max, p.flags,
                    ParamOwner::kController, p.index});
    }
  }
  [[nodiscard]] const ParamSpec* find(std::string_view name) const noexcept;
  [[nodiscard]] std::span<const ParamSpec> all() const noexcept { return specs_; }

 private:
  std::vector<ParamSpec> specs_;
};

enum class IntakeKind : std::uint8_t { kMode = 0, kParamSet = 1, kParamGet = 2 };

/// An accepted request on its way to the RT thread. Trivially copyable.
struct IntakeRequest {
  IntakeKind kind = IntakeKind::kMode;
  std::uint8_t mode = 0;  ///< kMode: mode_command_t.requested_mode (a Request number)
  ParamOwner owner = ParamOwner::kDaemon;  ///< kParamSet/kParamGet
  bool all_params = false;                 ///< kParamGet with an empty name
  std::uint32_t param_index = 0;           ///< the owner's index
  std::int64_t request_id = 0;
  std::int64_t utime = 0;  ///< [us] the requester's utime
  double vx = 0.0;         ///< [m/s] kMode
  double vy = 0.0;         ///< [m/s] kMode
  double yaw_rate = 0.0;   ///< [rad/s] kMode
  double value = 0.0;      ///< kParamSet: the value [the parameter's unit]
};
using IntakeRing = SpscRing<IntakeRequest, 64>;

struct IntakeResult {
  IntakeRefusal refusal = IntakeRefusal::kNone;
  std::string reason;     ///< for param_ack_t.reason / event_t.text; "" when ok
  IntakeRequest request;  ///< meaningful when ok
  std::string name;       ///< parameter name of the request (for the ack)
  std::int64_t request_id = 0;
  std::int64_t request_utime = 0;
  [[nodiscard]] bool ok() const noexcept { return refusal == IntakeRefusal::kNone; }
};

// ---- checks of decoded messages ----
[[nodiscard]] IntakeResult check_mode_command(const legd_msgs::mode_command_t& msg,
                                              std::int64_t now_us, const IntakeLimits& limits);
[[nodiscard]] IntakeResult check_param_set(const legd_msgs::param_set_t& msg, std::int64_t now_us,
                                           const IntakeLimits& limits, const ParamTable& table);
[[nodiscard]] IntakeResult check_param_get(const legd_msgs::param_get_t& msg, std::int64_t now_us,
                                           const IntakeLimits& limits, const ParamTable& table);

// ---- the same from received bytes (decoded with legd::msgs::try_decode) ----
[[nodiscard]] IntakeResult intake_mode_command(const void* data, std::size_t size,
                                               std::int64_t now_us, const IntakeLimits& limits);
[[nodiscard]] IntakeResult intake_param_set(const void* data, std::size_t size, std::int64_t now_us,
                                            const IntakeLimits& limits, const ParamTable& table);
[[nodiscard]] IntakeResult intake_param_get(const void* data, std::size_t size, std::int64_t now_us,
                                            const IntakeLimits& limits, const ParamTable& table);

/// Pushes an accepted request into the ring; a full ring turns the result into a
/// kQueueFull refusal (the reason says so). Returns r.ok() afterwards. Does nothing for
/// a refused result. Real-time safe only when r is already refused or the push succeeds
/// (the reason string of kQueueFull allocates): call it on the LCM thread.
bool submit(IntakeResult& r, IntakeRing& ring);

/// The param_ack_t answering a refused request: ok = false, the reason, and the value
/// in force (unchanged; 0 for an unknown name).
[[nodiscard]] legd_msgs::param_ack_t make_refusal_ack(const IntakeResult& r, std::int64_t now_us,
                                                      double value_in_force);

}  // namespace legd::daemon
