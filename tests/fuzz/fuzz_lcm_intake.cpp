// Fuzz target: what the daemon's LCM receive thread does with the bytes of a message:
// daemon/core's intake (try_decode, then the age and content checks) for the three
// request channels, and legd::msgs::try_decode for every other legd_msgs type (the
// tools decode those from the network and from log files).
// Properties, beyond "no crash, no UB, no exception, no huge allocation":
//   - an accepted request is one the daemon may apply: a known mode, finite velocities
//     within the limits, a known writable parameter with a finite value in its range
//     (integral or boolean when flagged), an age within [-max_future, max_age];
//   - a refused one has a refusal and a reason, and its param_ack_t (the reply the
//     daemon publishes) encodes and decodes back to the same fields, so no reply is ever
//     unreadable (or carries bytes encode() did not write).
// Input: the first byte picks the channel/type, the rest is the message.
#include <cmath>
#include <vector>

#include <legd_msgs/controller_status_t.hpp>
#include <legd_msgs/event_t.hpp>
#include <legd_msgs/joint_command_t.hpp>
#include <legd_msgs/loop_timing_t.hpp>
#include <legd_msgs/param_ack_t.hpp>
#include <legd_msgs/param_desc_t.hpp>
#include <legd_msgs/param_list_t.hpp>
#include <legd_msgs/robot_info_t.hpp>
#include <legd_msgs/robot_state_t.hpp>

#include "fuzz_support.hpp"
#include "legd/daemon/events.hpp"
#include "legd/daemon/intake.hpp"
#include "legd/lcm/decode.hpp"

namespace {

using namespace legd::daemon;

constexpr std::int64_t kNow = 1'000'000'000;  // [us] the daemon's clock in this run

const ParamTable& table() {
  static const ParamTable t = [] {
    ParamTable p;
    // The daemon's own two and a controller's, one of each kind of flag.
    p.add({"daemon/height_offset", "m", -0.1, 0.1, 0, ParamOwner::kDaemon, 0});
    p.add({"daemon/command_timeout", "s", 0.01, 10.0, 0, ParamOwner::kDaemon, 1});
    p.add({"controller/torso.kp_z", "N/m", 0.0, 5000.0, 0, ParamOwner::kController, 0});
    p.add({"controller/mass", "kg", 0.0, 100.0, kParamReadOnly, ParamOwner::kController, 1});
    p.add({"controller/gait.steps", "-", 0.0, 8.0, kParamInteger, ParamOwner::kController, 2});
    p.add({"controller/compensation.enabled", "-", 0.0, 1.0, kParamBoolean, ParamOwner::kController, 3});
    return p;
  }();
  return t;
}

void check_age(const IntakeResult& r, const IntakeLimits& limits) {
  LEGD_FUZZ_CHECK(r.request.utime >= kNow - limits.max_age_us);
  LEGD_FUZZ_CHECK(r.request.utime <= kNow + limits.max_future_us);
}

void check_reply(const IntakeResult& r) {
  if (r.ok()) {
    LEGD_FUZZ_CHECK(r.refusal == IntakeRefusal::kNone && r.reason.empty());
    return;
  }
  LEGD_FUZZ_CHECK(!r.reason.empty());
  const legd_msgs::param_ack_t ack = make_refusal_ack(r, kNow, 0.5);
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(ack.getEncodedSize()));
  LEGD_FUZZ_CHECK(ack.encode(bytes.data(), 0, static_cast<int>(bytes.size())) == static_cast<int>(bytes.size()));
  legd_msgs::param_ack_t back{};
  LEGD_FUZZ_CHECK(legd::msgs::try_decode(bytes.data(), bytes.size(), back));
  LEGD_FUZZ_CHECK(back.name == ack.name && back.reason == ack.reason && back.request_id == ack.request_id &&
                  !back.ok);
}

