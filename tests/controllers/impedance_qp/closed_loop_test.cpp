// Closed loop on an idealised robot: the ANYmal model with its four contact points held by
// bilateral constraints (the constrained dynamics solved exactly, Baumgarte-stabilised),
// the controller's torques applied with a zero-order hold at 400 Hz. Checks the signs and
// gains of the whole chain: the torso settles on its target, a 30 N push down gives
// K_d,z e_z = -30 N (the paper's Fig. 4 estimate), and compensation (eq. 29) removes the
// error it caused. Unilateral contact and walking need the MuJoCo harness (tools/sim).
#include <gtest/gtest.h>

#include <cstdio>

#include "legd/dynamics/configuration.hpp"
#include "test_util.hpp"

namespace legd::impedance_qp {
namespace {

using locomotion::GaitCommand;
using locomotion::GaitMeasurement;
using locomotion::StaticWalk;
using locomotion::WalkSettings;
using locomotion::GaitTargets;

using test::Vec19;

class ClosedLoop : public ::testing::Test {
 protected:
  ClosedLoop() : c_(test::anymal(), ControllerSettings{}) {
    q_ = test::stance_q(0.5);
    c_.set_state(q_, Vec18::Zero());
    double z = 0.0;
    for (int f = 0; f < kFeet; ++f) z += c_.p_foot(f).z() / kFeet;
    q_[2] -= z;
    c_.set_state(q_, Vec18::Zero());
    target_.p_WB = c_.p_torso();
    for (int f = 0; f < kFeet; ++f) anchor_[static_cast<std::size_t>(f)] = c_.p_foot(f);
  }

  // One control tick (2.5 ms) of simulation with an external world force on the base origin.
  // Feet in `pinned` are held at their anchors; the others move freely.
  /// One tick of a crawl on pinned feet: a foot touching down is pinned where it is, a
  /// lifted one released (`pinned` follows the gait's stance). False: the QP failed.
  bool crawl_tick(const GaitTargets& g, StanceMask& pinned) {
    for (int f = 0; f < kFeet; ++f) {
      if (in_stance(g.stance, f) && !in_stance(pinned, f)) {
        anchor_[static_cast<std::size_t>(f)] = c_.p_foot(f);
        ticks_since_touchdown_ = 0;
      }
    }
    ++ticks_since_touchdown_;
    pinned = g.stance;
    target_ = make_targets(g, c_.p_com() - c_.p_WB(), c_.settings().com_task);
    tick(Vec3::Zero(), pinned);
    return c_.qp_result().status == qp::Status::kOptimal;
  }

  /// The walk's measurement in this model: feet and COM from the kinematics (the COM
  /// velocity of the rigid base), no contact sensing (the feet are pinned by the plan).
  GaitMeasurement measure() const {
    GaitMeasurement m;
    for (int f = 0; f < kFeet; ++f) m.feet[static_cast<std::size_t>(f)] = c_.p_foot(f);
    m.com = c_.p_com();
    m.base_z = c_.p_WB().z();
    const Vec3 w_W = c_.R_WB() * v_.segment<3>(3);
    m.com_vel = c_.R_WB() * v_.head<3>() + w_W.cross(c_.p_com() - c_.p_WB());
    m.com_valid = true;
    m.feet_valid = true;
    return m;
  }

  void tick(const Vec3& push, StanceMask pinned = kAllStance) {
    const double dt = 0.0025;
    ASSERT_TRUE(c_.update(q_, v_, target_, dt));
    ASSERT_EQ(c_.qp_result().status, qp::Status::kOptimal);
    const Vec12 tau = c_.qp_result().tau;
    const int substeps = 5;
    for (int s = 0; s < substeps; ++s) {
      if (s > 0) c_.set_state(q_, v_);
      int k = 0;
      for (int f = 0; f < kFeet; ++f) k += in_stance(pinned, f) ? 3 : 0;
      MatK18 Jc(k, kNv);
      VecK drift(k);
      for (int f = 0, r = 0; f < kFeet; ++f) {
        const std::size_t i = static_cast<std::size_t>(f);
        if (!in_stance(pinned, f)) continue;
        Jc.middleRows<3>(r) = c_.J_foot(f);
        // Baumgarte: the constraint acceleration also pulls drift in position and velocity back.
        const double w = 60.0;
        drift.segment<3>(r) = c_.foot_drift(f) + 2.0 * w * (c_.J_foot(f) * v_) +
                              w * w * (c_.p_foot(f) - anchor_[i]);
        r += 3;
      }
      Vec18 f_gen = Vec18::Zero();
      f_gen.tail<kNj>() = tau;
      f_gen += c_.J_base().topRows<3>().transpose() * push;
      Vec18 qdd;
      Eigen::VectorXd lambda;
      test::constrained_dynamics(c_.M(), c_.h(), Jc, drift, f_gen, qdd, lambda);
      if (ticks_since_touchdown_ > 20)
        for (int r = 2; r < lambda.size(); r += 3) min_normal_force_ = std::min(min_normal_force_, lambda[r]);
      v_ += qdd * (dt / substeps);
      Eigen::VectorXd q = q_;
      dynamics::integrate(c_.model(), q, Eigen::VectorXd(v_), dt / substeps, q);
      q_ = q;
    }
  }

