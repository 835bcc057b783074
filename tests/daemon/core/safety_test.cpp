// SafetyMachine: the whole (state, request) table, every fault from every state, the
// latched ESTOP, the interpolations and the commands of every state.
#include "legd/daemon/safety.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <memory>
#include <vector>

#include "test_util.hpp"

namespace legd::daemon {
namespace {

using test::kJoints;
using test::kLying;
using test::kStand;

constexpr std::array<State, kStateCount> kStates = {State::kIdle,    State::kDamping,
                                                    State::kStandUp, State::kControl,
                                                    State::kSitDown, State::kEstop};
constexpr std::array<Request, kRequestCount> kRequests = {
    Request::kIdle,    Request::kDamping, Request::kStandUp,   Request::kControl,
    Request::kSitDown, Request::kEstop,   Request::kClearEstop};
constexpr std::array<Fault, kFaultCount> kFaults = {
    Fault::kDriveStale,     Fault::kOverruns,      Fault::kPluginError,   Fault::kValidationFailed,
    Fault::kDriveFault,     Fault::kPluginOverrun, Fault::kPluginCrashed, Fault::kPluginThrew,
    Fault::kImuStale,       Fault::kPositionLimit, Fault::kVelocityLimit, Fault::kBusOff,
    Fault::kBusErrorPassive, Fault::kBusTxFull};

std::vector<EventRecord> drain(EventRing& ring) {
  std::vector<EventRecord> out;
  EventRecord e;
  while (ring.try_pop(e)) out.push_back(e);
  return out;
}

// A machine, its event ring and a measured posture, with helpers to reach each state
// through valid requests only.
struct Rig {
  std::unique_ptr<EventRing> events = std::make_unique<EventRing>();
  SafetyMachine sm{test::safety_config(), events.get()};
  std::uint64_t tick = 0;
  std::array<double, kJoints> q = kLying;

  void step(FaultMask faults = 0) { sm.begin_tick(++tick, q, faults); }

