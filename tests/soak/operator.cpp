// The soak's operator (operator.hpp).
#include "operator.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <legd_msgs/mode_command_t.hpp>
#include <legd_msgs/param_set_t.hpp>

#include "legd/daemon/intake.hpp"

namespace legd::soak {

using daemon::Request;
using daemon::State;

namespace {

template <class Message>
std::vector<std::uint8_t> bytes_of(const Message& m) {
  std::vector<std::uint8_t> b(static_cast<std::size_t>(m.getEncodedSize()));
  (void)m.encode(b.data(), 0, static_cast<int>(b.size()));
  return b;
}

std::int64_t now_us(std::uint64_t tick, const config::Config& c) {
  return static_cast<std::int64_t>(tick) * (c.loop.period().count() / 1000);  // the harness's utime
}

}  // namespace

Operator::Operator(const config::Config& config, daemon::DaemonCore& core, std::uint64_t seed, bool verbose)
    : config_(config), core_(core), rng_(seed), verbose_(verbose) {
  limits_.max_age_us = config.daemon.requests.max_age.count();
  limits_.max_future_us = config.daemon.requests.max_future.count();
  limits_.max_vx = config.daemon.requests.max_vx;
  limits_.max_vy = config.daemon.requests.max_vy;
  limits_.max_yaw_rate = config.daemon.requests.max_yaw_rate;
  const auto declared = [&](const char* name, double fallback, bool& found) {
    const daemon::ParamSpec* p = core.params().find(name);
    if (p == nullptr) return fallback;
    found = true;
    const auto all = core.params().all();
    return core.param_initial(static_cast<std::size_t>(p - all.data()));
  };
  bool found = false;
  envelope_.vx_forward = declared("controller/envelope.vx_forward", 0.15, found);
  envelope_.vx_backward = declared("controller/envelope.vx_backward", 0.15, found);
  envelope_.vy = declared("controller/envelope.vy", 0.15, found);
  envelope_.yaw_rate = declared("controller/envelope.yaw_rate", 0.5, found);
  envelope_.declared = found;
  const auto all = core.params().all();
  value_.resize(all.size());
  for (std::size_t i = 0; i < all.size(); ++i) {
    value_[i] = core.param_initial(i);
    if ((all[i].flags & daemon::kParamReadOnly) == 0 && all[i].max > all[i].min) writable_.push_back(i);
  }
}

bool Operator::mode(std::uint64_t tick, Request r, double vx, double vy, double w) {
  legd_msgs::mode_command_t m{};
  m.utime = now_us(tick, config_);
  m.request_id = request_id_++;
  m.requested_mode = static_cast<std::int8_t>(r);
  m.vx = vx;
  m.vy = vy;
  m.yaw_rate = w;
  const std::vector<std::uint8_t> b = bytes_of(m);
  daemon::IntakeResult res = daemon::intake_mode_command(b.data(), b.size(), m.utime, limits_);
  ++counts_.mode_requests;
  if (!daemon::submit(res, core_.intake())) {
    ++counts_.refused;
    return false;
  }
  return true;
}

void Operator::param_set(std::uint64_t tick) {
  if (writable_.empty()) return;
  const auto all = core_.params().all();
  // At most one parameter away from its default at a time: the next set restores it
  // (a random tuning left in place would make most of the run a badly tuned robot).
  std::size_t i;
  double v;
  if (off_default_ >= 0) {
    i = static_cast<std::size_t>(off_default_);
    v = core_.param_initial(i);
    off_default_ = -1;
  } else {
    i = writable_[std::uniform_int_distribution<std::size_t>(0, writable_.size() - 1)(rng_)];
    const daemon::ParamSpec& p = all[i];
    const double initial = core_.param_initial(i);
    if (uniform(0, 1) < 0.8) {
      v = initial * uniform(0.8, 1.2) + uniform(-0.02, 0.02) * (p.max - p.min);  // near the default
    } else {
      v = uniform(p.min, p.max);  // anywhere in range
    }
    v = std::min(p.max, std::max(p.min, v));
    if ((p.flags & (daemon::kParamInteger | daemon::kParamBoolean)) != 0) v = std::round(v);
    off_default_ = static_cast<std::int64_t>(i);
  }
  const daemon::ParamSpec& p = all[i];
  const double initial = core_.param_initial(i);
  legd_msgs::param_set_t m{};
  m.utime = now_us(tick, config_);
  m.request_id = request_id_++;
  m.name = p.name;
  m.value = v;
  const std::vector<std::uint8_t> b = bytes_of(m);
  daemon::IntakeResult res = daemon::intake_param_set(b.data(), b.size(), m.utime, limits_, core_.params());
  ++counts_.param_sets;
  if (daemon::submit(res, core_.intake())) {
    value_[i] = v;
    if (verbose_) {
      std::printf("tick %llu: set %s = %g (default %g)\n", static_cast<unsigned long long>(tick), p.name.c_str(), v,
                  initial);
    }
  } else {
    ++counts_.refused;
  }
}

void Operator::bad_request(std::uint64_t tick) {
  ++counts_.bad_requests;
  legd_msgs::mode_command_t m{};
  m.utime = now_us(tick, config_);
  m.request_id = request_id_++;
  m.requested_mode = static_cast<std::int8_t>(Request::kControl);
  std::vector<std::uint8_t> b;
  daemon::IntakeResult res;
  bool decoded_here = false;
  switch (std::uniform_int_distribution<int>(0, 5)(rng_)) {
    case 0: m.vx = std::numeric_limits<double>::quiet_NaN(); break;
    case 1: m.yaw_rate = 10.0 * limits_.max_yaw_rate; break;
    case 2: m.utime -= 2 * limits_.max_age_us; break;
    case 3: m.requested_mode = 42; break;
    case 4: {  // garbage on the mode channel
      b.resize(std::uniform_int_distribution<std::size_t>(0, 64)(rng_));
      for (auto& x : b) x = static_cast<std::uint8_t>(rng_());
      res = daemon::intake_mode_command(b.data(), b.size(), now_us(tick, config_), limits_);
      decoded_here = true;
      break;
    }
    default: {  // an unknown parameter
      legd_msgs::param_set_t s{};
      s.utime = m.utime;
      s.name = "controller/no.such.parameter";
      b = bytes_of(s);
      res = daemon::intake_param_set(b.data(), b.size(), now_us(tick, config_), limits_, core_.params());
      decoded_here = true;
      break;
    }
  }
  if (!decoded_here) {
    b = bytes_of(m);
    res = daemon::intake_mode_command(b.data(), b.size(), now_us(tick, config_), limits_);
  }
  if (daemon::submit(res, core_.intake())) {
    ++counts_.bad_accepted;
    std::fprintf(stderr, "legd-soak: a bad request was accepted: %s\n", res.reason.c_str());
  } else {
    ++counts_.refused;
  }
}

void Operator::choose(std::uint64_t tick, std::initializer_list<std::pair<double, Request>> choices, double lo_s,
                      double hi_s) {
  double r = uniform(0, 1);
  for (const auto& [p, request] : choices) {
    if (r < p) {
      mode(tick, request);
      break;
    }
    r -= p;
  }
  next_action_ = tick + ticks_of(lo_s, hi_s);
}

// A random command within the envelope (scaled into it, direction kept), re-sent at 20 Hz
// or, sometimes, sent once and left to time out.
void Operator::walk(std::uint64_t tick) {
  walking_ = true;
  resending_ = uniform(0, 1) < 0.95;
  ++counts_.walk_segments;
  vx_ = uniform(-envelope_.vx_backward, envelope_.vx_forward);
  vy_ = uniform(-envelope_.vy, envelope_.vy);
  w_ = uniform(-envelope_.yaw_rate, envelope_.yaw_rate);
  const double vxs = vx_ >= 0 ? envelope_.vx_forward : envelope_.vx_backward;
  const double n = std::sqrt((vx_ / vxs) * (vx_ / vxs) + (vy_ / envelope_.vy) * (vy_ / envelope_.vy) +
                             (w_ / envelope_.yaw_rate) * (w_ / envelope_.yaw_rate));
  if (n > 1.0) {
    vx_ /= n;
    vy_ /= n;
    w_ /= n;
  }
  mode(tick, Request::kControl, vx_, vy_, w_);
  next_resend_ = tick + config_.loop.rate_hz / 20;
  if (verbose_) {
    std::printf("tick %llu: walk vx %.3f vy %.3f yaw_rate %.3f%s\n", static_cast<unsigned long long>(tick), vx_, vy_,
                w_, resending_ ? "" : " (once)");
  }
}

bool Operator::step(std::uint64_t tick) {
  const State s = core_.safety().state();
  bool clear_estop = false;
  if (s != State::kControl) walking_ = resending_ = false;
  if (tick >= next_action_) {
    switch (s) {
      case State::kIdle: choose(tick, {{1.0, Request::kDamping}}, 0.2, 2.0); break;
      case State::kDamping:  // STAND_UP is refused while a fault is set: tried again later
        choose(tick, {{0.85, Request::kStandUp}, {0.07, Request::kIdle}, {0.03, Request::kEstop}}, 0.5, 3.0);
        break;
      case State::kStandUp:
        choose(tick, {{0.04, Request::kSitDown}, {0.03, Request::kDamping}, {0.02, Request::kEstop}}, 0.5, 2.0);
        break;
      case State::kControl: {
        const double r = uniform(0, 1);
        if (r < 0.35) {  // stand still
          walking_ = false;
          resending_ = false;
          if (verbose_) std::printf("tick %llu: stand still\n", static_cast<unsigned long long>(tick));
        } else if (r < 0.88) {
          walk(tick);
        } else {
          choose(tick, {{0.5, Request::kSitDown}, {0.25, Request::kDamping}, {0.25, Request::kEstop}}, 1.0, 8.0);
        }
        next_action_ = tick + ticks_of(1.0, 8.0);
        break;
      }
      case State::kSitDown: choose(tick, {{0.08, Request::kEstop}, {0.04, Request::kDamping}}, 0.5, 2.0); break;
      case State::kEstop:
        choose(tick, {{1.0, Request::kClearEstop}}, 0.5, 2.0);
        clear_estop = true;
        break;
    }
  } else if (walking_ && resending_ && tick >= next_resend_) {
    mode(tick, Request::kControl, vx_, vy_, w_);  // 20 Hz, as legd-ctl walk does
    next_resend_ = tick + config_.loop.rate_hz / 20;
  }
  if (tick >= next_param_) {
    param_set(tick);
    next_param_ = tick + ticks_of(1.0, 10.0);
  }
  if (tick >= next_bad_) {
    bad_request(tick);
    next_bad_ = tick + ticks_of(0.5, 4.0);
  }
  return clear_estop;
}

}  // namespace legd::soak
