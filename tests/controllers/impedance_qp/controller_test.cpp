// The whole tick of the core controller: zero allocations, and standing still at the
// target the contact forces carry the robot's weight with a finite, bounded torque; the
// disturbance estimate and the compensation latch (window mean, ramp, switching off).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "legd/impedance_qp/config.hpp"
#include "legd/locomotion/static_walk.hpp"
#include "legd/testing/alloc_counter.hpp"
#include "test_util.hpp"

namespace legd::impedance_qp {
namespace {

using locomotion::GaitCommand;
using locomotion::GaitPhase;
using locomotion::GaitMeasurement;
using locomotion::StaticWalk;
using locomotion::GaitTargets;

using test::Vec19;

TEST(Controller, OneTickAllocatesNothing) {
  WholeBodyController c(test::anymal(), ControllerSettings{});
  StaticWalk gait;
  Vec19 q = test::stance_q(0.5);
  Vec18 v = Vec18::Zero();
  c.set_state(q, v);
  std::array<Vec3, kFeet> feet;
  for (int f = 0; f < kFeet; ++f) feet[static_cast<std::size_t>(f)] = c.p_foot(f);
  gait.reset(0.0, feet, c.p_com(), 0.0);
  GaitCommand cmd{true, 0.1, 0.0, 0.1, 0.0};
  std::mt19937_64 rng(1);
  int failures = 0;
  std::size_t allocations = 0;
  for (int i = 1; i <= 600; ++i) {  // shift and swing phases, compensation switched on
    test::random_state(rng, q, v);
    if (i == 300) c.settings().compensation = true;
    if (i == 450) c.settings().swing_null_space = true;
    legd::testing::AllocationCounter counter;
    c.set_state(q, v);
    GaitMeasurement m;
    for (int f = 0; f < kFeet; ++f) m.feet[static_cast<std::size_t>(f)] = c.p_foot(f);
    m.com = c.p_com();
    m.base_z = c.p_WB().z();
    m.com_valid = true;
    m.feet_valid = true;
    m.contact_valid = true;
    m.contact.fill(i % 7 != 0);  // contact coming and going: touch-downs, losses
    const GaitTargets& g = gait.update(i * 0.0025, cmd, m);
    Targets t;
    t.stance = g.stance;
    t.p_WB = g.com;
    t.v_WB = g.com_vel;
    t.foot = g.foot;
    t.foot_vel = g.foot_vel;
    t.foot_acc = g.foot_acc;
    failures += c.update(q, v, t, 0.0025) ? 0 : 1;
    allocations += counter.allocations();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(failures, 0);
}

TEST(Controller, StandingAtTheTargetCarriesTheWeight) {
  WholeBodyController c(test::anymal(), ControllerSettings{});
  Vec19 q = test::stance_q(0.5);
  c.set_state(q, Vec18::Zero());
  double z = 0.0;
  for (int f = 0; f < kFeet; ++f) z += c.p_foot(f).z() / kFeet;
  q[2] -= z;
  Targets t;
  c.set_state(q, Vec18::Zero());
  t.p_WB = c.p_torso();
  ASSERT_TRUE(c.update(q, Vec18::Zero(), t, 0.0025));
  const ContactQpResult& r = c.qp_result();
  ASSERT_EQ(r.status, qp::Status::kOptimal);
  ASSERT_EQ(r.lambda.size(), 12);
  Vec3 total = Vec3::Zero();
  for (int f = 0; f < kFeet; ++f) {
    EXPECT_GT(r.lambda[3 * f + 2], 40.0) << "each foot carries part of the weight";
    total += r.lambda.segment<3>(3 * f);
  }
  const double weight = c.model().total_mass * 9.81;
  // The torque-norm regularisation (epsilon 1e-4) shrinks the tracked wrench by O(epsilon).
  EXPECT_NEAR(total.z(), weight, 1e-3 * weight);
  EXPECT_LT(total.head<2>().norm(), 1e-3 * weight);
  EXPECT_LT(r.tau.cwiseAbs().maxCoeff(), 40.0);
  EXPECT_LT(c.disturbance().norm(), 1e-9);
  EXPECT_LT(r.cost, 1e-3);
  // The contact points (bottoms of the foot spheres) are on the ground.
  for (int f = 0; f < kFeet; ++f) EXPECT_NEAR(c.p_foot(f).z(), 0.0, 1e-12);
}

TEST(Controller, DisturbanceEstimateIsStiffnessTimesErrorAndCompensationLatchesIt) {
  WholeBodyController c(test::anymal(), ControllerSettings{});
  Vec19 q = test::stance_q(0.5);
  c.set_state(q, Vec18::Zero());
  Targets t;
  t.p_WB = c.p_torso() + Vec3(0.0, 0.0, 0.02);  // 2 cm too low: an unmodelled load pushes down
  for (int i = 0; i < 400; ++i) ASSERT_TRUE(c.update(q, Vec18::Zero(), t, 0.0025));
  const double expected = c.settings().torso_stiffness[2] * -0.02;  // K_d e, e = x - x_d
  EXPECT_NEAR(c.disturbance()[2], expected, 1e-6 * std::abs(expected));
  const double F_before = c.torso_force()[2];
  c.settings().compensation = true;
  for (int i = 0; i < 400; ++i) ASSERT_TRUE(c.update(q, Vec18::Zero(), t, 0.0025));  // ramp 0.5 s
  EXPECT_TRUE(c.compensating());
  // eq. (29): the latched estimate is cancelled, so the vertical force rises by -F_hat.
  EXPECT_NEAR(c.torso_force()[2] - F_before, -expected, 1e-6 * std::abs(expected));
  EXPECT_NEAR(c.disturbance()[2], 2.0 * expected, 1e-6 * std::abs(expected))
      << "latched + the (unchanged) residual";
}

// The compensation latch (docs/controller.md): with the state fixed and the target height
// oscillating, e_z(t) = -0.02 - 0.01 sin(2 pi t / T) and, without the low-pass, F_hat_z =
// K_d,z e_z: a periodic "gait" error of +-10 N about a -20 N "load".
class CompensationLatch : public ::testing::Test {
 protected:
  static constexpr double kDt = 0.0025;
  static constexpr double kPeriod = 0.5;  // 200 ticks; also the (walking) latch window
  static constexpr int kWindowTicks = 200;

  CompensationLatch() : c_(test::anymal(), settings()), q_(test::stance_q(0.5)) {
    c_.set_state(q_, Vec18::Zero());
    p0_ = c_.p_torso();
  }

  static ControllerSettings settings() {
    ControllerSettings s;
    s.estimate_time_constant = 0.0;  // F_hat = K_d e of this tick
    s.latch_window = kPeriod;
    s.latch_window_stand = 0.1;
    s.compensation_ramp = 0.25;
    return s;
  }
  double kz() const { return c_.settings().torso_stiffness[2]; }
  double mean() const { return kz() * -0.02; }  // the window mean of F_hat_z
  /// One tick; returns this tick's instantaneous K_d,z e_z.
  double step(bool walking = true) {
    Targets t;
    t.walking = walking;
    const double e = -0.02 - 0.01 * std::sin(2.0 * M_PI * tick_ * kDt / kPeriod);
    t.p_WB = p0_ - Vec3(0.0, 0.0, e);
    ++tick_;
    EXPECT_TRUE(c_.update(q_, Vec18::Zero(), t, kDt));
    return kz() * c_.torso_error()[2];
  }
  void steps(int n, bool walking = true) {
    for (int i = 0; i < n; ++i) step(walking);
  }

  WholeBodyController c_;
  Vec19 q_;
  Vec3 p0_ = Vec3::Zero();
  int tick_ = 0;
};

TEST_F(CompensationLatch, LatchesTheWindowMeanNotTheInstantaneousEstimate) {
  steps(50);  // switch on at a quarter period: the instantaneous estimate is -30 N
  c_.settings().compensation = true;
  const double at_switch_on = step();
  ASSERT_NEAR(at_switch_on, 1.5 * mean(), 1e-9);
  EXPECT_TRUE(c_.latching());
  for (int i = 1; i < kWindowTicks - 1; ++i) {
    const double live = step();
    ASSERT_TRUE(c_.latching()) << "tick " << i << " of the window";
    EXPECT_EQ(c_.latched_estimate()[2], 0.0);
    EXPECT_EQ(c_.compensation_blend(), 0.0) << "nothing is fed forward during the window";
    EXPECT_NEAR(c_.disturbance()[2], live, 1e-9);
  }
  step();  // the window's last sample
  EXPECT_FALSE(c_.latching());
  EXPECT_NEAR(c_.latched_estimate()[2], mean(), 1e-9 * std::abs(mean()));
  EXPECT_GT(std::abs(c_.latched_estimate()[2] - at_switch_on), 9.0);
  EXPECT_NEAR(c_.latched_estimate()[0], 0.0, 1e-9);
  EXPECT_NEAR(c_.compensation_blend(), kDt / 0.25, 1e-12) << "the ramp starts at the latch";
  // Ramped in over 0.25 s (100 ticks), then held: eq. (29) F -= F_latched.
  steps(100);
  EXPECT_DOUBLE_EQ(c_.compensation_blend(), 1.0);
  for (int i = 0; i < 3 * kWindowTicks; ++i) {
    const double live = step();
    ASSERT_NEAR(c_.latched_estimate()[2], mean(), 1e-9 * std::abs(mean())) << "held";
    ASSERT_NEAR(c_.disturbance()[2], mean() + live, 1e-9 * std::abs(mean()));
  }
  // The torso force carries -F_latched on top of the impedance law of this error (the
  // estimate is updated after the tasks, so switching off shows in the tick after).
  const Vec6 with = c_.torso_force();
  const int k = tick_ - 1;
  c_.settings().compensation = false;
  step();
  tick_ = k;  // the same target again
  step();
  EXPECT_NEAR(with[2] - c_.torso_force()[2], -mean(), 1e-6 * std::abs(mean()));
}

TEST_F(CompensationLatch, SwitchingOffClearsTheLatchedEstimate) {
  c_.settings().compensation = true;
  steps(kWindowTicks + 200);
  ASSERT_DOUBLE_EQ(c_.compensation_blend(), 1.0);
  ASSERT_NEAR(c_.latched_estimate()[2], mean(), 1e-9 * std::abs(mean()));
  c_.settings().compensation = false;
  const double live = step();
  EXPECT_FALSE(c_.compensating());
  EXPECT_FALSE(c_.latching());
  EXPECT_EQ(c_.latched_estimate(), Vec6::Zero());
  EXPECT_EQ(c_.compensation_blend(), 0.0);
  EXPECT_NEAR(c_.disturbance()[2], live, 1e-9) << "only the live estimate is left";
}

TEST_F(CompensationLatch, WindowZeroLatchesTheSwitchOnSample) {
  c_.settings().latch_window = 0.0;
  steps(50);
  c_.settings().compensation = true;
  const double at_switch_on = step();
  EXPECT_FALSE(c_.latching());
  EXPECT_NEAR(c_.latched_estimate()[2], at_switch_on, 1e-9) << "the instantaneous F_hat, as before";
  EXPECT_NEAR(c_.compensation_blend(), kDt / 0.25, 1e-12);
  steps(150);
  EXPECT_NEAR(c_.latched_estimate()[2], at_switch_on, 1e-9);
}

TEST_F(CompensationLatch, SwitchedOffBeforeTheWindowEndsLatchesNothing) {
  steps(50);
  c_.settings().compensation = true;
  steps(kWindowTicks / 2);
  ASSERT_TRUE(c_.latching());
  c_.settings().compensation = false;
  step();
  EXPECT_FALSE(c_.latching());
  EXPECT_EQ(c_.latched_estimate(), Vec6::Zero());
  steps(30);
  // On again: a fresh, full window (the half window before does not count).
  c_.settings().compensation = true;
  steps(kWindowTicks - 1);
  EXPECT_TRUE(c_.latching());
  EXPECT_EQ(c_.latched_estimate(), Vec6::Zero());
  step();
  EXPECT_FALSE(c_.latching());
  EXPECT_NEAR(c_.latched_estimate()[2], mean(), 1e-9 * std::abs(mean()));
}

TEST_F(CompensationLatch, StandingUsesTheStandWindowChosenAtSwitchOn) {
  c_.settings().compensation = true;
  steps(39, false);  // 0.1 s = 40 ticks
  EXPECT_TRUE(c_.latching());
  step(true);  // the window length stays the one chosen at switch-on
  EXPECT_FALSE(c_.latching());
  double expected = 0.0;  // the mean of the 40 samples (not a full period)
  for (int k = 0; k < 40; ++k) expected += kz() * (-0.02 - 0.01 * std::sin(2.0 * M_PI * k * kDt / kPeriod)) / 40;
  EXPECT_NEAR(c_.latched_estimate()[2], expected, 1e-9 * std::abs(expected));
}

TEST_F(CompensationLatch, ReLatchAveragesTheWholeEstimateAgainThenHolds) {
  c_.settings().relatch = 1;
  c_.settings().relatch_delay = 0.25;
  c_.settings().compensation = true;
  steps(kWindowTicks);
  ASSERT_FALSE(c_.latching());
  ASSERT_NEAR(c_.latched_estimate()[2], mean(), 1e-9 * std::abs(mean()));
  int n = 0;  // the ramp (0.25 s) and the delay (0.25 s), then the second window starts
  while (!c_.latching() && n < 1000) {
    step();
    ++n;
  }
  EXPECT_NEAR(n, 200, 2);
  EXPECT_DOUBLE_EQ(c_.compensation_blend(), 1.0);
  EXPECT_NEAR(c_.compensation_wrench()[2], mean(), 1e-9 * std::abs(mean()));
  // The state is fixed, so the residual stays -20 +- 10 N: the whole estimate averages to
  // the first latch + the residual's mean, and the compensation blends there without a jump.
  Vec6 prev = c_.compensation_wrench();
  double max_step = 0.0;
  for (int i = 0; i < kWindowTicks + 200; ++i) {
    step();
    max_step = std::max(max_step, std::abs(c_.compensation_wrench()[2] - prev[2]));
    prev = c_.compensation_wrench();
  }
  EXPECT_FALSE(c_.latching());
  EXPECT_NEAR(c_.latched_estimate()[2], 2.0 * mean(), 1e-9 * std::abs(mean()));
  EXPECT_NEAR(c_.compensation_wrench()[2], 2.0 * mean(), 1e-9 * std::abs(mean()));
  EXPECT_LE(max_step, std::abs(mean()) * kDt / 0.25 + 1e-9);
  steps(1000);
  EXPECT_FALSE(c_.latching()) << "held after the last re-latch";
  EXPECT_NEAR(c_.latched_estimate()[2], 2.0 * mean(), 1e-9 * std::abs(mean()));
}

TEST(Controller, TargetsAreWalkingUnlessTheGaitStands) {
  GaitTargets g;
  g.phase = GaitPhase::kStand;
  EXPECT_FALSE(make_targets(g, Vec3::Zero(), true).walking);
  for (GaitPhase p : {GaitPhase::kShift, GaitPhase::kSwing, GaitPhase::kHold}) {
    g.phase = p;
    EXPECT_TRUE(make_targets(g, Vec3::Zero(), true).walking);
  }
}

TEST(Controller, LatchWindowDefaultsToOneGaitCycleAndRelatchIsACount) {
  const auto dir = std::filesystem::temp_directory_path() / ("legd_iqp_latch_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto write = [&](const char* name, const char* text) {
    const std::string path = (dir / name).string();
    std::ofstream(path) << text;
    return path;
  };
  const PluginConfig a = load_config(write("a.yaml", "gait: {period: 2.4}\n"));
  EXPECT_DOUBLE_EQ(a.controller.latch_window, 2.4);
  const PluginConfig b =
      load_config(write("b.yaml", "gait: {period: 2.4}\ncompensation: {latch_window: 0, latch_window_stand: 0.3}\n"));
  EXPECT_DOUBLE_EQ(b.controller.latch_window, 0.0);
  EXPECT_DOUBLE_EQ(b.controller.latch_window_stand, 0.3);
  EXPECT_THROW(load_config(write("c.yaml", "compensation: {latch_window: -1}\n")), std::runtime_error);
  EXPECT_EQ(load_config(write("d.yaml", "compensation: {relatch: 2, relatch_delay: 0.5}\n")).controller.relatch, 2);
  EXPECT_THROW(load_config(write("e.yaml", "compensation: {relatch: 1.5}\n")), std::runtime_error);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace legd::impedance_qp