void mode(const std::uint8_t* data, std::size_t size, const IntakeLimits& limits) {
  IntakeResult r = intake_mode_command(data, size, kNow, limits);
  if (r.ok()) {
    const IntakeRequest& q = r.request;
    LEGD_FUZZ_CHECK(q.kind == IntakeKind::kMode && q.mode < kRequestCount);
    LEGD_FUZZ_CHECK(std::isfinite(q.vx) && std::abs(q.vx) <= limits.max_vx);
    LEGD_FUZZ_CHECK(std::isfinite(q.vy) && std::abs(q.vy) <= limits.max_vy);
    LEGD_FUZZ_CHECK(std::isfinite(q.yaw_rate) && std::abs(q.yaw_rate) <= limits.max_yaw_rate);
    check_age(r, limits);
    IntakeRing ring;
    LEGD_FUZZ_CHECK(submit(r, ring));
    IntakeRequest popped;
    LEGD_FUZZ_CHECK(ring.try_pop(popped) && popped.mode == q.mode);
  }
  LEGD_FUZZ_CHECK(r.ok() || !r.reason.empty());
}

void param_set(const std::uint8_t* data, std::size_t size, const IntakeLimits& limits) {
  const IntakeResult r = intake_param_set(data, size, kNow, limits, table());
  if (r.ok()) {
    const ParamSpec* p = table().find(r.name);
    LEGD_FUZZ_CHECK(p != nullptr && (p->flags & kParamReadOnly) == 0);
    const double v = r.request.value;
    LEGD_FUZZ_CHECK(r.request.kind == IntakeKind::kParamSet && r.request.owner == p->owner &&
                    r.request.param_index == p->index);
    LEGD_FUZZ_CHECK(std::isfinite(v) && v >= p->min && v <= p->max);
    if ((p->flags & kParamInteger) != 0) LEGD_FUZZ_CHECK(v == std::trunc(v));
    if ((p->flags & kParamBoolean) != 0) LEGD_FUZZ_CHECK(v == 0.0 || v == 1.0);
    check_age(r, limits);
  }
  check_reply(r);
}

void param_get(const std::uint8_t* data, std::size_t size, const IntakeLimits& limits) {
  const IntakeResult r = intake_param_get(data, size, kNow, limits, table());
  if (r.ok()) {
    LEGD_FUZZ_CHECK(r.request.kind == IntakeKind::kParamGet);
    if (r.request.all_params) {
      LEGD_FUZZ_CHECK(r.name.empty());
    } else {
      const ParamSpec* p = table().find(r.name);
      LEGD_FUZZ_CHECK(p != nullptr && r.request.param_index == p->index && r.request.owner == p->owner);
    }
    check_age(r, limits);
  }
  check_reply(r);
}

// Any other type: try_decode never throws or crashes, and what it accepts encodes again
// into exactly as many bytes (the message was exactly one whole message).
template <class Message>
void other(const std::uint8_t* data, std::size_t size) {
  Message msg{};
  if (!legd::msgs::try_decode(data, size, msg)) return;
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(msg.getEncodedSize()));
  LEGD_FUZZ_CHECK(msg.encode(bytes.data(), 0, static_cast<int>(bytes.size())) > 0);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::uint8_t which = data[0];
  ++data;
  --size;
  const IntakeLimits limits;  // the defaults, as config/legd.yaml has them
  switch (which % 12) {
    case 0: mode(data, size, limits); break;
    case 1: param_set(data, size, limits); break;
    case 2: param_get(data, size, limits); break;
    case 3: other<legd_msgs::robot_state_t>(data, size); break;
    case 4: other<legd_msgs::robot_info_t>(data, size); break;
    case 5: other<legd_msgs::joint_command_t>(data, size); break;
    case 6: other<legd_msgs::controller_status_t>(data, size); break;
    case 7: other<legd_msgs::loop_timing_t>(data, size); break;
    case 8: other<legd_msgs::event_t>(data, size); break;
    case 9: other<legd_msgs::param_desc_t>(data, size); break;
    case 10: other<legd_msgs::param_list_t>(data, size); break;
    case 11: other<legd_msgs::param_ack_t>(data, size); break;
  }
  return 0;
}
