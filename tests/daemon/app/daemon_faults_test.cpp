// Faults of issue 14 through the daemon's whole tick, with the simulated robot on
// in-memory buses (sim_harness.hpp) and the hold_fault plugin. In-memory, each for a
// reason: vcan has no CAN controller, so bus-off and error-passive are error frames
// injected at the host's end (the vcan test injects them through the kernel:
// tests/daemon/vcan/bus_faults_test.sh); ENOBUFS is InMemoryCanBus::set_send_error; a
// receive overflow is a burst larger than the in-memory queue; the IMU and joint limits
// need the simulated robot only.
#include <linux/can/error.h>

#include <gtest/gtest.h>

#include <cerrno>
#include <cmath>
#include <vector>

#include "sim_harness.hpp"
#include "sim_test_util.hpp"

namespace legd {
namespace {

using daemon::EventCode;
using daemon::Request;
using daemon::State;

std::vector<daemon::EventRecord> take(testing::DaemonSim& d, std::vector<daemon::EventRecord>& all) {
  auto ev = d.drain();
  all.insert(all.end(), ev.begin(), ev.end());
  return ev;
}

const daemon::EventRecord* find(const std::vector<daemon::EventRecord>& ev, EventCode code) {
  for (const auto& e : ev)
    if (e.code == code) return &e;
  return nullptr;
}

drivers::CanFrame error_frame(std::uint32_t cls, std::uint8_t controller = 0) {
  drivers::CanFrame f;
  f.error = true;
  f.id = cls;
  f.len = 8;
  f.data[1] = controller;
  return f;
}

bool all_damping(const daemon::TelemetryRecord& r) {
  for (std::size_t j = 0; j < r.num_joints; ++j)
    if (r.cmd_mode[j] != static_cast<std::uint8_t>(drivers::protocol::Mode::kDamping)) return false;
  return true;
}

class DaemonFaults : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_TRUE(d.stand_up()); for (int k = 0; k < 40; ++k) d.tick(); (void)d.drain(); }
  testing::DaemonSim d{testing::sim_config(), testing::hold_fault_plugin(), ""};
  std::vector<daemon::EventRecord> all;
};

// Bus-off on can2: DAMPING in the same tick, the bus named; the counters and the state
// in telemetry; a restart (CAN_ERR_RESTARTED) clears the level and says so; DAMPING stays
// until asked, and then STAND_UP is allowed again.
TEST_F(DaemonFaults, BusOffDampsNamingTheBusAndRecovers) {
  d.buses().host[2].inject_error_frame(error_frame(CAN_ERR_BUSOFF));
  d.tick();
  auto ev = take(d, all);
  const auto* e = find(ev, EventCode::kFaultBusOff);
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->detail, 2);
  EXPECT_NE(daemon::describe(*e).find("CAN bus-off (bus 2)"), std::string::npos) << daemon::describe(*e);
  const auto& r = d.core().last_record();
  EXPECT_EQ(r.state, State::kDamping);
  EXPECT_TRUE(all_damping(r));
  EXPECT_EQ(r.num_buses, 4u);
  EXPECT_EQ(r.buses[2].controller_state, 3);
  EXPECT_EQ(r.buses[2].bus_off, 1u);
  EXPECT_EQ(r.buses[2].rx_error_frames, 1u);
  EXPECT_NE(r.fault_levels & daemon::mask(daemon::Fault::kBusOff), 0u);
  // Still bus-off: STAND_UP refused.
  ASSERT_TRUE(d.request(Request::kStandUp));
  d.tick();
  ev = take(d, all);
  ASSERT_NE(find(ev, EventCode::kRequestRefused), nullptr);
  EXPECT_EQ(find(ev, EventCode::kRequestRefused)->refusal, daemon::Refusal::kFaultActive);
  d.buses().host[2].inject_error_frame(error_frame(CAN_ERR_RESTARTED));
  d.tick();
  ev = take(d, all);
  ASSERT_NE(find(ev, EventCode::kBusRecovered), nullptr);
  EXPECT_EQ(d.core().last_record().buses[2].controller_state, 0);
  EXPECT_EQ(d.core().safety().state(), State::kDamping);
  ASSERT_TRUE(d.request(Request::kStandUp));
  d.tick();
  EXPECT_EQ(d.core().safety().state(), State::kStandUp);
}

