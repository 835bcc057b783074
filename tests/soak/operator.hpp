#pragma once
// The soak's operator: random but plausible requests, sent through the daemon's LCM intake
// (the bytes of a mode_command_t or param_set_t, checked by intake_* and queued with
// submit(), as the LCM receive thread does), never straight into the tick:
//   IDLE -> DAMPING -> STAND_UP -> CONTROL, in CONTROL segments of standing or walking
//   with a random command within the envelope (re-sent at 20 Hz, sometimes left to time
//   out), then SIT_DOWN, DAMPING or ESTOP (and CLEAR_ESTOP); requests that the state
//   refuses (STAND_UP while a fault is set) are simply tried again later;
//   parameter sets of the controller's and the daemon's writable parameters: one at a
//   time away from its default (near it, or anywhere in its range), then back;
//   bad requests (garbage, stale, NaN, out of range, unknown names), which the intake
//   must refuse.
// The envelope is the plugin's (envelope.* parameters, issue 11) when it declares one,
// else the crawl's documented clamp (0.15 m/s, 0.5 rad/s).
#include <cstdint>
#include <initializer_list>
#include <utility>
#include <random>
#include <vector>

#include "legd/config/config.hpp"
#include "legd/daemon/app/daemon.hpp"

namespace legd::soak {

struct OperatorCounts {
  std::uint64_t mode_requests = 0;   ///< mode commands sent (velocity re-sends included)
  std::uint64_t param_sets = 0;      ///< parameter sets sent
  std::uint64_t bad_requests = 0;    ///< malformed or out-of-bounds requests sent
  std::uint64_t refused = 0;         ///< refused by the intake (the bad ones and any other)
  std::uint64_t bad_accepted = 0;    ///< bad requests the intake let through (must be 0)
  std::uint64_t walk_segments = 0;
};

class Operator {
 public:
  /// `verbose`: print each parameter set (with the soak's --events).
  Operator(const config::Config& config, daemon::DaemonCore& core, std::uint64_t seed, bool verbose = false);
  /// This tick's requests. @return true if it asked for CLEAR_ESTOP.
  bool step(std::uint64_t tick);
  [[nodiscard]] const OperatorCounts& counts() const { return counts_; }
  struct Envelope {
    double vx_forward, vx_backward, vy, yaw_rate;
    bool declared;  ///< by the plugin
  };
  [[nodiscard]] const Envelope& envelope() const { return envelope_; }

 private:
  bool mode(std::uint64_t tick, daemon::Request r, double vx = 0, double vy = 0, double w = 0);
  /// One of `choices` (request with its probability; the rest: nothing), then the next
  /// decision in lo_s..hi_s seconds.
  void choose(std::uint64_t tick, std::initializer_list<std::pair<double, daemon::Request>> choices, double lo_s,
              double hi_s);
  void walk(std::uint64_t tick);
  void param_set(std::uint64_t tick);
  void bad_request(std::uint64_t tick);
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  std::uint64_t ticks_of(double lo_s, double hi_s) { return static_cast<std::uint64_t>(uniform(lo_s, hi_s) * config_.loop.rate_hz); }

  const config::Config& config_;
  daemon::DaemonCore& core_;
  std::mt19937_64 rng_;
  Envelope envelope_{};
  daemon::IntakeLimits limits_;
  std::uint64_t next_action_ = 40, next_param_ = 2000, next_bad_ = 800, next_resend_ = 0;
  bool walking_ = false, resending_ = false;
  double vx_ = 0, vy_ = 0, w_ = 0;
  std::vector<std::size_t> writable_;  ///< indices into core.params().all()
  std::vector<double> value_;          ///< what was last set, per table entry
  std::int64_t off_default_ = -1;      ///< the one entry set away from its default, -1 none
  std::int64_t request_id_ = 1;
  bool verbose_ = false;
  OperatorCounts counts_;
};

}  // namespace legd::soak
