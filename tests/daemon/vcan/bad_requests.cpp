// legd-test-bad-requests: sends the running daemon bad LCM requests and checks that
// each one is refused with its reason while the loop goes on undisturbed (issue 6,
// "a bad LCM command is refused with its reason; the loop is undisturbed"). For
// requests_test.sh, inside tools/vcan-run with the daemon in CONTROL.
//
//   legd-test-bad-requests [--timeout S]
//
// Mode commands are answered by an event_t (code 400 + the refusal), parameter
// requests by a param_ack_t (ok false, the reason). A message of another type on a
// channel is "malformed". Afterwards: the daemon is still in CONTROL, its tick went on,
// no fault event came, and a good request is still accepted. Exit 0 if all of it holds,
// 1 otherwise (each failure printed); FIGURE lines at the end.
#include <lcm/lcm-cpp.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <legd_msgs/event_t.hpp>
#include <legd_msgs/mode_command_t.hpp>
#include <legd_msgs/param_ack_t.hpp>
#include <legd_msgs/param_get_t.hpp>
#include <legd_msgs/param_set_t.hpp>
#include <legd_msgs/robot_state_t.hpp>
#include <string>
#include <vector>

#include "legd/lcm/decode.hpp"
#include "legd/lcm/defaults.hpp"
#include "legd/lcm_tools/clock.hpp"
#include "legd/lcm_tools/session.hpp"

namespace {

namespace ch = legd::msgs::channel;
using legd::lcm_tools::monotonic_s;
using legd::lcm_tools::monotonic_us;

struct Seen {
  std::vector<legd_msgs::event_t> events;
  std::vector<legd_msgs::param_ack_t> acks;
  legd_msgs::robot_state_t state{};
  bool have_state = false;
};

int failures = 0;
void fail(const std::string& what) {
  std::fprintf(stderr, "bad_requests: FAIL: %s\n", what.c_str());
  ++failures;
}

}  // namespace