// Error-passive: a warning at once, a fault only when it lasts (40 ticks); back to
// error-active clears it.
TEST_F(DaemonFaults, SustainedErrorPassiveDamps) {
  d.buses().host[1].inject_error_frame(error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_PASSIVE));
  d.tick();
  auto ev = take(d, all);
  const auto* w = find(ev, EventCode::kBusWarning);
  ASSERT_NE(w, nullptr);
  EXPECT_EQ(w->joint, 1);
  EXPECT_EQ(w->aux, daemon::kBusWarnErrorPassive);
  EXPECT_EQ(d.core().safety().state(), State::kControl) << "one error-passive report is not yet a fault";
  int ticks = 1;
  while (d.core().safety().state() == State::kControl && ticks < 100) {
    d.tick();
    ++ticks;
  }
  ev = take(d, all);
  ASSERT_NE(find(ev, EventCode::kFaultBusErrorPassive), nullptr);
  EXPECT_EQ(find(ev, EventCode::kFaultBusErrorPassive)->detail, 1);
  EXPECT_EQ(ticks, 41);  // 40 ticks of error-passive, the fault in the 41st
  EXPECT_TRUE(all_damping(d.core().last_record()));
  d.buses().host[1].inject_error_frame(error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_ACTIVE));
  d.tick();
  ASSERT_NE(find(take(d, all), EventCode::kBusRecovered), nullptr);
}

// ENOBUFS: the commands not taken are counted as not sent; 3 ticks in a row are a fault.
TEST_F(DaemonFaults, TransmitQueueFullIsCountedAndThreeInARowDamp) {
  d.buses().host[3].set_send_error(ENOBUFS);
  for (int k = 1; k <= 3; ++k) {
    d.tick();
    const auto& r = d.core().last_record();
    EXPECT_FALSE(r.commands_sent) << "tick " << k << ": 3 command frames were not sent";
    EXPECT_EQ(r.command_frames_not_sent, 3u * static_cast<unsigned>(k));
    // sampled at the start of the tick's second half: k SYNCs and k - 1 command sets
    EXPECT_EQ(r.buses[3].tx_no_buffer, static_cast<unsigned>(2 * k - 1));
    EXPECT_EQ(r.state, k < 3 ? State::kControl : State::kDamping) << "tick " << k;
  }
  auto ev = take(d, all);
  ASSERT_NE(find(ev, EventCode::kFaultBusTxFull), nullptr);
  EXPECT_EQ(find(ev, EventCode::kFaultBusTxFull)->detail, 3);
  ASSERT_NE(find(ev, EventCode::kBusWarning), nullptr);
  EXPECT_EQ(find(ev, EventCode::kBusWarning)->aux, daemon::kBusWarnTxDropped);
  d.buses().host[3].set_send_error(0);
  d.tick();  // its sample still sees the last failed command set
  EXPECT_TRUE(d.core().last_record().commands_sent);
  d.tick();
  ASSERT_NE(find(take(d, all), EventCode::kBusRecovered), nullptr);
}

// A burst beyond the host's receive queue: counted, reported (no fault by itself: the
// lost replies are the stale-drive fault's business).
TEST_F(DaemonFaults, ReceiveOverflowReachesTelemetryAndIsReported) {
  std::vector<drivers::CanFrame> burst(300, drivers::make_fd_frame(0x7F0, {}));
  ASSERT_EQ(d.buses().devices[0].send(burst), 300u);  // the ring holds 256
  d.tick();
  const auto& r = d.core().last_record();
  EXPECT_GE(r.buses[0].rx_overflow, 44u);
  auto ev = take(d, all);
  const auto* w = find(ev, EventCode::kBusWarning);
  ASSERT_NE(w, nullptr);
  EXPECT_EQ(w->aux, daemon::kBusWarnRxOverflow);
  EXPECT_GE(w->detail, 44);
  EXPECT_NE(daemon::describe(*w).find("receive queue overflow"), std::string::npos);
}

