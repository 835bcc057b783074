// The HQP controller on the ANYmal model: three QPs with four feet down and four with a
// swing leg; standing still the forces carry the weight and the torso task is met; zero
// allocations per tick through the gait adapter; and an idealised closed loop (feet held by
// bilateral constraints, 400 Hz) where a 30 N push down gives the steady error of the
// acceleration gains, e_z = F / (m K_z), and the estimate K_z e_z = F / m (Fig. 4's 1.6 N).
#include <gtest/gtest.h>

#include <cstdio>

#include "legd/dynamics/configuration.hpp"
#include "legd/hqp/gait_adapter.hpp"
#include "legd/testing/alloc_counter.hpp"
#include "test_util.hpp"

namespace legd::hqp {
namespace {

Targets hold(const HqpController& c, StanceMask stance) {
  Targets t;
  t.stance = stance;
  t.p_WB = c.terms().p_WB();
  t.R_WB = c.terms().R_WB();
  for (int f = 0; f < kFeet; ++f) t.foot[static_cast<std::size_t>(f)] = c.terms().p_foot(f);
  return t;
}

TEST(Controller, ThreeQpsStandingFourWithASwingLeg) {
  HqpController c(test::anymal(), HqpSettings{});
  const Vec19 q = test::standing_q(c);
  c.set_state(q, Vec18::Zero());
  ASSERT_TRUE(c.update(q, Vec18::Zero(), hold(c, impedance_qp::kAllStance), 0.0025));
  EXPECT_EQ(c.level_count(), 3);
  EXPECT_EQ(c.hierarchy().n(), 30);
  EXPECT_EQ(c.status(), qp::Status::kOptimal);
  c.set_state(q, Vec18::Zero());
  ASSERT_TRUE(c.update(q, Vec18::Zero(), hold(c, 0xEu), 0.0025));
  EXPECT_EQ(c.level_count(), 4);
  EXPECT_EQ(c.hierarchy().n(), 27);
}

TEST(Controller, StandingStillTheForcesCarryTheWeightAndTheTorsoHolds) {
  HqpController c(test::anymal(), HqpSettings{});
  const Vec19 q = test::standing_q(c);
  c.set_state(q, Vec18::Zero());
  ASSERT_TRUE(c.update(q, Vec18::Zero(), hold(c, impedance_qp::kAllStance), 0.0025));
  ASSERT_EQ(c.status(), qp::Status::kOptimal);
  const double weight = c.terms().model().total_mass * 9.81;
  const VecX lam = c.lambda();
  double fz = 0.0;
  for (int f = 0; f < kFeet; ++f) {
    fz += lam[3 * f + 2];
    EXPECT_GE(lam[3 * f + 2], c.settings().min_normal_force - 1e-6) << "foot " << f;
  }
  EXPECT_NEAR(fz, weight, 1e-6 * weight);
  // The torso task (zero acceleration) is met: no constraint binds; what is left is the
  // regularisation's shrinkage, eps / s^2 (1e-9 relative) of the level's correction.
  EXPECT_LT(c.hierarchy().report(kTorso).residual, 1e-12);
  EXPECT_LT(c.qdd().head<6>().norm(), 1e-6);
  for (int j = 0; j < kNj; ++j) EXPECT_LT(std::abs(c.tau()[j]), 40.0);
  // Least torque among the force distributions: no more than half the limit anywhere.
  EXPECT_LT(c.tau().cwiseAbs().maxCoeff(), 20.0);
}

TEST(Controller, OneTickAllocatesNothing) {
  HqpController c(test::anymal(), HqpSettings{});
  GaitAdapter gait;
  // The robot here does not move (a state drawn near the stance each tick), so its COM
  // never follows the plan and the closed-loop walk would hold (the plugin's frozen-robot
  // test checks that): the lift-off and landing criteria are switched off, the subject
  // being the four-QP swing.
  gait.settings().min_margin = gait.settings().capture_margin = -1.0;
  gait.settings().emergency_margin = 1.0;
  const Vec19 q0 = test::standing_q(c);
  c.set_state(q0, Vec18::Zero());
  gait.reset(0.0, c.terms());
  legd_command cmd{};
  cmd.mode = LEGD_MODE_WALK;
  cmd.v_x = 0.1;
  cmd.yaw_rate = 0.1;
  std::mt19937_64 rng(1);
  std::size_t allocations = 0;
  int failures = 0, swing_ticks = 0;
  for (int i = 1; i <= 1200; ++i) {  // shift and swing phases of every leg, then a stand
    Vec19 q;
    Vec18 v;
    test::near_stance(rng, q0, q, v);
    if (i == 900) cmd.mode = LEGD_MODE_STAND;
    legd::testing::AllocationCounter counter;
    c.set_state(q, v);
    const Targets& t = gait.update(i * 0.0025, cmd, c.terms());
    failures += c.update(q, v, t, 0.0025) ? 0 : 1;
    allocations += counter.allocations();
    swing_ticks += c.level_count() == 4 ? 1 : 0;
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(failures, 0);
  EXPECT_GT(swing_ticks, 200);
}

// ---- idealised closed loop ----

class ClosedLoop : public ::testing::Test {
 protected:
  ClosedLoop() : c_(test::anymal(), HqpSettings{}) {
    q_ = test::standing_q(c_);
    c_.set_state(q_, Vec18::Zero());
    target_ = hold(c_, impedance_qp::kAllStance);
    for (int f = 0; f < kFeet; ++f) anchor_[static_cast<std::size_t>(f)] = c_.terms().p_foot(f);
  }

  /// One control tick (2.5 ms, 5 substeps) with a world force on the base origin; the
  /// four feet held by Baumgarte-stabilised bilateral constraints (the KKT system).
  void tick(const Vec3& push) {
    ASSERT_TRUE(c_.update(q_, v_, target_, 0.0025));
    ASSERT_EQ(c_.status(), qp::Status::kOptimal);
    const Vec12 tau = c_.tau();
    for (int s = 0; s < 5; ++s) {
      if (s > 0) c_.set_state(q_, v_);
      const auto& w = c_.terms();
      Eigen::MatrixXd K = Eigen::MatrixXd::Zero(kNv + 12, kNv + 12);
      Eigen::VectorXd rhs(kNv + 12);
      K.topLeftCorner(kNv, kNv) = w.M();
      Vec18 f = Vec18::Zero();
      f.tail<kNj>() = tau;
      f += w.J_base().topRows<3>().transpose() * push;
      rhs.head(kNv) = f - w.h();
      for (int ft = 0; ft < kFeet; ++ft) {
        const double om = 60.0;
        K.block(0, kNv + 3 * ft, kNv, 3) = -w.J_foot(ft).transpose();
        K.block(kNv + 3 * ft, 0, 3, kNv) = w.J_foot(ft);
        rhs.segment<3>(kNv + 3 * ft) = -(w.foot_drift(ft) + 2.0 * om * (w.J_foot(ft) * v_) +
                                         om * om * (w.p_foot(ft) - anchor_[static_cast<std::size_t>(ft)]));
      }
      const Eigen::VectorXd sol = K.fullPivLu().solve(rhs);
      const double h = 0.0025 / 5;
      v_ += h * sol.head(kNv);
      Eigen::VectorXd qn(19);
      dynamics::integrate(c_.terms().model(), Eigen::VectorXd(q_), Eigen::VectorXd(v_), h, qn);
      q_ = qn;
    }
    c_.set_state(q_, v_);
  }

  HqpController c_;
  Vec19 q_;
  Vec18 v_ = Vec18::Zero();
  Targets target_;
  std::array<Vec3, kFeet> anchor_{};
};

TEST_F(ClosedLoop, A30NPushGivesTheAccelerationGainsSteadyErrorAndAMisScaledEstimate) {
  for (int i = 0; i < 400; ++i) tick(Vec3::Zero());  // settle 1 s
  EXPECT_LT(std::abs(c_.torso_error()[2]), 1e-4);
  for (int i = 0; i < 1200; ++i) tick(Vec3(0, 0, -30.0));  // 3 s pushed
  const double m = c_.terms().model().total_mass;
  const double kz = c_.settings().torso_stiffness[2];
  const double ez = c_.torso_error()[2];
  const double estimate = c_.disturbance()[2];
  std::printf("HQP, 30 N down: e_z = %.2f mm (F / (m K_z) = %.2f mm), K_z e_z = %.3f (F / m = %.3f)\n", 1e3 * ez,
              -1e3 * 30.0 / (m * kz), estimate, -30.0 / m);
  // The legs move with the torso, so the effective mass is a little below the total.
  EXPECT_NEAR(ez, -30.0 / (m * kz), 0.15 * 30.0 / (m * kz));
  EXPECT_NEAR(estimate, kz * ez, 1e-3 * std::abs(kz * ez));
  EXPECT_GT(estimate, -2.0) << "the estimate is an acceleration: ~1 for 30 N on 30 kg, not 30";
  EXPECT_LT(estimate, -0.5);
}

}  // namespace
}  // namespace legd::hqp