  WholeBodyController c_;
  Vec19 q_;
  Vec18 v_ = Vec18::Zero();
  Targets target_;
  std::array<Vec3, kFeet> anchor_{};
  double min_normal_force_ = 1e9;  // [N] least normal force the pinned feet needed
  int ticks_since_touchdown_ = 1000;  // pinning a moving foot is an impact: skip 50 ms
};

TEST_F(ClosedLoop, SettlesEstimatesAPushAndCompensatesIt) {
  // Start 1 cm below and 2 cm behind the target.
  target_.p_WB += Vec3(0.02, 0.0, 0.01);
  for (int i = 0; i < 800; ++i) tick(Vec3::Zero());  // 2 s
  EXPECT_LT(c_.torso_error().head<3>().norm(), 1e-3) << c_.torso_error().transpose();
  EXPECT_LT(c_.torso_error().tail<3>().norm(), 1e-3);

  // Paper Fig. 4: push the standing torso down with 30 N.
  for (int i = 0; i < 800; ++i) tick(Vec3(0.0, 0.0, -30.0));
  const double Kz = c_.settings().torso_stiffness[2];
  std::printf("push: e_z %.5f m, K_d,z e_z %.3f N, F_hat_z %.3f N\n", c_.torso_error()[2],
              Kz * c_.torso_error()[2], c_.disturbance()[2]);
  EXPECT_NEAR(Kz * c_.torso_error()[2], -30.0, 3.0) << "K_d,z e_z within 10 % of the push";
  EXPECT_NEAR(c_.disturbance()[2], -30.0, 3.0) << "F_hat = K_d e";

  // Compensation (eq. 29) with the push still on: the error goes away, the estimate stays.
  c_.settings().compensation = true;
  for (int i = 0; i < 1200; ++i) tick(Vec3(0.0, 0.0, -30.0));
  std::printf("compensated: e_z %.5f m, F_hat_z %.3f N\n", c_.torso_error()[2], c_.disturbance()[2]);
  EXPECT_LT(std::abs(c_.torso_error()[2]), 3e-3) << "mean |e_z| after compensation";
  EXPECT_NEAR(c_.disturbance()[2], -30.0, 3.0);
}

// The crawl in the same idealised loop: stance feet pinned where they touched down, the
// swing foot free. The pinned feet never need to pull (the plan is feasible with
// unilateral contact), the torso holds its height, the robot advances at the command.
TEST_F(ClosedLoop, CrawlsForwardOnPinnedStanceFeet) {
  StaticWalk gait;  // the default walk of impedance_qp.yaml
  std::array<Vec3, kFeet> feet;
  for (int f = 0; f < kFeet; ++f) feet[static_cast<std::size_t>(f)] = c_.p_foot(f);
  gait.reset(0.0, feet, c_.p_com(), 0.0);
  target_.p_WB = c_.p_torso();
  const GaitCommand cmd{true, 0.1, 0.0, 0.0, 0.0};
  const Vec3 start = c_.p_WB();
  const double period = gait.settings().period;
  const int ticks = static_cast<int>(3.0 * period / 0.0025);
  StanceMask pinned = kAllStance;
  double height_sq = 0.0, max_touchdown = 0.0;
  int n = 0, failures = 0;
  for (int i = 1; i <= ticks; ++i) {
    c_.set_state(q_, v_);
    const GaitTargets& g = gait.update(i * 0.0025, cmd, measure());
    for (int f = 0; f < kFeet; ++f) {
      if (in_stance(g.stance, f) && !in_stance(pinned, f))
        max_touchdown = std::max(max_touchdown, (c_.p_foot(f) - gait.swing(f).target()).norm());
    }
    failures += crawl_tick(g, pinned) ? 0 : 1;
    height_sq += c_.torso_error()[2] * c_.torso_error()[2];
    ++n;
  }
  const double t = ticks * 0.0025;
  const Vec3 moved = c_.p_WB() - start;
  std::printf("crawl: %.2f s, moved %.3f m (command %.3f), height RMS %.4f m, least normal force %.1f N, "
              "touch-down error %.4f m\n", t, moved.x(), 0.1 * t, std::sqrt(height_sq / n), min_normal_force_,
              max_touchdown);
  EXPECT_EQ(failures, 0);
  EXPECT_GT(min_normal_force_, 0.0) << "a pinned foot had to pull (outside touch-down impacts)";
  EXPECT_LT(std::sqrt(height_sq / n), 0.01);
  EXPECT_LT(max_touchdown, 0.03);
  // The test's stance is not the walk's nominal one: the first cycle squares it up (steps
  // in place), then the robot walks at the command.
  const double walking = gait.start_deviation() > gait.settings().square_up_threshold ? t - period : t;
  EXPECT_NEAR(moved.x(), 0.1 * walking, 0.1 * 0.25 * period) << "within a slot of start-up lag";
  EXPECT_LT(std::abs(moved.y()), 0.05);
  EXPECT_LT(c_.torso_error().tail<3>().norm(), 0.05);
}

// The default crawl from a splayed stance (hips abducted 0.15 rad, thighs 0.1 rad further
// out: the feet ~4.5 cm further out in x and ~7 cm in y than at the stance posture, 7.6 cm
// from the nominal stance, as after a soft stand-up), stance feet pinned where they land: the gait squares the stance up in the
// first cycle (stepping in place onto the nominal feet), then walks two cycles at the
// command. The QP stays optimal, the pinned feet never pull, the torso holds its height
// and attitude, the stance ends nominal and the robot advances at the command.
TEST_F(ClosedLoop, WalksFromASplayedStanceAfterSquaringUp) {
  for (int leg = 0; leg < kFeet; ++leg) {
    const double sy = leg % 2 == 0 ? 1.0 : -1.0, sx = leg < 2 ? 1.0 : -1.0;
    q_[7 + 3 * leg] += sy * 0.15;      // HAA: foot outward
    q_[7 + 3 * leg + 1] -= sx * 0.1;   // HFE: front feet forward, hind feet back
  }
  c_.set_state(q_, Vec18::Zero());
  double z = 0.0;
  for (int f = 0; f < kFeet; ++f) z += c_.p_foot(f).z() / kFeet;
  q_[2] -= z;
  c_.set_state(q_, Vec18::Zero());
  for (int f = 0; f < kFeet; ++f) anchor_[static_cast<std::size_t>(f)] = c_.p_foot(f);
  StaticWalk gait;  // the default walk of impedance_qp.yaml
  const WalkSettings& gs = gait.settings();
  std::array<Vec3, kFeet> feet;
  for (int f = 0; f < kFeet; ++f) feet[static_cast<std::size_t>(f)] = c_.p_foot(f);
  gait.reset(0.0, feet, c_.p_com(), 0.0);
  target_.p_WB = c_.p_torso();
  const GaitCommand cmd{true, 0.1, 0.0, 0.0, 0.0};
  const int ticks = static_cast<int>(3.0 * gs.period / 0.0025);
  StanceMask pinned = kAllStance;
  double height_sq = 0.0, max_att = 0.0, deviation = 0.0, x_square = 0.0;
  int n = 0, failures = 0;
  bool squared = false;
  for (int i = 1; i <= ticks; ++i) {
    c_.set_state(q_, v_);
    for (int f = 0; f < kFeet; ++f) feet[static_cast<std::size_t>(f)] = c_.p_foot(f);
    const GaitTargets& g = gait.update(i * 0.0025, cmd, measure());
    if (i == 1) deviation = gait.start_deviation();
    if (!squared && gait.square_up_slots() == 0 && i > 1) {
      squared = true;
      x_square = c_.p_WB().x();
      // The stance after the square-up: every foot near its nominal offset from the
      // centroid (landing errors of the pinned model, ~2-3 cm, aside).
      Vec3 c = (feet[0] + feet[1] + feet[2] + feet[3]) / 4.0;
      for (int f = 0; f < kFeet; ++f) {
        const double sx = f < 2 ? 1.0 : -1.0, sy = f % 2 == 0 ? 1.0 : -1.0;
        const Vec3 d = feet[static_cast<std::size_t>(f)] - c - Vec3(sx * gs.foot_offset[0], sy * gs.foot_offset[1], 0.0);
        EXPECT_LT(std::hypot(d.x(), d.y()), 0.035) << "foot " << f;
      }
    }
    failures += crawl_tick(g, pinned) ? 0 : 1;
    height_sq += c_.torso_error()[2] * c_.torso_error()[2];
    max_att = std::max(max_att, c_.torso_error().segment<3>(3).norm());
    ++n;
  }
  const double walked = c_.p_WB().x() - x_square;
  std::printf("splayed start: deviation %.3f m, height RMS %.4f m, attitude error max %.4f rad, least normal "
              "force %.1f N, walked %.3f m in %.2f s after the square-up\n", deviation, std::sqrt(height_sq / n), max_att,
              min_normal_force_, walked, 2.0 * gs.period);
  EXPECT_GT(deviation, gs.square_up_threshold);
  ASSERT_TRUE(squared);
  EXPECT_EQ(failures, 0);
  EXPECT_GT(min_normal_force_, 0.0) << "a pinned foot had to pull (outside touch-down impacts)";
  EXPECT_LT(std::sqrt(height_sq / n), 0.015);
  EXPECT_LT(max_att, 0.1);
  EXPECT_GT(walked, 0.7 * 0.1 * 2.0 * gs.period) << "walks at the command after the square-up";
  EXPECT_LT(std::abs(c_.p_WB().y()), 0.05);
}

}  // namespace
}  // namespace legd::impedance_qp
