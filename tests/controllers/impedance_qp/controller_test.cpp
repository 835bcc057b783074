// The whole tick of the core controller: zero allocations, and standing still at the
// target the contact forces carry the robot's weight with a finite, bounded torque.
#include <gtest/gtest.h>

#include "legd/impedance_qp/gait.hpp"
#include "legd/testing/alloc_counter.hpp"
#include "test_util.hpp"

namespace legd::impedance_qp {
namespace {

using test::Vec19;

TEST(Controller, OneTickAllocatesNothing) {
  WholeBodyController c(test::anymal(), ControllerSettings{});
  CrawlGait gait;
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
    for (int f = 0; f < kFeet; ++f) feet[static_cast<std::size_t>(f)] = c.p_foot(f);
    const GaitTargets& g = gait.update(i * 0.0025, cmd, feet);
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
  t.p_WB = c.p_WB();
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
  t.p_WB = c.p_WB() + Vec3(0.0, 0.0, 0.02);  // 2 cm too low: an unmodelled load pushes down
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

}  // namespace
}  // namespace legd::impedance_qp
