// Command and parameter intake (intake.hpp).
#include "legd/daemon/intake.hpp"

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <stdexcept>
#include <tuple>

#include "legd/lcm/decode.hpp"

namespace legd::daemon {

namespace {

std::string strf(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
std::string strf(const char* fmt, ...) {
  char buf[512];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buf, sizeof buf, fmt, args);
  va_end(args);
  return buf;
}

IntakeResult refuse(IntakeResult r, IntakeRefusal why, std::string reason) {
  r.refusal = why;
  r.reason = std::move(reason);
  return r;
}

// Age check shared by every request. Returns kNone or the refusal, with the reason.
IntakeRefusal check_age(std::int64_t utime, std::int64_t now_us, const IntakeLimits& limits,
                        std::string& reason) {
  // utime is the sender's: now_us - utime overflows for one near INT64_MIN (found by
  // fuzz_lcm_intake under UBSan). Compared against bounds of the daemon's own clock, and
  // the age for the message in floating point.
  const double age = static_cast<double>(now_us) - static_cast<double>(utime);
  if (utime < now_us - limits.max_age_us) {
    reason = strf("stale: utime %lld is %.0f us old (limit %lld us)", static_cast<long long>(utime), age,
                  static_cast<long long>(limits.max_age_us));
    return IntakeRefusal::kStale;
  }
  if (utime > now_us + limits.max_future_us) {
    reason = strf(
        "from the future: utime %lld is %.0f us ahead of the daemon's clock "
        "(limit %lld us)",
        static_cast<long long>(utime), -age, static_cast<long long>(limits.max_future_us));
    return IntakeRefusal::kFromFuture;
  }
  return IntakeRefusal::kNone;
}

// |v| <= bound and finite, for one velocity field.
IntakeRefusal check_velocity(const char* field, double v, double bound, const char* unit,
                             std::string& reason) {
  if (!std::isfinite(v)) {
    reason = strf("%s: %g is not finite", field, v);
    return IntakeRefusal::kNotFinite;
  }
  if (std::fabs(v) > bound) {
    reason = strf("%s: %g %s is out of range [%g, %g] %s", field, v, unit, -bound, bound, unit);
    return IntakeRefusal::kOutOfRange;
  }
  return IntakeRefusal::kNone;
}

std::string unit_suffix(const ParamSpec& p) { return p.unit.empty() ? "" : " " + p.unit; }

}  // namespace

const char* intake_refusal_name(IntakeRefusal r) noexcept {
  switch (r) {
    case IntakeRefusal::kNone: return "accepted";
    case IntakeRefusal::kMalformed: return "malformed";
    case IntakeRefusal::kStale: return "stale";
    case IntakeRefusal::kFromFuture: return "from the future";
    case IntakeRefusal::kUnknownMode: return "unknown mode";
    case IntakeRefusal::kNotFinite: return "not finite";
    case IntakeRefusal::kOutOfRange: return "out of range";
    case IntakeRefusal::kUnknownParameter: return "unknown parameter";
    case IntakeRefusal::kReadOnly: return "read-only";
    case IntakeRefusal::kNotIntegral: return "not an integer";
    case IntakeRefusal::kNotBoolean: return "not a boolean";
    case IntakeRefusal::kQueueFull: return "queue full";
  }
  return "unknown";
}

void ParamTable::add(ParamSpec spec) {
  if (spec.name.empty()) throw std::invalid_argument("ParamTable: empty parameter name");
  if (find(spec.name) != nullptr) {
    throw std::invalid_argument("ParamTable: duplicate parameter '" + spec.name + "'");
  }
  if (!std::isfinite(spec.min) || !std::isfinite(spec.max) || spec.min > spec.max) {
    throw std::invalid_argument("ParamTable: parameter '" + spec.name +
                                "' has a bad range (finite, min <= max)");
  }
  specs_.push_back(std::move(spec));
}

const ParamSpec* ParamTable::find(std::string_view name) const noexcept {
  for (const ParamSpec& p : specs_) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

IntakeResult check_mode_command(const legd_msgs::mode_command_t& msg, std::int64_t now_us,
                                const IntakeLimits& limits) {
  IntakeResult r;
  r.request_id = msg.request_id;
  r.request_utime = msg.utime;
  std::string reason;
  if (const IntakeRefusal a = check_age(msg.utime, now_us, limits, reason);
      a != IntakeRefusal::kNone) {
    return refuse(std::move(r), a, std::move(reason));
  }
  if (msg.requested_mode < legd_msgs::mode_command_t::MODE_IDLE ||
      msg.requested_mode > legd_msgs::mode_command_t::MODE_CLEAR_ESTOP) {
    return refuse(
        std::move(r), IntakeRefusal::kUnknownMode,
        strf("unknown requested_mode %d (known: %d..%d)", static_cast<int>(msg.requested_mode),
             static_cast<int>(legd_msgs::mode_command_t::MODE_IDLE),
             static_cast<int>(legd_msgs::mode_command_t::MODE_CLEAR_ESTOP)));
  }
  for (const auto& [field, v, bound, unit] :
       {std::tuple{"vx", msg.vx, limits.max_vx, "m/s"},
        std::tuple{"vy", msg.vy, limits.max_vy, "m/s"},
        std::tuple{"yaw_rate", msg.yaw_rate, limits.max_yaw_rate, "rad/s"}}) {
    if (const IntakeRefusal c = check_velocity(field, v, bound, unit, reason);
        c != IntakeRefusal::kNone) {
      return refuse(std::move(r), c, std::move(reason));
    }
  }
  r.request.kind = IntakeKind::kMode;
  r.request.mode = static_cast<std::uint8_t>(msg.requested_mode);
  r.request.request_id = msg.request_id;
  r.request.utime = msg.utime;
  r.request.vx = msg.vx;
  r.request.vy = msg.vy;
  r.request.yaw_rate = msg.yaw_rate;
  return r;
}

IntakeResult check_param_set(const legd_msgs::param_set_t& msg, std::int64_t now_us,
                             const IntakeLimits& limits, const ParamTable& table) {
  IntakeResult r;
  r.request_id = msg.request_id;
  r.request_utime = msg.utime;
  r.name = msg.name;
  std::string reason;
  if (const IntakeRefusal a = check_age(msg.utime, now_us, limits, reason);
      a != IntakeRefusal::kNone) {
    return refuse(std::move(r), a, std::move(reason));
  }
  const ParamSpec* p = table.find(msg.name);
  if (p == nullptr) {
    return refuse(std::move(r), IntakeRefusal::kUnknownParameter,
                  "unknown parameter '" + msg.name + "'");
  }
  const double v = msg.value;
  if ((p->flags & kParamReadOnly) != 0) {
    return refuse(std::move(r), IntakeRefusal::kReadOnly, p->name + ": read-only");
  }
  if (!std::isfinite(v)) {
    return refuse(std::move(r), IntakeRefusal::kNotFinite,
                  strf("%s: %g is not finite", p->name.c_str(), v));
  }
  if (v < p->min || v > p->max) {
    return refuse(std::move(r), IntakeRefusal::kOutOfRange,
                  strf("%s: %g is out of range [%g, %g]%s", p->name.c_str(), v, p->min, p->max,
                       unit_suffix(*p).c_str()));
  }
  if ((p->flags & kParamBoolean) != 0 && v != 0.0 && v != 1.0) {
    return refuse(std::move(r), IntakeRefusal::kNotBoolean,
                  strf("%s: %g is not a boolean (0 or 1)", p->name.c_str(), v));
  }
  if ((p->flags & kParamInteger) != 0 && v != std::trunc(v)) {
    return refuse(std::move(r), IntakeRefusal::kNotIntegral,
                  strf("%s: %g is not an integer", p->name.c_str(), v));
  }
  r.request.kind = IntakeKind::kParamSet;
  r.request.owner = p->owner;
  r.request.param_index = p->index;
  r.request.request_id = msg.request_id;
  r.request.utime = msg.utime;
  r.request.value = v;
  return r;
}

IntakeResult check_param_get(const legd_msgs::param_get_t& msg, std::int64_t now_us,
                             const IntakeLimits& limits, const ParamTable& table) {
  IntakeResult r;
  r.request_id = msg.request_id;
  r.request_utime = msg.utime;
  r.name = msg.name;
  std::string reason;
  if (const IntakeRefusal a = check_age(msg.utime, now_us, limits, reason);
      a != IntakeRefusal::kNone) {
    return refuse(std::move(r), a, std::move(reason));
  }
  r.request.kind = IntakeKind::kParamGet;
  r.request.request_id = msg.request_id;
  r.request.utime = msg.utime;
  if (msg.name.empty()) {
    r.request.all_params = true;
    return r;
  }
  const ParamSpec* p = table.find(msg.name);
  if (p == nullptr) {
    return refuse(std::move(r), IntakeRefusal::kUnknownParameter,
                  "unknown parameter '" + msg.name + "'");
  }
  r.request.owner = p->owner;
  r.request.param_index = p->index;
  return r;
}

namespace {
template <class Message>
bool decode(const void* data, std::size_t size, Message& out, IntakeResult& r, const char* type) {
  if (legd::msgs::try_decode(data, size, out)) return true;
  r.refusal = IntakeRefusal::kMalformed;
  r.reason = strf("malformed: %zu bytes are not a legd_msgs.%s (wrong type, truncated or corrupt)",
                  size, type);
  return false;
}
}  // namespace

IntakeResult intake_mode_command(const void* data, std::size_t size, std::int64_t now_us,
                                 const IntakeLimits& limits) {
  legd_msgs::mode_command_t msg{};
  IntakeResult r;
  if (!decode(data, size, msg, r, "mode_command_t")) return r;
  return check_mode_command(msg, now_us, limits);
}

IntakeResult intake_param_set(const void* data, std::size_t size, std::int64_t now_us,
                              const IntakeLimits& limits, const ParamTable& table) {
  legd_msgs::param_set_t msg{};
  IntakeResult r;
  if (!decode(data, size, msg, r, "param_set_t")) return r;
  return check_param_set(msg, now_us, limits, table);
}

IntakeResult intake_param_get(const void* data, std::size_t size, std::int64_t now_us,
                              const IntakeLimits& limits, const ParamTable& table) {
  legd_msgs::param_get_t msg{};
  IntakeResult r;
  if (!decode(data, size, msg, r, "param_get_t")) return r;
  return check_param_get(msg, now_us, limits, table);
}

bool submit(IntakeResult& r, IntakeRing& ring) {
  if (!r.ok()) return false;
  if (ring.try_push(r.request)) return true;
  r.refusal = IntakeRefusal::kQueueFull;
  r.reason = strf("queue full: %zu requests wait for the real-time thread (%llu dropped so far)",
                  ring.capacity(), static_cast<unsigned long long>(ring.dropped()));
  return false;
}

legd_msgs::param_ack_t make_refusal_ack(const IntakeResult& r, std::int64_t now_us,
                                        double value_in_force) {
  legd_msgs::param_ack_t ack{};
  ack.utime = now_us;
  ack.request_id = r.request_id;
  ack.request_utime = r.request_utime;
  ack.name = r.name;
  ack.ok = r.ok();
  ack.reason = r.reason;
  ack.value = r.refusal == IntakeRefusal::kUnknownParameter ? 0.0 : value_in_force;
  return ack;
}

}  // namespace legd::daemon