// Re-arm (docs/can-protocol.md): the drives' watchdogs trip while the host is away (here:
// 12 periods without a command); when the host comes back in CONTROL its commands are not
// obeyed, the daemon sees "not armed" and damps; only an explicit STAND_UP re-arms.
TEST_F(DaemonFaults, ADriveWatchdogTripNeedsAnExplicitReArm) {
  d.sim().set_lock_step(false);
  for (int k = 0; k < 12; ++k) d.sim().advance();
  d.sim().set_lock_step(true);
  ASSERT_FALSE(d.sim().watchdog(0).armed());
  ASSERT_EQ(d.core().safety().state(), State::kControl);
  d.tick();
  auto ev = take(d, all);
  const auto* e = find(ev, EventCode::kFaultDriveFault);
  ASSERT_NE(e, nullptr) << "the daemon went on as if the drives obeyed";
  EXPECT_NE(daemon::describe(*e).find("watchdog tripped, not armed"), std::string::npos) << daemon::describe(*e);
  EXPECT_EQ(d.core().safety().state(), State::kDamping);
  // The impedance commands of that tick were refused by the drives, never obeyed.
  for (std::size_t j = 0; j < 12; ++j) {
    EXPECT_NE(d.sim().watchdog(j).command().mode, drivers::protocol::Mode::kJointImpedance) << j;
    EXPECT_FALSE(d.sim().watchdog(j).armed()) << j;
  }
  EXPECT_GT(d.sim().counters().drives.not_armed, 0u);
  for (int k = 0; k < 20; ++k) d.tick();
  for (std::size_t j = 0; j < 12; ++j) EXPECT_FALSE(d.sim().watchdog(j).armed()) << "DAMPING does not re-arm";
  // The operator's STAND_UP re-arms them.
  ASSERT_TRUE(d.request(Request::kStandUp));
  for (int k = 0; k < 10; ++k) d.tick();
  EXPECT_EQ(d.core().safety().state(), State::kStandUp);
  for (std::size_t j = 0; j < 12; ++j) {
    EXPECT_TRUE(d.sim().watchdog(j).armed()) << j;
    EXPECT_EQ(d.sim().watchdog(j).command().mode, drivers::protocol::Mode::kJointImpedance) << j;
  }
  EXPECT_EQ(find(take(d, all), EventCode::kFaultDriveFault), nullptr);
}

// A silent IMU is a fault (it was not: the plugin kept getting imu.valid = 1).
TEST_F(DaemonFaults, SilentImuDamps) {
  sim_can::NodeFaults silent;
  silent.silent_from_tick = d.sim().tick() + 1;
  d.sim().set_imu_faults(silent);
  int ticks = 0;
  while (d.core().safety().state() == State::kControl && ticks < 20) {
    d.tick();
    ++ticks;
  }
  EXPECT_EQ(ticks, 3) << "DAMPING the third tick without an IMU reply, as for a drive";
  EXPECT_EQ(d.core().plugin_input().imu.valid, 0);
  auto ev = take(d, all);
  ASSERT_NE(find(ev, EventCode::kFaultImuStale), nullptr);
  EXPECT_NE(daemon::describe(*find(ev, EventCode::kFaultImuStale)).find("last IMU reply 3 ticks ago"),
            std::string::npos);
}

