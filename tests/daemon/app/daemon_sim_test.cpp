// The daemon's tick with the simulated robot on in-memory buses (sim_harness.hpp): the
// whole stack but the clock and LCM, deterministic, in one process.
//   - stand up from lying, stand, walk, sit down with impedance_qp and the estimator in
//     the loop (estimation error against the simulator's truth, printed as figures)
//   - walking sideways, backwards, turning, and through a push mid-swing (issue 11)
//   - a silent drive: DAMPING within 10 ms, the joint named in the event
//   - a plugin output with NaN / over the torque limit / a failed update: nothing of it
//     is sent, DAMPING in the same tick
//   - no heap allocation in any part of the tick
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "legd/testing/alloc_counter.hpp"
#include "legd/testing/paths.hpp"
#include "sim_harness.hpp"
#include "sim_test_util.hpp"

namespace legd {
namespace {

using daemon::EventCode;
using daemon::Request;
using daemon::State;

const config::Config& cfg() { return testing::sim_config(); }
const std::string kImpedanceQp = testing::impedance_qp_plugin();
const std::string kHoldFault = testing::hold_fault_plugin();
std::string impedance_config() { return testing::impedance_qp_config(); }
using testing::ticks_of;

bool has_event(const std::vector<daemon::EventRecord>& ev, EventCode code) {
  for (const auto& e : ev)
    if (e.code == code) return true;
  return false;
}

void stand_up(testing::DaemonSim& d) { ASSERT_TRUE(d.stand_up()); }

TEST(DaemonSim, StandsUpWalksAndSitsDownWithTheEstimatorInTheLoop) {
  testing::DaemonSim d(cfg(), kImpedanceQp, impedance_config());
  const double lying_z = d.robot().truth().p_WB.z();
  stand_up(d);
  // STAND_UP ends at its posture (not sagged under the weight, the feet slid out): the
  // crawl starts from about its nominal stance.
  double sag = 0.0;
  for (std::size_t j = 0; j < 12; ++j)
    sag = std::max(sag, std::abs(d.robot().truth().q[j] - cfg().daemon.stand_posture[j]));
  std::printf("FIGURE daemon_sim.stand_up.max_joint_error %.3f rad\n", sag);
  EXPECT_LT(sag, 0.1) << "STAND_UP's posture at CONTROL";
  // Stand 2 s.
  for (int k = 0; k < ticks_of(2.0); ++k) {
    d.tick();
    const auto ev = d.drain();
    ASSERT_TRUE(ev.empty()) << "tick " << k << ": " << daemon::describe(ev.front());
  }
  const double stand_z = d.robot().truth().p_WB.z();
  EXPECT_GT(stand_z, lying_z + 0.25) << "the torso is up";
  const Eigen::Vector3d start = d.robot().truth().p_WB;

  // Walk 12 s at 0.1 m/s, the command renewed at 20 Hz as a teleop would.
  double v_sq = 0.0, vz_sq = 0.0, p_z_sq = 0.0, max_step = 0.0;
  int n = 0;
  auto prev = d.core().last_record().cmd_tau;
  const int walk = ticks_of(12.0);
  for (int k = 0; k < walk; ++k) {
    if (k % 20 == 0) {
      ASSERT_TRUE(d.request(Request::kControl, 0.1, 0.0, 0.0, 100 + k));
    }
    d.tick();
    const auto ev = d.drain();
    ASSERT_TRUE(ev.empty()) << "tick " << k << ": " << daemon::describe(ev.front());
    ASSERT_EQ(d.core().safety().state(), State::kControl) << "tick " << k;
    const auto& est = d.core().estimator().output();
    const auto& truth = d.robot().truth();
    ASSERT_TRUE(est.valid);
    const auto& tau = d.core().last_record().cmd_tau;
    for (std::size_t j = 0; j < 12; ++j) max_step = std::max(max_step, std::abs(tau[j] - prev[j]));
    prev = tau;
    if (k > ticks_of(1.0)) {
      v_sq += (est.v_WB - truth.v_WB).squaredNorm();
      vz_sq += std::pow(est.v_WB.z() - truth.v_WB.z(), 2);
      p_z_sq += std::pow(est.p_WB.z() - truth.p_WB.z(), 2);
      ++n;
    }
  }
  const Eigen::Vector3d moved = d.robot().truth().p_WB - start;
  const double v_rms = std::sqrt(v_sq / n);
  std::printf("FIGURE daemon_sim.walk.distance %.4f m\n", moved.head<2>().norm());
  std::printf("FIGURE estimator.walk.velocity_error_rms %.4f m/s\n", v_rms);
  std::printf("FIGURE daemon_sim.walk.max_torque_step %.3f Nm\n", max_step);
  std::printf("FIGURE estimator.walk.vz_error_rms %.4f m/s\n", std::sqrt(vz_sq / n));
  std::printf("FIGURE estimator.walk.height_error_rms %.4f m\n", std::sqrt(p_z_sq / n));
  EXPECT_GT(moved.x(), 0.9) << "12 s at 0.1 m/s";
  EXPECT_LT(std::abs(moved.y()), 0.15);
  EXPECT_LT(v_rms, 0.05) << "issue 6: base velocity error RMS while walking < 0.05 m/s";
  EXPECT_NEAR(d.robot().truth().p_WB.z(), stand_z, 0.03) << "no fall";
  EXPECT_FALSE(d.robot().truth().base_contact);
  EXPECT_EQ(d.core().totals().plugin_failures, 0u);
  EXPECT_EQ(d.core().totals().validation_failures, 0u);

  // Stop (the command times out), then sit down.
  for (int k = 0; k < ticks_of(1.0); ++k) {
    d.tick();
    d.drain();
  }
  ASSERT_TRUE(d.request(Request::kSitDown));
  const int sit = d.run_until(State::kDamping, ticks_of(cfg().daemon.sit_down_duration) + 10);
  ASSERT_GT(sit, 0);
  for (int k = 0; k < ticks_of(1.0); ++k) d.tick();
  EXPECT_LT(d.robot().truth().p_WB.z(), lying_z + 0.05) << "back on its belly";
  std::printf("FIGURE daemon_sim.control_ticks %llu count\n",
              static_cast<unsigned long long>(d.core().totals().control_ticks));
}

TEST(DaemonSim, ASilentDriveDampsTheRobotWithin10ms) {
  testing::DaemonSim d(cfg(), kImpedanceQp, impedance_config());
  stand_up(d);
  for (int k = 0; k < ticks_of(0.5); ++k) d.tick();
  d.drain();
  sim_can::NodeFaults silent;
  silent.silent_from_tick = d.sim().tick() + 1;  // its next reply never comes
  d.sim().set_drive_faults(5, silent);
  int k = 0;
  std::vector<daemon::EventRecord> ev;
  for (; k < 40 && d.core().safety().state() == State::kControl; ++k) {
    d.tick();
    for (const auto& e : d.drain()) ev.push_back(e);
  }
  EXPECT_EQ(d.core().safety().state(), State::kDamping);
  EXPECT_LE(k, 4) << "ticks of 2.5 ms from the first missing reply to DAMPING";
  ASSERT_FALSE(ev.empty());
  EXPECT_EQ(ev.front().code, EventCode::kFaultDriveStale);
  EXPECT_EQ(ev.front().joint, 5);
  EXPECT_NE(daemon::describe(ev.front()).find("drive stale"), std::string::npos) << daemon::describe(ev.front());
  std::printf("FIGURE daemon_sim.silent_drive_to_damping %.1f ms\n", k * 2.5);
  // DAMPING's commands went out to every joint, the silent one included.
  const auto& r = d.core().last_record();
  for (std::uint32_t j = 0; j < r.num_joints; ++j) EXPECT_EQ(r.cmd_mode[j], 2u) << j;
  // And it stays DAMPING when the drive comes back.
  d.sim().set_drive_faults(5, {});
  for (int t = 0; t < 100; ++t) d.tick();
  EXPECT_EQ(d.core().safety().state(), State::kDamping);
}

class BrokenPlugin : public ::testing::TestWithParam<int> {};

TEST_P(BrokenPlugin, NothingOfItIsSentAndTheRobotDamps) {
  const int fault = GetParam();
  testing::DaemonSim d(cfg(), kHoldFault, "");
  stand_up(d);
  for (int k = 0; k < 100; ++k) d.tick();
  d.drain();
  const auto before = d.core().last_record();
  ASSERT_EQ(before.state, State::kControl);
  ASSERT_EQ(before.cmd_mode[0], 4u);  // the plugin's joint impedance
  ASSERT_TRUE(d.set_param("controller/fault", fault));
  d.tick();  // applied at this tick boundary: this tick's output is broken
  const auto ev = d.drain();
  const auto& r = d.core().last_record();
  EXPECT_EQ(r.state, State::kDamping);
  EXPECT_FALSE(r.controller_ran);
  for (std::uint32_t j = 0; j < r.num_joints; ++j) {
    EXPECT_EQ(r.cmd_mode[j], 2u) << "joint " << j << ": damping, not the plugin's output";
    EXPECT_TRUE(std::isfinite(r.cmd_tau[j]));
    EXPECT_LE(std::abs(r.cmd_tau[j]), 40.0);
  }
  ASSERT_EQ(d.acks().size(), 1u);
  EXPECT_TRUE(d.acks()[0].ok);
  EXPECT_EQ(d.acks()[0].value, fault);
  const EventCode expected = fault == 3 ? EventCode::kFaultPluginError : EventCode::kFaultValidation;
  EXPECT_TRUE(has_event(ev, expected));
  if (fault == 1) {
    EXPECT_EQ(ev.back().detail, 3 * 256 + 4) << daemon::describe(ev.back());  // not finite, joint 4
  }
  if (fault == 2) {
    EXPECT_EQ(ev.back().detail, 5 * 256 + 7) << daemon::describe(ev.back());  // torque limit, joint 7
  }
}

INSTANTIATE_TEST_SUITE_P(Faults, BrokenPlugin, ::testing::Values(1, 2, 3));

// Issue 4: walking, stopping mid-stride (the velocity command times out) and walking on.
// The stop times sweep one crawl cycle (period 2.8 s, from its third cycle on: steady) plus
// 5.5 s into the walk, where the old gait's resume stepped a joint torque by more than the
// 30 Nm per tick the validator allows (DAMPING at 8.75 s; so did 2.8 and 4.2 s: a stop in
// the shift before a hind leg's lift-off). The command is off for 1 s, then for 0.6 s.
// Asserted: CONTROL throughout (no event), torque steps under the validator's limit, no
// fall (base height near the stand's, no base contact), standing still at the resume (1 s
// pause), and after it the robot walks on (forward by the simulator's truth). STOP_AT=<s> in the
// environment runs only that stop.
TEST(DaemonSim, StopAndGoMidStride) {
  std::vector<double> stops;
  if (const char* e = std::getenv("STOP_AT")) {
    stops.push_back(std::atof(e));
  } else {
    for (int i = 0; i < 8; ++i) stops.push_back(2.8 + i * 0.35);
    stops.push_back(5.5);
  }
  // (stop, pause) [s]; the command is off for the pause: 1 s (stands still, then walks on)
  // and 0.6 s (walk false for 0.35 s: the walk resumes while the COM is on its way to the
  // stand, or the stop never takes effect).
  std::vector<std::pair<double, double>> runs;
  for (const double pause : {1.0, 0.6})
    for (const double stop : stops) runs.emplace_back(stop, pause);
  const double after = 2.8;  // [s] walked after the resume
  for (const auto& [stop_at, pause] : runs) {
    SCOPED_TRACE(::testing::Message() << "stop at " << stop_at << " s, pause " << pause << " s");
    testing::DaemonSim d(cfg(), kImpedanceQp, impedance_config());
    stand_up(d);
    for (int k = 0; k < ticks_of(0.5); ++k) d.tick();
    d.drain();
    const double stand_z = d.robot().truth().p_WB.z();
    double max_step = 0.0, min_z = 1e9, max_z = -1e9, x_resume = 0.0, speed_at_resume = 0.0;
    auto prev = d.core().last_record().cmd_tau;
    bool resumed = false;
    const int total = ticks_of(stop_at + pause + after);
    for (int k = 0; k < total; ++k) {
      const double t = k * 0.0025;
      const bool on = t < stop_at || t > stop_at + pause;
      if (k % 20 == 0 && on) {
        ASSERT_TRUE(d.request(Request::kControl, 0.1, 0.0, 0.0, 100 + k));
      }
      if (!resumed && t > stop_at + pause) {
        resumed = true;
        x_resume = d.robot().truth().p_WB.x();
        speed_at_resume = d.robot().truth().v_WB.head<2>().norm();
      }
      d.tick();
      const auto ev = d.drain();
      ASSERT_TRUE(ev.empty()) << "t " << t << " s: " << daemon::describe(ev.front());
      ASSERT_EQ(d.core().safety().state(), State::kControl) << "t " << t << " s";
      const auto& tau = d.core().last_record().cmd_tau;
      if (t >= stop_at)  // from the stop on (the walk's start is the other test's)
        for (std::size_t j = 0; j < 12; ++j) max_step = std::max(max_step, std::abs(tau[j] - prev[j]));
      prev = tau;
      min_z = std::min(min_z, d.robot().truth().p_WB.z());
      max_z = std::max(max_z, d.robot().truth().p_WB.z());
      ASSERT_FALSE(d.robot().truth().base_contact) << "t " << t << " s";
    }
    const double walked_on = d.robot().truth().p_WB.x() - x_resume;
    std::printf("FIGURE daemon_sim.stop_and_go.%.2f_%.1f.max_torque_step %.3f Nm\n", stop_at, pause, max_step);
    std::printf("FIGURE daemon_sim.stop_and_go.%.2f_%.1f.walked_on %.4f m\n", stop_at, pause, walked_on);
    std::printf("FIGURE daemon_sim.stop_and_go.%.2f_%.1f.speed_at_resume %.4f m/s\n", stop_at, pause,
                speed_at_resume);
    std::printf("FIGURE daemon_sim.stop_and_go.%.2f_%.1f.height_below_stand %.4f m\n", stop_at, pause,
                stand_z - min_z);
    std::printf("FIGURE daemon_sim.stop_and_go.%.2f_%.1f.height_above_stand %.4f m\n", stop_at, pause,
                max_z - stand_z);
    EXPECT_LT(max_step, 30.0) << "the validator's torque rate limit per tick";
    EXPECT_GT(min_z, stand_z - 0.04) << "no fall";
    EXPECT_LT(max_z, stand_z + 0.04);
    if (pause >= 1.0) {
      EXPECT_LT(speed_at_resume, 0.03) << "stood still before the resume";
    }
    EXPECT_GT(walked_on, 0.15) << "walks on: 2.8 s at 0.1 m/s from rest after the resume";
    EXPECT_EQ(d.core().totals().validation_failures, 0u);
    EXPECT_EQ(d.core().totals().plugin_failures, 0u);
  }
}

// Issue 11 through the daemon path (estimator in the loop, commands renewed at 20 Hz):
// sideways both ways, backwards, turning, and a push early in a swing while walking
// forward. Each walks 10 s from the stand (its first cycle squares the stance up) and
// must go the commanded way without a fall, a failed plugin update or a refused output.
TEST(DaemonSim, WalksSidewaysBackwardsTurningAndThroughAPushMidSwing) {
  struct Case {
    const char* name;
    double vx, vy, w;
    bool push;
  };
  const Case cases[] = {{"left", 0.0, 0.08, 0.0, false},  {"right", 0.0, -0.08, 0.0, false},
                        {"back", -0.1, 0.0, 0.0, false},  {"turn", 0.0, 0.0, 0.2, false},
                        {"push", 0.1, 0.0, 0.0, true}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    testing::DaemonSim d(cfg(), kImpedanceQp, impedance_config());
    stand_up(d);
    for (int k = 0; k < ticks_of(0.5); ++k) d.tick();
    d.drain();
    const double stand_z = d.robot().truth().p_WB.z();
    const Eigen::Vector3d start = d.robot().truth().p_WB;
    auto yaw_of = [&] {
      const auto& q = d.robot().truth().quat_WB;
      return std::atan2(2.0 * (q[0] * q[3] + q[1] * q[2]), 1.0 - 2.0 * (q[2] * q[2] + q[3] * q[3]));
    };
    const double yaw0 = yaw_of();
    double yaw_turned = 0.0, yaw_prev = yaw0, min_z = 1e9, pushed_at = -1.0;
    int in_contact_prev = 4;
    bool push_applied = false;
    for (int k = 0; k < ticks_of(10.0); ++k) {
      const double t = k * 0.0025;
      if (k % 20 == 0) {
        ASSERT_TRUE(d.request(Request::kControl, c.vx, c.vy, c.w, 100 + k));
      }
      // The push: 60 N backwards for 0.3 s, 0.1 s after the first lift-off from 5 s on.
      int in_contact = 0;
      for (bool f : d.robot().truth().foot_contact) in_contact += f ? 1 : 0;
      if (c.push && pushed_at < 0.0 && t > 5.0 && in_contact == 3 && in_contact_prev == 4) pushed_at = t + 0.1;
      if (c.push && !push_applied && pushed_at > 0.0 && t >= pushed_at) {
        d.robot().set_base_wrench(Eigen::Vector3d(-60.0, 0.0, 0.0), Eigen::Vector3d::Zero(), 0.3);
        push_applied = true;
      }
      in_contact_prev = in_contact;
      d.tick();
      const auto ev = d.drain();
      ASSERT_TRUE(ev.empty()) << "t " << t << " s: " << daemon::describe(ev.front());
      ASSERT_EQ(d.core().safety().state(), State::kControl) << "t " << t << " s";
      ASSERT_FALSE(d.robot().truth().base_contact) << "t " << t << " s";
      min_z = std::min(min_z, d.robot().truth().p_WB.z());
      const double y = yaw_of();
      yaw_turned += std::remainder(y - yaw_prev, 2.0 * M_PI);
      yaw_prev = y;
    }
    const Eigen::Vector3d moved = d.robot().truth().p_WB - start;
    // In the start heading's frame (the turn case turns in place).
    const Eigen::Vector2d along(std::cos(yaw0) * moved.x() + std::sin(yaw0) * moved.y(),
                                -std::sin(yaw0) * moved.x() + std::cos(yaw0) * moved.y());
    std::printf("FIGURE daemon_sim.walk_%s.moved_x %.4f m\n", c.name, along.x());
    std::printf("FIGURE daemon_sim.walk_%s.moved_y %.4f m\n", c.name, along.y());
    std::printf("FIGURE daemon_sim.walk_%s.turned %.4f rad\n", c.name, yaw_turned);
    std::printf("FIGURE daemon_sim.walk_%s.height_below_stand %.4f m\n", c.name, stand_z - min_z);
    // 10 s less the square-up cycle (~2.8 s) at the command, within 40 %.
    const double walked = 7.0;
    if (c.vx != 0.0) {
      EXPECT_GT(along.x() / c.vx, 0.6 * walked);
    }
    if (c.vy != 0.0) {
      EXPECT_GT(along.y() / c.vy, 0.6 * walked);
    }
    if (c.w != 0.0) {
      EXPECT_GT(yaw_turned / c.w, 0.6 * walked);
    }
    if (c.vx == 0.0) {
      EXPECT_LT(std::abs(along.x()), 0.15);
    }
    if (c.vy == 0.0) {
      EXPECT_LT(std::abs(along.y()), 0.15);
    }
    if (c.push) {
      EXPECT_TRUE(push_applied);
    }
    EXPECT_GT(min_z, stand_z - 0.06) << "no fall";
    EXPECT_EQ(d.core().totals().validation_failures, 0u);
    EXPECT_EQ(d.core().totals().plugin_failures, 0u);
  }
}

TEST(DaemonSim, NotArmedKeepsTheDrivesOff) {
  testing::DaemonSim d(cfg(), kHoldFault, "");
  d.core().set_armed(false);
  for (int k = 0; k < 10; ++k) d.tick();
  ASSERT_TRUE(d.request(Request::kDamping, 0, 0, 0, 9));
  d.tick();
  const auto ev = d.drain();
  EXPECT_EQ(d.core().safety().state(), State::kIdle);
  ASSERT_FALSE(ev.empty());
  EXPECT_EQ(ev.back().refusal, daemon::Refusal::kNotArmed);
  for (std::uint32_t j = 0; j < 12; ++j) EXPECT_EQ(d.core().last_record().cmd_mode[j], 0u);
}

TEST(DaemonSim, TheWholeTickAllocatesNothing) {
  testing::DaemonSim d(cfg(), kImpedanceQp, impedance_config());
  stand_up(d);
  std::size_t allocations = 0;
  // Standing, walking (swing phases, QP changes), parameter sets, a velocity command
  // timing out, then a fault and DAMPING: every path of the tick.
  for (std::uint64_t k = 0; k < 2000; ++k) {
    if (k % 20 == 0 && k < 1400) d.request(Request::kControl, 0.1, 0.0, 0.05, static_cast<std::int64_t>(k));
    if (k == 500) d.set_param("daemon/height_offset", 0.01);
    if (k == 600) d.set_param("controller/torso.kp_z", 900.0);
    if (k == 1800) d.request(Request::kDamping);
    d.tick(&allocations);
    d.drain();
  }
  EXPECT_EQ(d.core().safety().state(), State::kDamping);
  EXPECT_GT(d.core().totals().control_ticks, 1500u);
  EXPECT_EQ(allocations, 0u);
}

}  // namespace
}  // namespace legd