int main(int argc, char** argv) {
  double timeout = 30.0;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--timeout") == 0) timeout = std::atof(argv[i + 1]);
  }
  auto lcm = legd::lcm_tools::open_lcm(legd::msgs::kUrl);
  Seen seen;
  legd::lcm_tools::RawSubscription s_event(*lcm, ch::kEvent, [&](const lcm::ReceiveBuffer& b, const std::string&) {
    legd_msgs::event_t e;
    if (legd::msgs::try_decode(b.data, b.data_size, e)) seen.events.push_back(e);
  });
  legd::lcm_tools::RawSubscription s_ack(*lcm, ch::kParamAck, [&](const lcm::ReceiveBuffer& b, const std::string&) {
    legd_msgs::param_ack_t a;
    if (legd::msgs::try_decode(b.data, b.data_size, a)) seen.acks.push_back(a);
  });
  legd::lcm_tools::RawSubscription s_state(*lcm, ch::kState, [&](const lcm::ReceiveBuffer& b, const std::string&) {
    if (legd::msgs::try_decode(b.data, b.data_size, seen.state)) seen.have_state = true;
  });

  const double deadline = monotonic_s() + timeout;
  if (!legd::lcm_tools::handle_until(*lcm, deadline, [&] {
        return seen.have_state && seen.state.daemon_mode == legd_msgs::mode_command_t::MODE_CONTROL;
      })) {
    fail("the daemon was not in CONTROL within the timeout");
    return 1;
  }
  const std::int64_t tick_before = seen.state.tick;
  const std::size_t events_before = seen.events.size();
  std::int64_t id = 7'000'000'000 + static_cast<std::int64_t>(monotonic_us() % 1'000'000) * 1000;
  int refused = 0;

  // A mode command: expect an event with `code` naming this request id (or any id for
  // a message that did not decode, whose id is unknown).
  auto expect_event = [&](const char* what, std::int32_t code, std::int64_t rid) {
    std::string needle = "command ";
    needle += std::to_string(rid);
    needle += " refused";
    const bool ok = legd::lcm_tools::handle_until(*lcm, monotonic_s() + 10.0, [&] {
      for (const auto& e : seen.events) {
        if (e.code != code) continue;
        if (rid == 0 || e.text.find(needle) != std::string::npos) return true;
      }
      return false;
    });
    if (!ok) return fail(std::string(what) + ": no event " + std::to_string(code));
    ++refused;
    std::printf("refused as expected: %s (event %d)\n", what, code);
  };
  auto mode = [&](std::int64_t utime, std::int8_t m, double vx) {
    legd_msgs::mode_command_t c{};
    c.utime = utime;
    c.request_id = ++id;
    c.requested_mode = m;
    c.vx = vx;
    legd::lcm_tools::publish_or_throw(*lcm, ch::kMode, c);
    return c.request_id;
  };
  const std::int8_t control = legd_msgs::mode_command_t::MODE_CONTROL;
  expect_event("stale mode command (utime 5 s old)", 402, mode(monotonic_us() - 5'000'000, control, 0.1));
  expect_event("mode command from the future (+5 s)", 403, mode(monotonic_us() + 5'000'000, control, 0.1));
  expect_event("unknown mode 42", 404, mode(monotonic_us(), 42, 0.0));
  expect_event("NaN velocity", 405, mode(monotonic_us(), control, std::nan("")));
  expect_event("velocity out of range (9 m/s)", 406, mode(monotonic_us(), control, 9.0));
  {
    legd_msgs::param_get_t wrong{};
    wrong.utime = monotonic_us();
    wrong.request_id = ++id;
    wrong.name = "controller/torso.kp_z";
    legd::lcm_tools::publish_or_throw(*lcm, ch::kMode, wrong);  // another type on LEGD_MODE
    expect_event("a param_get_t on LEGD_MODE", 401, 0);
  }

  // Parameter requests: expect an ack (ok false) whose reason contains `why`.
  auto expect_ack = [&](const char* what, std::int64_t rid, const char* why) {
    const legd_msgs::param_ack_t* got = nullptr;
    (void)legd::lcm_tools::handle_until(*lcm, monotonic_s() + 10.0, [&] {
      for (const auto& a : seen.acks) {
        if (a.request_id == rid && (rid != 0 || a.reason.find(why) != std::string::npos)) got = &a;
      }
      return got != nullptr;
    });
    if (got == nullptr) return fail(std::string(what) + ": no ack");
    if (got->ok) return fail(std::string(what) + ": accepted");
    if (got->reason.find(why) == std::string::npos) {
      return fail(std::string(what) + ": reason '" + got->reason + "' does not say '" + why + "'");
    }
    ++refused;
    std::printf("refused as expected: %s: %s\n", what, got->reason.c_str());
  };
  auto set = [&](std::int64_t utime, const std::string& name, double value) {
    legd_msgs::param_set_t p{};
    p.utime = utime;
    p.request_id = ++id;
    p.name = name;
    p.value = value;
    legd::lcm_tools::publish_or_throw(*lcm, ch::kParamSet, p);
    return p.request_id;
  };
  expect_ack("stale set (5 s old)", set(monotonic_us() - 5'000'000, "controller/torso.kp_z", 900), "stale");
  expect_ack("unknown parameter", set(monotonic_us(), "controller/no_such_gain", 1), "unknown parameter");
  expect_ack("out of range", set(monotonic_us(), "controller/torso.kp_z", 1e9), "out of range");
  expect_ack("NaN value", set(monotonic_us(), "controller/torso.kp_z", std::nan("")), "not finite");
  {
    legd_msgs::mode_command_t wrong{};
    wrong.utime = monotonic_us();
    wrong.request_id = ++id;
    wrong.requested_mode = legd_msgs::mode_command_t::MODE_ESTOP;
    legd::lcm_tools::publish_or_throw(*lcm, ch::kParamSet, wrong);  // another type on LEGD_PARAM_SET
    expect_ack("a mode_command_t (ESTOP) on LEGD_PARAM_SET", 0, "malformed");
    const char garbage[] = "\x01\x02 definitely not LCM";
    if (lcm->publish(ch::kParamGet, garbage, sizeof garbage) != 0) fail("cannot publish garbage");
    seen.acks.clear();
    expect_ack("garbage bytes on LEGD_PARAM_GET", 0, "malformed");
  }

  // The loop went on: still CONTROL, ticking, no fault; a good request still accepted.
  const std::int64_t good = set(monotonic_us(), "daemon/height_offset", 0.0);
  const bool acked = legd::lcm_tools::handle_until(*lcm, monotonic_s() + 10.0, [&] {
    for (const auto& a : seen.acks)
      if (a.request_id == good) return true;
    return false;
  });
  bool good_ok = false;
  for (const auto& a : seen.acks)
    if (a.request_id == good) good_ok = a.ok;
  if (!acked || !good_ok) fail("a good parameter set after the bad ones was not accepted");
  (void)legd::lcm_tools::handle_until(*lcm, monotonic_s() + 0.5, [] { return false; });
  if (seen.state.daemon_mode != control) fail("left CONTROL: mode " + std::to_string(seen.state.daemon_mode));
  if (seen.state.tick <= tick_before) fail("the tick did not advance");
  int faults = 0;
  for (std::size_t i = events_before; i < seen.events.size(); ++i) {
    const auto c = seen.events[i].code;
    if (c >= 200 && c < 300) {
      ++faults;
      fail("fault event: " + seen.events[i].text);
    }
  }
  std::printf("FIGURE bad_requests.refused %d count\n", refused);
  std::printf("FIGURE bad_requests.ticks_during %lld ticks\n",
              static_cast<long long>(seen.state.tick - tick_before));
  std::printf("FIGURE bad_requests.fault_events %d count\n", faults);
  std::printf("bad_requests: %s\n", failures == 0 ? "PASS" : "FAIL");
  return failures == 0 ? 0 : 1;
}