  void reach(State s) {
    step();
    switch (s) {
      case State::kIdle: break;
      case State::kDamping: ASSERT_EQ(sm.request(Request::kDamping), Refusal::kNone); break;
      case State::kEstop: ASSERT_EQ(sm.request(Request::kEstop), Refusal::kNone); break;
      case State::kStandUp:
        reach(State::kDamping);
        ASSERT_EQ(sm.request(Request::kStandUp), Refusal::kNone);
        break;
      case State::kControl:
        reach(State::kStandUp);
        while (sm.state() == State::kStandUp) step();
        break;
      case State::kSitDown:
        reach(State::kControl);
        q = kStand;
        step();
        ASSERT_EQ(sm.request(Request::kSitDown), Refusal::kNone);
        break;
    }
    ASSERT_EQ(sm.state(), s);
    drain(*events);
  }
};

// The expected table, written out independently of SafetyMachine::table.
struct Expect {
  Refusal refusal;
  State to;
};
constexpr Refusal OK = Refusal::kNone;
constexpr Refusal SAME = Refusal::kAlreadyInState;
constexpr Refusal WRONG = Refusal::kWrongState;
constexpr Refusal LATCHED = Refusal::kEstopLatched;
constexpr Refusal NOTE = Refusal::kNotInEstop;
constexpr State I = State::kIdle, D = State::kDamping, U = State::kStandUp,
                C = State::kControl, S = State::kSitDown, E = State::kEstop;
// Rows: the state before, in kStates order. Columns: the request, in kRequests order.
// Each cell: the refusal (OK = accepted) and the state after.
// clang-format off
const Expect kTable[kStateCount][kRequestCount] = {
    //             IDLE         DAMPING      STAND_UP     CONTROL      SIT_DOWN     ESTOP        CLEAR_ESTOP
    /* IDLE     */ {{SAME, I},   {OK, D},      {WRONG, I},  {WRONG, I},  {WRONG, I},  {OK, E},     {NOTE, I}},
    /* DAMPING  */ {{OK, I},     {SAME, D},    {OK, U},     {WRONG, D},  {WRONG, D},  {OK, E},     {NOTE, D}},
    /* STAND_UP */ {{WRONG, U},  {OK, D},      {SAME, U},   {WRONG, U},  {OK, S},     {OK, E},     {NOTE, U}},
    /* CONTROL  */ {{WRONG, C},  {OK, D},      {WRONG, C},  {SAME, C},   {OK, S},     {OK, E},     {NOTE, C}},
    /* SIT_DOWN */ {{WRONG, S},  {OK, D},      {WRONG, S},  {WRONG, S},  {SAME, S},   {OK, E},     {NOTE, S}},
    /* ESTOP    */ {{LATCHED, E}, {LATCHED, E}, {LATCHED, E}, {LATCHED, E}, {LATCHED, E}, {SAME, E},  {OK, D}},
};
// clang-format on

TEST(SafetyMachine, TransitionTableOverAllStateRequestPairs) {
  for (std::size_t si = 0; si < kStateCount; ++si) {
    for (std::size_t ri = 0; ri < kRequestCount; ++ri) {
      const State from = kStates[si];
      const Request r = kRequests[ri];
      const Expect want = kTable[si][ri];
      SCOPED_TRACE(std::string(state_name(from)) + " + " + request_name(r));
      Rig rig;
      rig.reach(from);
      EXPECT_EQ(SafetyMachine::table(from, r).refusal, want.refusal);
      EXPECT_EQ(rig.sm.request(r, 1000 + static_cast<std::int64_t>(ri)), want.refusal);
      EXPECT_EQ(rig.sm.state(), want.to);
      const auto ev = drain(*rig.events);
      if (want.refusal == SAME) {  // a repeated request is not news
        EXPECT_TRUE(ev.empty());
        continue;
      }
      ASSERT_EQ(ev.size(), 1u) << "every other request leaves exactly one event";
      EXPECT_EQ(ev[0].request, r);
      EXPECT_EQ(ev[0].request_id, 1000 + static_cast<std::int64_t>(ri));
      EXPECT_EQ(ev[0].from, from);
      EXPECT_EQ(ev[0].to, want.to);
      EXPECT_EQ(ev[0].refusal, want.refusal);
      EXPECT_EQ(ev[0].code,
                want.refusal == OK ? EventCode::kRequestAccepted : EventCode::kRequestRefused);
      EXPECT_EQ(rig.sm.output().state, want.to);
    }
  }
}

TEST(SafetyMachine, UnknownRawRequestIsRefusedWithItsReason) {
  for (const std::int32_t raw : {-1, 7, 100}) {
    Rig rig;
    rig.reach(State::kDamping);
    EXPECT_EQ(rig.sm.request_raw(raw, 5), Refusal::kUnknownRequest);
    EXPECT_EQ(rig.sm.state(), State::kDamping);
    const auto ev = drain(*rig.events);
    ASSERT_EQ(ev.size(), 1u);
    EXPECT_EQ(ev[0].code, EventCode::kRequestRefused);
    EXPECT_EQ(ev[0].refusal, Refusal::kUnknownRequest);
    EXPECT_EQ(ev[0].detail, raw);
  }
  Rig rig;
  rig.reach(State::kDamping);
  EXPECT_EQ(rig.sm.request_raw(2, 6), Refusal::kNone);  // a known number is a Request
  EXPECT_EQ(rig.sm.state(), State::kStandUp);
}

void expect_damping_output(const SafetyMachine& sm, const SafetyOutput& o) {
  EXPECT_FALSE(o.run_controller);
  for (std::uint32_t i = 0; i < kJoints; ++i) {
    EXPECT_EQ(o.joints[i].mode, DriveMode::kDamping) << i;
    EXPECT_EQ(o.joints[i].kd, sm.config().damping_kd[i]) << i;
    EXPECT_EQ(o.joints[i].kp, 0.0);
    EXPECT_EQ(o.joints[i].torque, 0.0);
  }
}

TEST(SafetyMachine, EveryFaultFromEveryStateButIdleGoesToDampingAtOnce) {
  for (const State from : kStates) {
    for (const Fault f : kFaults) {
      for (const bool via_begin_tick : {true, false}) {
        SCOPED_TRACE(std::string(state_name(from)) + " + " + fault_name(f) +
                     (via_begin_tick ? " (begin_tick)" : " (fault())"));
        Rig rig;
        rig.reach(from);
        if (via_begin_tick) {
          rig.sm.begin_tick(++rig.tick, rig.q, mask(f), 7, 42);
        } else {
          rig.step();
          rig.sm.fault(f, 7, 42);
        }
        // ESTOP is latched (and damps already); IDLE keeps the drives off (issue 14: a
        // fault never switches them on); everything else is DAMPING now.
        const State want = (from == State::kEstop || from == State::kIdle) ? from : State::kDamping;
        EXPECT_EQ(rig.sm.state(), want);
        const SafetyOutput& o = rig.sm.output();
        EXPECT_EQ(o.state, want);
        if (want == State::kIdle) {
          for (std::uint32_t i = 0; i < kJoints; ++i) EXPECT_EQ(o.joints[i].mode, DriveMode::kOff) << i;
        } else {
          expect_damping_output(rig.sm, o);
        }
        const auto ev = drain(*rig.events);
        ASSERT_EQ(ev.size(), 1u);
        EXPECT_EQ(ev[0].from, from);
        EXPECT_EQ(ev[0].to, want);
        EXPECT_EQ(ev[0].joint, 7);
        EXPECT_EQ(ev[0].detail, 42);
        EXPECT_EQ(ev[0].severity, Severity::kError);
        EXPECT_EQ(static_cast<int>(ev[0].code) - 200, [&] {
          int b = 0;
          while ((mask(f) >> b) != 1U) ++b;
          return b;
        }());
      }
    }
  }
}

// Each fault's onset carries its own joint and detail: an overrun that starts while a
// drive is stale does not borrow the drive's joint and age (issue 14).
TEST(SafetyMachine, EachFaultOnsetCarriesItsOwnDetail) {
  Rig rig;
  rig.reach(State::kControl);
  std::array<FaultInfo, kFaultCount> d{};
  d[0] = {5, 3};      // kDriveStale: joint 5, 3 ticks
  d[1] = {-1, 10};    // kOverruns: 10 in a row
  rig.sm.begin_tick(++rig.tick, rig.q, mask(Fault::kDriveStale), d);
  rig.sm.begin_tick(++rig.tick, rig.q, mask(Fault::kDriveStale) | mask(Fault::kOverruns), d);
  const auto ev = drain(*rig.events);
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_EQ(ev[0].code, EventCode::kFaultDriveStale);
  EXPECT_EQ(ev[0].joint, 5);
  EXPECT_EQ(ev[0].detail, 3);
  EXPECT_EQ(ev[1].code, EventCode::kFaultOverruns);
  EXPECT_EQ(ev[1].joint, -1);
  EXPECT_EQ(ev[1].detail, 10);
  EXPECT_NE(describe(ev[1]).find("10 consecutive tick overruns"), std::string::npos) << describe(ev[1]);
}

TEST(SafetyMachine, StandUpRefusedWhileThePluginIsUnusable) {
  Rig rig;
  rig.reach(State::kDamping);
  rig.sm.set_controller_usable(false);
  EXPECT_EQ(rig.sm.request(Request::kStandUp), Refusal::kPluginUnusable);
  rig.sm.set_controller_usable(true);
  EXPECT_EQ(rig.sm.request(Request::kStandUp), Refusal::kNone);
}

TEST(SafetyMachine, FaultLevelsActOnOnsetOnly) {
  Rig rig;
  rig.reach(State::kControl);
  const FaultMask stale = mask(Fault::kDriveStale);
  rig.step(stale);
  EXPECT_EQ(rig.sm.state(), State::kDamping);
  EXPECT_EQ(drain(*rig.events).size(), 1u);
  for (int k = 0; k < 50; ++k) rig.step(stale);  // persisting: no flood of events
  EXPECT_EQ(drain(*rig.events).size(), 0u);
  EXPECT_EQ(rig.sm.state(), State::kDamping);  // and DAMPING does not leave by itself
  // While the fault is present: no stand-up, but the drives can be switched off.
  EXPECT_EQ(rig.sm.request(Request::kStandUp), Refusal::kFaultActive);
  EXPECT_EQ(rig.sm.request(Request::kIdle), Refusal::kNone);
  rig.step(stale);
  EXPECT_EQ(rig.sm.state(), State::kIdle);
  EXPECT_EQ(rig.sm.request(Request::kDamping), Refusal::kNone);
  // A second fault bit rising is a new onset.
  rig.step(stale | mask(Fault::kDriveFault));
  auto ev = drain(*rig.events);
  ASSERT_EQ(ev.size(), 4u);  // STAND_UP refused, IDLE, DAMPING, the new fault
  EXPECT_EQ(ev[0].refusal, Refusal::kFaultActive);
  EXPECT_EQ(ev[1].to, State::kIdle);
  EXPECT_EQ(ev[2].to, State::kDamping);
  EXPECT_EQ(ev[3].code, EventCode::kFaultDriveFault);
  // Cleared: stand-up allowed again.
  rig.step(0);
  EXPECT_EQ(rig.sm.request(Request::kStandUp), Refusal::kNone);
  // And a fault that clears and comes back is a new onset.
  rig.step(stale);
  EXPECT_EQ(rig.sm.state(), State::kDamping);
}

TEST(SafetyMachine, DampingLeavesOnlyOnAnExplicitRequest) {
  Rig rig;
  rig.reach(State::kDamping);
  for (int k = 0; k < 10'000; ++k) rig.step();
  EXPECT_EQ(rig.sm.state(), State::kDamping);
  EXPECT_TRUE(drain(*rig.events).empty());
}

TEST(SafetyMachine, EstopIsLatchedUntilClearedAndClearsIntoDamping) {
  Rig rig;
  rig.reach(State::kControl);
  ASSERT_EQ(rig.sm.request(Request::kEstop), Refusal::kNone);
  for (int k = 0; k < 100; ++k) rig.step(k % 2 ? kAllFaults : 0);  // faults come and go
  for (const Request r : kRequests) {
    if (r == Request::kClearEstop) continue;
    EXPECT_NE(rig.sm.request(r), Refusal::kNone) << request_name(r);
  }
  EXPECT_EQ(rig.sm.state(), State::kEstop);
  expect_damping_output(rig.sm, rig.sm.output());
  EXPECT_EQ(rig.sm.request(Request::kClearEstop), Refusal::kNone);
  EXPECT_EQ(rig.sm.state(), State::kDamping);  // never straight back into CONTROL
}

TEST(SafetyMachine, NotArmedStaysInIdleAndSaysWhy) {
  Rig rig;
  rig.sm.set_armed(false);
  rig.step();
  for (const Request r : kRequests) {
    if (r == Request::kIdle) continue;
    const Refusal why = rig.sm.request(r, 7);
    EXPECT_TRUE(why == Refusal::kNotArmed || why == Refusal::kWrongState || why == Refusal::kNotInEstop)
        << request_name(r) << ": " << refusal_name(why);
  }
  EXPECT_EQ(rig.sm.request(Request::kDamping, 8), Refusal::kNotArmed);
  EXPECT_EQ(rig.sm.state(), State::kIdle);
  const auto ev = drain(*rig.events);
  ASSERT_FALSE(ev.empty());
  EXPECT_EQ(ev.back().refusal, Refusal::kNotArmed);
  EXPECT_EQ(ev.back().request_id, 8);
  EXPECT_NE(describe(ev.back()).find("not armed"), std::string::npos) << describe(ev.back());
  rig.sm.set_armed(true);
  EXPECT_EQ(rig.sm.request(Request::kDamping), Refusal::kNone);
  EXPECT_EQ(rig.sm.state(), State::kDamping);
}

TEST(SafetyMachine, IdleSendsDrivesOff) {
  Rig rig;
  rig.step();
  const SafetyOutput& o = rig.sm.output();
  EXPECT_EQ(o.state, State::kIdle);
  EXPECT_FALSE(o.run_controller);
  EXPECT_EQ(o.joint_count, kJoints);
  for (std::uint32_t i = 0; i < kJoints; ++i) {
    EXPECT_EQ(o.joints[i].mode, DriveMode::kOff);
    EXPECT_EQ(o.joints[i].kd, 0.0);
    EXPECT_EQ(o.joints[i].kp, 0.0);
  }
}

TEST(SafetyMachine, StandUpInterpolatesFromTheMeasuredPostureAndHandsOverToControl) {
  Rig rig;
  rig.q = kLying;
  rig.q[4] += 0.05;  // the measured posture, not a nominal one, is the start
  rig.reach(State::kDamping);
  ASSERT_EQ(rig.sm.request(Request::kStandUp), Refusal::kNone);
  const std::uint64_t n = rig.sm.config().stand_up_ticks;
  const double period = rig.sm.config().period;
  std::vector<SafetyOutput> outs;
  outs.push_back(rig.sm.output());  // the entry tick: progress 0
  for (std::uint64_t k = 1; k <= n; ++k) {
    rig.step();
    ASSERT_EQ(rig.sm.state(), State::kStandUp) << k;
    outs.push_back(rig.sm.output());
  }
  for (std::uint32_t i = 0; i < kJoints; ++i) {
    EXPECT_DOUBLE_EQ(outs.front().joints[i].position, rig.q[i]) << i;  // no jump at entry
    EXPECT_DOUBLE_EQ(outs.front().joints[i].velocity, 0.0);
    EXPECT_NEAR(outs.back().joints[i].position, kStand[i], 1e-12) << i;
    EXPECT_DOUBLE_EQ(outs.back().joints[i].velocity, 0.0);
    for (std::size_t k = 0; k < outs.size(); ++k) {
      const JointSetpoint& j = outs[k].joints[i];
      EXPECT_EQ(j.mode, DriveMode::kJointImpedance);
      EXPECT_EQ(j.kp, rig.sm.config().stand_kp[i]);
      EXPECT_EQ(j.kd, rig.sm.config().stand_kd[i]);
      EXPECT_EQ(j.torque, 0.0);
      if (k > 0) {
        // Monotonic from start to target, and the velocity matches the positions:
        // trapezoidal rule over one tick.
        const double dp = j.position - outs[k - 1].joints[i].position;
        const double dir = kStand[i] - rig.q[i];
        EXPECT_GE(dp * dir, -1e-15);
        const double avg_v = 0.5 * (j.velocity + outs[k - 1].joints[i].velocity);
        EXPECT_NEAR(dp / period, avg_v, 0.05 * std::fabs(dir) / (n * period) + 1e-9);
      }
    }
  }
  EXPECT_DOUBLE_EQ(outs.back().progress, 1.0);
  drain(*rig.events);
  rig.step();
  EXPECT_EQ(rig.sm.state(), State::kControl);
  const auto ev = drain(*rig.events);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].code, EventCode::kStandUpComplete);
  const SafetyOutput& o = rig.sm.output();
  EXPECT_TRUE(o.run_controller);
  EXPECT_TRUE(o.activate_controller);  // first CONTROL tick only
  rig.step();
  EXPECT_TRUE(rig.sm.output().run_controller);
  EXPECT_FALSE(rig.sm.output().activate_controller);
  for (std::uint32_t i = 0; i < kJoints; ++i) {
    EXPECT_DOUBLE_EQ(rig.sm.lying_posture()[i], rig.q[i]);
  }
}

TEST(SafetyMachine, StandUpIsRefusedWithoutAFiniteMeasuredPosture) {
  Rig rig;
  rig.reach(State::kDamping);
  rig.q[3] = std::nan("");
  rig.step();
  EXPECT_EQ(rig.sm.request(Request::kStandUp), Refusal::kInvalidPosture);
  // Too few positions count as unknown, too.
  rig.q[3] = 0.0;
  rig.sm.begin_tick(++rig.tick, std::span<const double>(rig.q.data(), 5), 0);
  EXPECT_EQ(rig.sm.request(Request::kStandUp), Refusal::kInvalidPosture);
}

TEST(SafetyMachine, SitDownInterpolatesBackToTheLatchedLyingPostureThenDamps) {
  Rig rig;
  rig.reach(State::kSitDown);  // stood up from kLying, sat down from kStand
  const std::uint64_t n = rig.sm.config().sit_down_ticks;
  EXPECT_DOUBLE_EQ(rig.sm.output().joints[1].position, kStand[1]);
  for (std::uint64_t k = 1; k <= n; ++k) {
    rig.step();
    ASSERT_EQ(rig.sm.state(), State::kSitDown);
  }
  for (std::uint32_t i = 0; i < kJoints; ++i) {
    EXPECT_NEAR(rig.sm.output().joints[i].position, kLying[i], 1e-12);
  }
  rig.step();
  EXPECT_EQ(rig.sm.state(), State::kDamping);
  const auto ev = drain(*rig.events);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].code, EventCode::kSitDownComplete);
}

