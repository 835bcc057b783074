// The daemon's threads together, as legd runs them (daemon/app/src/main.cpp), for TSan
// (ctest label threads; the TSan job runs it, docs/testing.md): the tick on a real-time
// thread of its own (DaemonCore with the simulated robot, sim_harness.hpp), the
// LcmBridge's receive and telemetry threads on udpm (inside tools/netns-run's namespace),
// and the main thread doing what legd's does: controller reloads (make_controller,
// offer_controller, take_retired, destroying the old instance, set_controller_name) and
// posting events, while a tool's requests (mode commands, parameter sets and gets)
// arrive over LCM. Asserts that it all happened: CONTROL reached on LCM requests,
// parameter sets acknowledged, controllers switched, telemetry published. Under TSan any
// data race between these threads fails the test.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <lcm/lcm-cpp.hpp>
#include <legd_msgs/event_t.hpp>
#include <legd_msgs/mode_command_t.hpp>
#include <legd_msgs/param_ack_t.hpp>
#include <legd_msgs/param_get_t.hpp>
#include <legd_msgs/param_set_t.hpp>
#include <legd_msgs/robot_state_t.hpp>
#include <thread>

#include "legd/daemon/app/lcm_bridge.hpp"
#include "legd/lcm/decode.hpp"
#include "legd/lcm/defaults.hpp"
#include "sim_harness.hpp"
#include "sim_test_util.hpp"

namespace legd {
namespace {

namespace ch = legd::msgs::channel;
using Clock = std::chrono::steady_clock;

struct Handler {
  std::function<void(const lcm::ReceiveBuffer*, const std::string&)> f;
  void handle(const lcm::ReceiveBuffer* buf, const std::string& channel) { f(buf, channel); }
};

TEST(DaemonThreads, TickLcmThreadsAndReloadsRunTogether) {
  const config::Config& cfg = testing::sim_config();
  const legd_robot_info info = daemon::robot_info_from(cfg);
  testing::DaemonSim d(cfg, testing::hold_fault_plugin(), "");
  daemon::DaemonCore& core = d.core();
  daemon::LcmBridge bridge(core, cfg);
  bridge.start();

  // The real-time thread: ticks back to back, a little slower than the telemetry drains.
  std::atomic<bool> stop{false};
  std::atomic<std::uint64_t> ticks{0};
  std::thread rt([&] {
    while (!stop.load()) {
      d.tick();
      ticks.fetch_add(1);
      std::this_thread::sleep_for(std::chrono::microseconds(300));
    }
  });

  // The tool: its own LCM instance, requests out, replies in.
  lcm::LCM tool(cfg.lcm.url);
  ASSERT_TRUE(tool.good());
  std::int8_t mode_seen = -1;
  int acks = 0, acks_ok = 0, events = 0, states = 0;
  Handler on_state{[&](const lcm::ReceiveBuffer* b, const std::string&) {
    legd_msgs::robot_state_t s;
    if (legd::msgs::try_decode(b->data, b->data_size, s)) {
      mode_seen = s.daemon_mode;
      ++states;
    }
  }};
  Handler on_ack{[&](const lcm::ReceiveBuffer* b, const std::string&) {
    legd_msgs::param_ack_t a;
    if (legd::msgs::try_decode(b->data, b->data_size, a)) {
      ++acks;
      acks_ok += a.ok ? 1 : 0;
    }
  }};
  Handler on_event{[&](const lcm::ReceiveBuffer*, const std::string&) { ++events; }};
  tool.subscribe(ch::kState, &Handler::handle, &on_state);
  tool.subscribe(ch::kParamAck, &Handler::handle, &on_ack);
  tool.subscribe(ch::kEvent, &Handler::handle, &on_event);
  std::int64_t id = 1;
  const auto send_mode = [&](std::int8_t mode) {
    legd_msgs::mode_command_t m{};
    m.utime = daemon::LcmBridge::now_us();
    m.request_id = id++;
    m.requested_mode = mode;
    tool.publish(ch::kMode, &m);
  };
  const auto pump = [&](double seconds, const std::function<bool()>& done) {
    const auto end = Clock::now() + std::chrono::duration<double>(seconds);
    while (Clock::now() < end && !done()) tool.handleTimeout(10);
    return done();
  };

  // Stand up on LCM requests (repeated: LCM is UDP, and STAND_UP waits for DAMPING).
  auto next = Clock::now();
  const bool standing = pump(120.0, [&] {
    // Done first: a request sent once CONTROL is seen would be a DAMPING.
    if (mode_seen == legd_msgs::mode_command_t::MODE_CONTROL) return true;
    if (Clock::now() >= next && mode_seen != legd_msgs::mode_command_t::MODE_STAND_UP) {
      send_mode(mode_seen == legd_msgs::mode_command_t::MODE_DAMPING ? legd_msgs::mode_command_t::MODE_STAND_UP
                                                                     : legd_msgs::mode_command_t::MODE_DAMPING);
      next = Clock::now() + std::chrono::milliseconds(200);
    }
    return mode_seen == legd_msgs::mode_command_t::MODE_CONTROL;
  });
  EXPECT_TRUE(standing) << "last daemon_mode " << static_cast<int>(mode_seen) << " after " << ticks.load() << " ticks";

  // Reloads from this thread while parameter requests come in over LCM.
  int switches = 0, offers = 0;
  std::unique_ptr<controller::ControllerInstance> retired;
  const auto reload_until = Clock::now() + std::chrono::seconds(4);
  int sets = 0;
  while (Clock::now() < reload_until) {
    if (!core.switch_in_flight()) {
      auto instance = controller::make_controller(testing::hold_fault_plugin(), "", info);
      if (core.offer_controller(instance)) {
        ++offers;
        bridge.post_event(legd_msgs::event_t::SEVERITY_INFO, 600, "daemon/controller", "reload offered");
      }
    } else if ((retired = core.take_retired()) != nullptr || !core.switch_in_flight()) {
      bridge.set_controller_name(core.controller_name());
      if (retired) ++switches;
      retired.reset();  // destroyed here, never on the real-time thread
    }
    legd_msgs::param_set_t set{};
    set.utime = daemon::LcmBridge::now_us();
    set.request_id = id++;
    set.name = "controller/fault";
    set.value = 0.0;  // healthy: a set that changes nothing
    tool.publish(ch::kParamSet, &set);
    ++sets;
    legd_msgs::param_get_t get{};
    get.utime = daemon::LcmBridge::now_us();
    get.request_id = id++;
    get.name = (sets % 2 == 0) ? "" : "daemon/height_offset";
    tool.publish(ch::kParamGet, &get);
    send_mode(legd_msgs::mode_command_t::MODE_CONTROL);  // "already": carries velocities
    pump(0.05, [] { return false; });
  }
  pump(1.0, [] { return false; });

  stop = true;
  rt.join();
  bridge.stop();
  if (auto last = core.take_retired()) ++switches;

  EXPECT_GE(offers, 3);
  EXPECT_GE(switches, 3) << offers << " offers";
  EXPECT_GE(acks_ok, sets / 2) << acks << " acks for " << sets << " sets and as many gets";
  EXPECT_GT(states, 100);
  EXPECT_GT(events, 0);
  EXPECT_GT(bridge.counters().published.load(), 100u);
  EXPECT_EQ(core.safety().state(), daemon::State::kControl) << daemon::state_name(core.safety().state());
}

}  // namespace
}  // namespace legd