// Measured velocities above drives.limits.velocity stop the robot (documented so, and
// unused until now): with a 0.5 rad/s limit, STAND_UP's own motion trips it.
TEST(DaemonLimits, VelocityAboveTheLimitDamps) {
  config::Config c = testing::sim_config();
  for (auto& l : c.drives.limits) l.velocity = 0.5;
  testing::DaemonSim d(c, testing::hold_fault_plugin(), "");
  for (int k = 0; k < 40; ++k) d.tick();
  ASSERT_TRUE(d.request(Request::kDamping));
  d.tick();
  ASSERT_TRUE(d.request(Request::kStandUp));
  d.tick();
  std::vector<daemon::EventRecord> early;
  for (const auto& x : take(d, early)) std::printf("  before: %s\n", daemon::describe(x).c_str());
  ASSERT_EQ(d.core().safety().state(), State::kStandUp);
  int ticks = 0;
  while (d.core().safety().state() == State::kStandUp && ticks < 2000) {
    d.tick();
    ++ticks;
  }
  std::vector<daemon::EventRecord> all;
  const auto ev = take(d, all);
  const auto* e = find(ev, EventCode::kFaultVelocityLimit);
  ASSERT_NE(e, nullptr) << "STAND_UP ended in " << daemon::state_name(d.core().safety().state());
  EXPECT_EQ(e->from, State::kStandUp);
  EXPECT_GT(std::abs(e->detail), 500);  // mrad/s
  EXPECT_EQ(d.core().safety().state(), State::kDamping);
}

// A measured position outside drives.limits.position: a fault, the joint and position
// named; in IDLE it keeps the drives off; STAND_UP is refused while it lasts.
TEST(DaemonLimits, PositionOutsideTheLimitIsAFaultAndBlocksStandUp) {
  config::Config c = testing::sim_config();
  testing::DaemonSim probe(c, testing::hold_fault_plugin(), "");
  const double lying_kfe = probe.robot().truth().q[2];
  c.drives.limits[2].position_upper = lying_kfe - 0.2;
  c.drives.limits[2].position_lower = lying_kfe - 1.0;
  testing::DaemonSim d(c, testing::hold_fault_plugin(), "");
  d.tick();
  std::vector<daemon::EventRecord> all;
  auto ev = take(d, all);
  const auto* e = find(ev, EventCode::kFaultPositionLimit);
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->joint, 2);
  EXPECT_NEAR(e->detail * 1e-3, lying_kfe, 2e-3);
  EXPECT_EQ(e->to, State::kIdle);
  for (std::size_t j = 0; j < 12; ++j)
    EXPECT_EQ(d.core().last_record().cmd_mode[j], static_cast<std::uint8_t>(drivers::protocol::Mode::kOff));
  ASSERT_TRUE(d.request(Request::kDamping));
  d.tick();
  ASSERT_TRUE(d.request(Request::kStandUp));
  d.tick();
  ev = take(d, all);
  ASSERT_NE(find(ev, EventCode::kRequestRefused), nullptr);
  EXPECT_EQ(find(ev, EventCode::kRequestRefused)->refusal, daemon::Refusal::kFaultActive);
}

// Not armed, a fault in IDLE: the drives stay off (it used to send damping).
TEST(DaemonLimits, AFaultInIdleNotArmedKeepsTheDrivesOff) {
  testing::DaemonSim d(testing::sim_config(), testing::hold_fault_plugin(), "");
  d.core().set_armed(false);
  for (int k = 0; k < 5; ++k) d.tick();
  sim_can::NodeFaults silent;
  silent.silent_from_tick = d.sim().tick() + 1;
  d.sim().set_drive_faults(4, silent);
  for (int k = 0; k < 10; ++k) d.tick();
  std::vector<daemon::EventRecord> all;
  ASSERT_NE(find(take(d, all), EventCode::kFaultDriveStale), nullptr);
  EXPECT_EQ(d.core().safety().state(), State::kIdle);
  for (std::size_t j = 0; j < 12; ++j)
    EXPECT_EQ(d.core().last_record().cmd_mode[j], static_cast<std::uint8_t>(drivers::protocol::Mode::kOff));
}