TEST(SafetyMachine, SkippedTicksAdvanceTheInterpolationByTime) {
  Rig rig;
  rig.reach(State::kDamping);
  ASSERT_EQ(rig.sm.request(Request::kStandUp), Refusal::kNone);
  rig.tick += 5;  // five periods missed
  rig.step();
  EXPECT_DOUBLE_EQ(rig.sm.output().progress, 6.0 / 10.0);
  rig.tick += 50;
  rig.step();
  EXPECT_EQ(rig.sm.state(), State::kControl);
}

TEST(SafetyMachine, AFullEventRingDropsAndCountsAndSequenceShowsTheGap) {
  auto ring = std::make_unique<EventRing>();
  SafetyMachine sm(test::safety_config(), ring.get());
  std::array<double, kJoints> q = kLying;
  sm.begin_tick(1, q, 0);
  const std::size_t n = EventRing::capacity() + 10;
  for (std::size_t k = 0; k < n; ++k) sm.request(Request::kControl);  // refused: one event each
  EXPECT_EQ(sm.events_recorded(), n);
  EXPECT_EQ(sm.events_dropped(), 10u);
  EXPECT_EQ(ring->dropped(), 10u);
  EventRecord e;
  std::uint64_t expect_seq = 0;
  while (ring->try_pop(e)) EXPECT_EQ(e.sequence, expect_seq++);
  sm.request(Request::kControl);
  ASSERT_TRUE(ring->try_pop(e));
  EXPECT_EQ(e.sequence, n);  // the 10 dropped show as a gap
}

