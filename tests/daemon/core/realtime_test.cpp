// One whole daemon/core tick, as the daemon's loop will run it (clock wait, intake ring
// drained into the state machine, safety output, validation, fault, event ring,
// timing window), repeated through stand-up, control with faults, sit-down and estop:
// zero heap allocations, counted by AllocationCounter (which demonstrably counts).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <vector>

#include "legd/daemon/events.hpp"
#include "legd/daemon/intake.hpp"
#include "legd/daemon/loop_clock.hpp"
#include "legd/daemon/safety.hpp"
#include "legd/daemon/validator.hpp"
#include "legd/testing/alloc_counter.hpp"
#include "test_util.hpp"

namespace legd::daemon {
namespace {

using namespace std::chrono_literals;

TEST(RealTime, TheCounterSeesAllocations) {
  testing::AllocationCounter counter;
  auto v = std::make_unique<std::vector<int>>(100);
  EXPECT_GE(counter.allocations(), 2u);
}

TEST(RealTime, AWholeCoreTickDoesNotAllocate) {
  // Configure time: everything sized here.
  test::FakeClock clock;
  clock.wake_latency_ns = 40'000;
  auto loop = std::make_unique<PeriodicLoop>(clock, 2500us);
  auto events = std::make_unique<EventRing>();
  auto intake = std::make_unique<IntakeRing>();
  SafetyMachine sm(test::safety_config(40, 40), events.get());
  ValidatorLimits lim;
  lim.joint_count = test::kJoints;
  for (std::uint32_t i = 0; i < test::kJoints; ++i) {
    lim.torque_limit[i] = 40.0;
    lim.rate_limit[i] = 10.0;
  }
  OutputValidator validator(lim);
  std::array<double, test::kJoints> q = test::kLying;
  legd_controller_output out{};
  std::uint64_t sent = 0, controller_ticks = 0, rejected = 0, events_seen = 0, requests = 0;

  auto tick_once = [&](std::uint64_t n, FaultMask faults) {
    const LoopTick t = loop->wait();
    sm.begin_tick(t.tick, q, faults, faults ? 3 : -1, 0);
    IntakeRequest r;
    while (intake->try_pop(r)) {
      ++requests;
      if (r.kind == IntakeKind::kMode) sm.request_raw(r.mode, r.request_id);
    }
    const SafetyOutput& o = sm.output();
    if (o.run_controller) {
      if (o.activate_controller) validator.reset(std::span<const double>(q.data(), q.size()));
      ++controller_ticks;
      // A fake plugin: small torques, NaN now and then, an over-limit spike.
      out = {};
      out.joint_count = test::kJoints;
      for (std::uint32_t i = 0; i < test::kJoints; ++i) out.tau[i] = std::sin(0.01 * n + i);
      if (n % 97 == 0) out.tau[2] = std::nan("");
      if (n % 89 == 0) out.tau[5] = 80.0;
      const ValidationResult vr = validator.validate(out);
      if (!vr.ok()) {
        ++rejected;
        sm.fault(Fault::kValidationFailed, static_cast<std::int16_t>(vr.joint), vr.code());
      }
    }
    sent += sm.output().joint_count;  // what would go to the drives
    EventRecord e;
    while (events->try_pop(e)) ++events_seen;  // the telemetry side, here for the count
    clock.advance(90'000);
    loop->finish_tick();
    if (n % 400 == 0) {
      const LoopTimingSummary s = loop->take_window();
      sent += s.window_ticks > 0 ? 0 : 1;
    }
  };
  // The LCM thread's part happens outside the counted scope (it allocates by design);
  // only the RT side is counted.
  auto queue_mode = [&](Request r) {
    IntakeRequest q_req;
    q_req.kind = IntakeKind::kMode;
    q_req.mode = static_cast<std::uint8_t>(r);
    ASSERT_TRUE(intake->try_push(q_req));
  };

  loop->start();
  std::size_t allocations = 0;
  std::uint64_t n = 0;
  for (int cycle = 0; cycle < 20; ++cycle) {
    queue_mode(Request::kDamping);
    queue_mode(Request::kStandUp);
    {
      testing::AllocationCounter counter;
      for (int k = 0; k < 200; ++k) tick_once(++n, 0);
      allocations += counter.allocations();
    }
    q = test::kStand;
    queue_mode(Request::kStandUp);  // after a validation fault: DAMPING -> STAND_UP again
    {
      testing::AllocationCounter counter;
      for (int k = 0; k < 200; ++k) tick_once(++n, k == 150 ? mask(Fault::kDriveStale) : 0);
      allocations += counter.allocations();
    }
    queue_mode(Request::kEstop);
    queue_mode(Request::kClearEstop);
    queue_mode(Request::kIdle);
    {
      testing::AllocationCounter counter;
      for (int k = 0; k < 100; ++k) tick_once(++n, 0);
      allocations += counter.allocations();
    }
    q = test::kLying;
  }
  EXPECT_EQ(allocations, 0u);
  // The paths ran: the controller, rejections, events, requests.
  EXPECT_GT(controller_ticks, 1000u);
  EXPECT_GT(rejected, 10u);
  EXPECT_GT(events_seen, 100u);
  EXPECT_EQ(requests, 20u * 6u);
  EXPECT_GT(sent, 0u);
  EXPECT_EQ(sm.events_dropped(), 0u);
}

}  // namespace
}  // namespace legd::daemon
