// Plugin containment (issue 14), in-memory: the daemon's tick with the simulated robot on
// in-memory buses (sim_harness.hpp) and the test plugin `misbehave`, which on request
// throws, segfaults, hangs or overruns inside update. In every case: the tick comes back,
// the fault is named in its own event, DAMPING's commands go out in that very tick and
// in every tick after, and a plugin that crashed or hangs is never called again (STAND_UP
// refused, with the reason). What needs the real binary (SIGTERM ending a daemon whose
// plugin hangs) is tests/daemon/vcan/containment_test.sh. In-memory because the
// containment is the daemon's own and involves no kernel path but its threads.
//
// A binary of its own: the hang test leaves a thread spinning in the plugin until the
// process ends, which other tests need not share.
#include <gtest/gtest.h>

#include <unistd.h>

#include <csignal>
#include <string>
#include <vector>

#include "sim_harness.hpp"
#include "sim_test_util.hpp"

namespace legd {
namespace {

using daemon::EventCode;
using daemon::Request;
using daemon::State;

// Generous: a healthy call takes microseconds, but a worker without real-time priority on a
// loaded test machine was seen preempted for 188 ms.
constexpr std::int64_t kBudgetUs = 500'000;

std::vector<daemon::EventRecord> events_of(testing::DaemonSim& d, EventCode code,
                                           std::vector<daemon::EventRecord>& all) {
  for (const auto& e : d.drain()) all.push_back(e);
  std::vector<daemon::EventRecord> out;
  for (const auto& e : all)
    if (e.code == code) out.push_back(e);
  return out;
}

bool all_damping(const daemon::TelemetryRecord& r) {
  if (!r.commands_sent) return false;
  for (std::size_t j = 0; j < r.num_joints; ++j)
    if (r.cmd_mode[j] != static_cast<std::uint8_t>(drivers::protocol::Mode::kDamping)) return false;
  return true;
}

// Stands up with the healthy plugin, sets `mode`, and checks what the issue asks.
// `fault`: the fault's event.
void misbehave(int mode, EventCode expected, bool stays_unusable, daemon::EventRecord& fault,
               double slow_ms = 0.0) {
  testing::DaemonSim d(testing::sim_config(), LEGD_TEST_MISBEHAVE, "", true, {kBudgetUs, kBudgetUs});
  EXPECT_TRUE(d.stand_up());
  for (int k = 0; k < 40; ++k) d.tick();
  EXPECT_EQ(d.core().safety().state(), State::kControl);
  if (slow_ms > 0.0) {
    EXPECT_TRUE(d.set_param("controller/slow_ms", slow_ms));
  }
  EXPECT_TRUE(d.set_param("controller/mode", mode));
  std::vector<daemon::EventRecord> all;
  // The set is applied at this tick's boundary, the update of the same tick misbehaves:
  // its commands are already DAMPING's.
  d.tick();
  const daemon::TelemetryRecord& r = d.core().last_record();
  EXPECT_EQ(r.state, State::kDamping);
  EXPECT_TRUE(all_damping(r)) << "the tick the plugin misbehaved in sent something else";
  auto faults = events_of(d, expected, all);
  EXPECT_EQ(faults.size(), 1u) << "no event " << static_cast<int>(expected);
  // Commands keep flowing, every tick DAMPING's, for a second.
  for (int k = 0; k < 400; ++k) {
    d.tick();
    ASSERT_TRUE(all_damping(d.core().last_record())) << "tick " << k << " after the fault";
  }
  if (!stays_unusable) {  // a late call comes back in the end
    for (int k = 0; k < 500 && d.core().plugin_unusable(); ++k) usleep(10'000);
  }
  EXPECT_EQ(d.core().plugin_unusable(), stays_unusable);
  // STAND_UP: refused while the plugin is unusable (the reason in the event).
  ASSERT_TRUE(d.request(Request::kStandUp, 0, 0, 0, 77));
  d.tick();
  auto refused = events_of(d, EventCode::kRequestRefused, all);
  if (stays_unusable) {
    EXPECT_EQ(d.core().safety().state(), State::kDamping);
    ASSERT_EQ(refused.size(), 1u);
    EXPECT_EQ(refused[0].refusal, daemon::Refusal::kPluginUnusable);
    EXPECT_NE(daemon::describe(refused[0]).find("restart legd"), std::string::npos);
  } else {
    EXPECT_TRUE(refused.empty());
  }
  for (const auto& e : all) std::printf("  event: %s\n", daemon::describe(e).c_str());
  if (!faults.empty()) fault = faults[0];
}

TEST(PluginContainment, AThrowIsAPluginFault) {
  daemon::EventRecord e;
  misbehave(1, EventCode::kFaultPluginThrew, false, e);
  EXPECT_NE(daemon::describe(e).find("plugin threw"), std::string::npos) << daemon::describe(e);
}

TEST(PluginContainment, ASegfaultIsParkedAndAFault) {
  daemon::EventRecord e;
  misbehave(2, EventCode::kFaultPluginCrashed, true, e);
  EXPECT_EQ(e.detail, SIGSEGV);
  EXPECT_NE(daemon::describe(e).find("signal 11"), std::string::npos) << daemon::describe(e);
}

TEST(PluginContainment, AnUpdateOverItsBudgetIsAFault) {
  // 1.5 s against a 0.5 s budget: the tick gives up at 0.5 s; the call comes back later
  // and the plugin is usable again (the STAND_UP is accepted).
  daemon::EventRecord e;
  misbehave(4, EventCode::kFaultPluginOverrun, false, e, 1500.0);
  EXPECT_GE(e.detail, kBudgetUs);
  EXPECT_NE(daemon::describe(e).find("over its budget"), std::string::npos) << daemon::describe(e);
}

// Last: it leaves a thread spinning in the plugin for the rest of the process.
TEST(PluginContainment, ZZAHungUpdateIsAFaultAndTheTickGoesOn) {
  daemon::EventRecord e;
  misbehave(3, EventCode::kFaultPluginOverrun, true, e);
  EXPECT_GE(e.detail, kBudgetUs);
}

}  // namespace
}  // namespace legd