// Issue 11 item 2: the controller's declared envelope (hold_fault declares 0.25 forward,
// 0.15 backward, 0.15 sideways, 0.6 rad/s). A command outside it is scaled into it (the
// normalised-L2 rule of the plugin API) and that is reported once, not per command.
TEST_F(DaemonFaults, ACommandOutsideTheEnvelopeIsClampedAndReported) {
  const auto& e = d.core().envelope();
  ASSERT_TRUE(e.valid());
  EXPECT_DOUBLE_EQ(e.vx_forward, 0.25);
  EXPECT_DOUBLE_EQ(e.vx_backward, 0.15);
  const auto command = [&] { return d.core().plugin_input().command; };
  // 1 s of 0.5 m/s forward at 20 Hz: 0.25 reaches the plugin, one event.
  for (int k = 0; k < 400; ++k) {
    if (k % 20 == 0) {
      ASSERT_TRUE(d.request(Request::kControl, 0.5, 0.0, 0.0, 500));
    }
    d.tick();
    ASSERT_NEAR(command().v_x, 0.25, 1e-12) << k;
  }
  auto ev = take(d, all);
  int clamps = 0;
  for (const auto& x : ev) clamps += x.code == EventCode::kCommandClamped ? 1 : 0;
  EXPECT_EQ(clamps, 1) << "reported on its onset only";
  const auto* c = find(ev, EventCode::kCommandClamped);
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->detail, 2000);
  EXPECT_NE(daemon::describe(*c).find("scaled by 0.50"), std::string::npos) << daemon::describe(*c);
  // Inside: unchanged, nothing reported.
  ASSERT_TRUE(d.request(Request::kControl, 0.1, 0.05, 0.2, 501));
  d.tick();
  EXPECT_DOUBLE_EQ(command().v_x, 0.1);
  EXPECT_DOUBLE_EQ(command().v_y, 0.05);
  EXPECT_EQ(find(take(d, all), EventCode::kCommandClamped), nullptr);
  // Backward and combined: the direction is kept.
  ASSERT_TRUE(d.request(Request::kControl, -0.3, 0.0, 0.0, 502));
  d.tick();
  EXPECT_NEAR(command().v_x, -0.15, 1e-12);
  ASSERT_NE(find(take(d, all), EventCode::kCommandClamped), nullptr) << "a new onset";
  ASSERT_TRUE(d.request(Request::kControl, 0.25, 0.15, 0.0, 503));
  d.tick();
  EXPECT_NEAR(command().v_x, 0.25 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(command().v_y, 0.15 / std::sqrt(2.0), 1e-12);
}

// The new per-tick code allocates nothing either: bus faults and their recovery, warnings,
// commands not sent, the envelope clamp and its report, parameter sets, every plugin
// call through the worker (its allocations are counted too: sim_harness.hpp).
TEST_F(DaemonFaults, TheNewPerTickPathsAllocateNothing) {
  std::size_t allocations = 0;
  for (int k = 0; k < 600; ++k) {
    if (k % 20 == 0) {
      ASSERT_TRUE(d.request(Request::kControl, 0.5, 0.1, 0.0, 900 + k));
    }
    if (k == 100) d.buses().host[1].inject_error_frame(error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_WARNING));
    if (k == 150) {
      ASSERT_TRUE(d.set_param("controller/fault", 0.0));
    }
    if (k == 200) d.buses().host[2].set_send_error(ENOBUFS);
    if (k == 202) d.buses().host[2].set_send_error(0);
    if (k == 300) d.buses().host[2].inject_error_frame(error_frame(CAN_ERR_BUSOFF));
    if (k == 320) d.buses().host[2].inject_error_frame(error_frame(CAN_ERR_RESTARTED));
    if (k == 330) {
      ASSERT_TRUE(d.request(Request::kStandUp));
    }
    d.tick(&allocations);
    (void)d.drain();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(d.core().safety().state(), State::kStandUp) << "the scenario ends standing up again";
}

TEST(DaemonEnvelope, APluginWithoutAnEnvelopeIsNotClamped) {
  testing::DaemonSim d(testing::sim_config(), LEGD_TEST_MISBEHAVE, "");
  ASSERT_TRUE(d.stand_up());
  EXPECT_FALSE(d.core().envelope().valid());
  ASSERT_TRUE(d.request(Request::kControl, 0.5, 0.3, 1.0));
  d.tick();
  EXPECT_DOUBLE_EQ(d.core().plugin_input().command.v_x, 0.5);
  EXPECT_DOUBLE_EQ(d.core().plugin_input().command.yaw_rate, 1.0);
}

}  // namespace
}  // namespace legd