TEST(SafetyMachine, EventsDescribeThemselves) {
  Rig rig;
  rig.reach(State::kControl);
  rig.sm.fault(Fault::kValidationFailed, 4, 5 * 256 + 4);
  EventRecord e;
  ASSERT_TRUE(rig.events->try_pop(e));
  EXPECT_EQ(describe(e),
            "fault: output validation failed (joint 4, detail 1284): CONTROL -> DAMPING");
  EXPECT_STREQ(event_source(e), "daemon/safety");
  rig.sm.request(Request::kControl, 9);
  ASSERT_TRUE(rig.events->try_pop(e));
  EXPECT_EQ(describe(e),
            "request CONTROL (id 9) refused in DAMPING: not allowed from the current state");
  EXPECT_STREQ(event_source(e), "daemon/mode");
}

TEST(SafetyMachine, RejectsBadConfigurations) {
  EventRing* none = nullptr;
  auto bad = [&](auto edit) {
    SafetyConfig c = test::safety_config();
    edit(c);
    EXPECT_THROW((SafetyMachine{c, none}), std::invalid_argument);
  };
  bad([](SafetyConfig& c) { c.joint_count = 0; });
  bad([](SafetyConfig& c) { c.joint_count = kMaxJoints + 1; });
  bad([](SafetyConfig& c) { c.stand_up_ticks = 0; });
  bad([](SafetyConfig& c) { c.sit_down_ticks = 0; });
  bad([](SafetyConfig& c) { c.period = 0.0; });
  bad([](SafetyConfig& c) { c.stand_posture[2] = INFINITY; });
  bad([](SafetyConfig& c) { c.stand_kp[1] = -1.0; });
  bad([](SafetyConfig& c) { c.damping_kd[11] = NAN; });
  EXPECT_NO_THROW((SafetyMachine{test::safety_config(), none}));
}

}  // namespace
}  // namespace legd::daemon
