// The crawl planner: swing trajectories (end points, zero end velocity, apex), and over
// simulated-in-test walks (feet placed exactly where planned) the support-triangle margin,
// one swing leg at a time in the configured order, progress at the commanded velocity.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "legd/impedance_qp/gait.hpp"

namespace legd::impedance_qp {
namespace {

TEST(SwingTrajectory, StartsAndEndsAtRestAtTheRightPoints) {
  SwingTrajectory s;
  s.p0 = Vec3(0.1, 0.2, 0.0);
  s.p1 = Vec3(0.3, 0.1, 0.02);
  s.height = 0.08;
  s.duration = 0.6;
  Vec3 p, v, a;
  s.evaluate(0.0, p, v, a);
  EXPECT_LT((p - s.p0).norm(), 1e-15);
  EXPECT_LT(v.norm(), 1e-15);
  EXPECT_LT(a.norm(), 1e-12);
  s.evaluate(s.duration, p, v, a);
  EXPECT_LT((p - s.p1).norm(), 1e-12);
  EXPECT_LT(v.norm(), 1e-12);
  EXPECT_LT(a.norm(), 1e-9);
  s.evaluate(0.5 * s.duration, p, v, a);
  EXPECT_NEAR(p.z(), 0.5 * (s.p0.z() + s.p1.z()) + s.height, 1e-12) << "apex";
  // Velocity and acceleration are the derivatives of the position.
  for (double t = 0.01; t < s.duration - 0.01; t += 0.05) {
    const double h = 1e-6;
    Vec3 pp, pm, vp, vm, dummy;
    s.evaluate(t + h, pp, vp, dummy);
    s.evaluate(t - h, pm, vm, dummy);
    s.evaluate(t, p, v, a);
    EXPECT_LT(((pp - pm) / (2 * h) - v).norm(), 1e-6);
    EXPECT_LT(((vp - vm) / (2 * h) - a).norm(), 1e-4);
  }
}

TEST(SupportMargin, SignedDistanceToTheEdges) {
  std::array<Vec3, kFeet> feet{Vec3(1, 1, 0), Vec3(1, -1, 0), Vec3(-1, 1, 0), Vec3(-1, -1, 0)};
  EXPECT_NEAR(support_margin(feet, kAllStance, Vec3(0, 0, 0)), 1.0, 1e-12);
  EXPECT_NEAR(support_margin(feet, kAllStance, Vec3(0.5, 0, 0)), 0.5, 1e-12);
  EXPECT_NEAR(support_margin(feet, kAllStance, Vec3(1.5, 0, 0)), -0.5, 1e-12);
  // Triangle without RH: LF (1,1), RF (1,-1), LH (-1,1); hypotenuse x + y = 0.
  EXPECT_NEAR(support_margin(feet, 0x7u, Vec3(0.5, 0.5, 0)), 0.5, 1e-12);
  EXPECT_NEAR(support_margin(feet, 0x7u, Vec3(0, 0, 0)), 0.0, 1e-12);
  EXPECT_LT(support_margin(feet, 0x7u, Vec3(-0.2, -0.2, 0)), 0.0);
}

struct WalkStats {
  double min_swing_margin = 1e9;
  int swings = 0;
  int holds = 0;
  std::vector<int> order;
  Vec3 centroid_start = Vec3::Zero(), centroid_end = Vec3::Zero();
  double yaw_end = 0.0;
  double max_com_step = 0.0;
  double max_touchdown_error = 0.0;
};

Vec3 centroid(const std::array<Vec3, kFeet>& f) { return (f[0] + f[1] + f[2] + f[3]) / 4.0; }

WalkStats walk(const GaitSettings& gs, const GaitCommand& cmd, double duration) {
  const double dt = 0.0025;
  CrawlGait gait(gs);
  std::array<Vec3, kFeet> feet{Vec3(0.46, 0.246, 0), Vec3(0.46, -0.246, 0), Vec3(-0.46, 0.246, 0),
                               Vec3(-0.46, -0.246, 0)};
  gait.reset(0.0, feet, Vec3(0.0, 0.0, 0.47), 0.0);
  WalkStats s;
  s.centroid_start = centroid(feet);
  Vec3 last_com = gait.targets().com;
  int last_leg = -1;
  Vec3 planned_end = Vec3::Zero();
  const int ticks = static_cast<int>(duration / dt);
  for (int i = 1; i <= ticks; ++i) {
    const GaitTargets& t = gait.update(i * dt, cmd, feet);
    // Perfect tracking: the swing foot is where planned; stance feet stay.
    int swinging = 0;
    for (int f = 0; f < kFeet; ++f)
      if (!in_stance(t.stance, f)) {
        ++swinging;
        feet[static_cast<std::size_t>(f)] = t.foot[static_cast<std::size_t>(f)];
      }
    EXPECT_LE(swinging, 1) << "one leg at a time";
    if (t.phase == GaitPhase::kSwing) {
      s.min_swing_margin = std::min(s.min_swing_margin, t.margin);
      if (t.swing_leg != last_leg) {
        s.order.push_back(t.swing_leg);
        ++s.swings;
      }
      planned_end = gait.swing().p1;
    } else if (last_leg >= 0) {
      // Just touched down: the foot is on its foothold, at rest.
      s.max_touchdown_error = std::max(s.max_touchdown_error,
                                       (feet[static_cast<std::size_t>(last_leg)] - planned_end).norm());
    }
    if (t.phase == GaitPhase::kHold) ++s.holds;
    last_leg = t.phase == GaitPhase::kSwing ? t.swing_leg : -1;
    Vec3 d = t.com - last_com;
    d.z() = 0.0;
    s.max_com_step = std::max(s.max_com_step, d.norm());
    last_com = t.com;
    s.yaw_end = t.yaw;
  }
  s.centroid_end = centroid(feet);
  return s;
}

TEST(CrawlGait, SupportMarginHoldsOverWalksWithTheCommandedVelocity) {
  const GaitSettings gs;
  struct Case {
    GaitCommand cmd;
    const char* name;
  };
  const std::vector<Case> cases = {
      {{true, 0.1, 0.0, 0.0, 0.0}, "forward"},   {{true, -0.08, 0.0, 0.0, 0.0}, "backward"},
      {{true, 0.0, 0.08, 0.0, 0.0}, "left"},     {{true, 0.0, 0.0, 0.2, 0.0}, "turn"},
      {{true, 0.1, -0.05, 0.2, 0.0}, "mixed"},   {{true, 0.15, 0.0, 0.0, 0.0}, "fast"},
  };
  const int cycles = 8;
  for (const Case& c : cases) {
    const WalkStats s = walk(gs, c.cmd, cycles * gs.period);
    SCOPED_TRACE(c.name);
    EXPECT_EQ(s.holds, 0);
    EXPECT_GE(s.swings, 4 * cycles - 1);
    EXPECT_GE(s.min_swing_margin, gs.min_margin) << "COM target inside the support triangle";
    ASSERT_GE(s.order.size(), 4u);
    for (std::size_t i = 0; i < s.order.size(); ++i) EXPECT_EQ(s.order[i], gs.order[i % 4]);
    EXPECT_LT(s.max_com_step, 1.0 * 0.0025) << "COM target moves at < 1 m/s, no jumps";
    EXPECT_LT(s.max_touchdown_error, 1e-4) << "the foot lands on the planned foothold";
    // Progress: after the first cycle the feet advance by the commanded velocity.
    const double t = cycles * gs.period;
    const Vec3 moved = s.centroid_end - s.centroid_start;
    const double yaw = s.yaw_end;
    EXPECT_NEAR(yaw, c.cmd.yaw_rate * t, 1e-6);
    if (c.cmd.yaw_rate == 0.0) {
      // Heading constant: world velocity = command. Allow one cycle of start-up lag.
      const Vec3 expected(c.cmd.v_x * t, c.cmd.v_y * t, 0.0);
      EXPECT_LT((moved - expected).norm(), std::hypot(c.cmd.v_x, c.cmd.v_y) * gs.period + 1e-9)
          << moved.transpose();
      EXPECT_GT(moved.dot(expected), 0.7 * expected.squaredNorm());
    }
  }
}

TEST(CrawlGait, StandHoldsAllFeetAndCentresTheCom) {
  CrawlGait gait;
  std::array<Vec3, kFeet> feet{Vec3(0.5, 0.25, 0), Vec3(0.4, -0.25, 0), Vec3(-0.45, 0.25, 0),
                               Vec3(-0.45, -0.25, 0)};
  gait.reset(0.0, feet, Vec3(0.05, 0.02, 0.40), 0.3);
  const GaitCommand stand;  // walk = false
  for (int i = 1; i <= 2000; ++i) {
    const GaitTargets& t = gait.update(i * 0.0025, stand, feet);
    ASSERT_EQ(t.stance, kAllStance);
    ASSERT_EQ(t.phase, GaitPhase::kStand);
  }
  const GaitTargets& t = gait.targets();
  EXPECT_LT((Vec3(t.com.x(), t.com.y(), 0) - Vec3(0.0, 0.0, 0.0)).norm(), 1e-9);
  EXPECT_NEAR(t.com.z(), 0.47, 1e-9) << "height ramps to nominal at 0.1 m/s";
  EXPECT_NEAR(t.yaw, 0.3, 1e-12);
  // Walking then standing again finishes the slot and stops with four feet down.
  GaitCommand go{true, 0.1, 0.0, 0.0, 0.0};
  double t0 = 5.0;
  for (int i = 0; i < 300; ++i) gait.update(t0 + i * 0.0025, go, feet);
  EXPECT_NE(gait.targets().phase, GaitPhase::kStand);
  for (int i = 300; i < 1000; ++i) gait.update(t0 + i * 0.0025, stand, feet);
  EXPECT_EQ(gait.targets().phase, GaitPhase::kStand);
  EXPECT_EQ(gait.targets().stance, kAllStance);
}

// A walk from rest with feet placed exactly where planned: per slot, the centroid of the
// feet at lift-off, the step length along x, the peak COM-target acceleration (xy) and the
// least support margin while a leg swings.
struct StartStats {
  std::vector<double> centroid_x;  // at each lift-off
  std::vector<double> lift_t;
  double max_step = 0.0;
  double max_com_acc = 0.0;
  double min_swing_margin = 1e9;
};

StartStats walk_from_rest(const GaitSettings& gs, double vx, double duration) {
  const double dt = 0.0025;
  CrawlGait gait(gs);
  std::array<Vec3, kFeet> feet{Vec3(0.46, 0.246, 0), Vec3(0.46, -0.246, 0), Vec3(-0.46, 0.246, 0),
                               Vec3(-0.46, -0.246, 0)};
  gait.reset(0.0, feet, Vec3(0.0, 0.0, 0.47), 0.0);
  const GaitCommand cmd{true, vx, 0.0, 0.0, 0.0};
  StartStats s;
  int last_leg = -1;
  const int ticks = static_cast<int>(duration / dt);
  for (int i = 1; i <= ticks; ++i) {
    const GaitTargets& t = gait.update(i * dt, cmd, feet);
    Vec3 a = t.com_acc;
    a.z() = 0.0;
    s.max_com_acc = std::max(s.max_com_acc, a.norm());
    if (t.phase == GaitPhase::kSwing) {
      const std::size_t l = static_cast<std::size_t>(t.swing_leg);
      if (t.swing_leg != last_leg) {
        s.centroid_x.push_back((feet[0].x() + feet[1].x() + feet[2].x() + feet[3].x()) / 4.0);
        s.lift_t.push_back(i * dt);
        s.max_step = std::max(s.max_step, gait.swing().p1.x() - gait.swing().p0.x());
      }
      s.min_swing_margin = std::min(s.min_swing_margin, t.margin);
      feet[l] = t.foot[l];
    }
    last_leg = t.phase == GaitPhase::kSwing ? t.swing_leg : -1;
  }
  return s;
}

TEST(CrawlGait, ReferenceCentroidAdvancesAtTheCommandFromTheFirstCycle) {
  const double v = 0.1;
  GaitSettings gs;
  const StartStats ref = walk_from_rest(gs, v, 6 * gs.period);
  gs.reference_centroid = false;
  const StartStats meas = walk_from_rest(gs, v, 6 * gs.period);
  ASSERT_GE(ref.centroid_x.size(), 20u);
  // With the reference centroid the feet centroid at every lift-off from the fourth cycle
  // on is the integral of the command, v t (the walk starts at t = 0): the start-up lag is
  // made up (within the catch-up limit) in the first three cycles.
  for (std::size_t k = 12; k < ref.centroid_x.size(); ++k)
    EXPECT_NEAR(ref.centroid_x[k], v * ref.lift_t[k], 1e-3) << "lift-off " << k;
  // The measured-centroid rule keeps a lag of about half a slot of travel.
  const std::size_t last = meas.centroid_x.size() - 1;
  EXPECT_LT(meas.centroid_x[last], v * meas.lift_t[last] - 0.25 * v * gs.period / 4.0);
  // Catching up lengthens a step along v to at most (1 + max_catch_up) v period, or to the
  // measured rule's step where that is longer (the legs that step last in the first cycle
  // are left furthest behind): bounded by 1.4 v period here.
  EXPECT_LE(ref.max_step, 1.4 * v * gs.period);
}

TEST(CrawlGait, SwingComMotionLowersThePeakComAcceleration) {
  GaitSettings gs;
  const StartStats on = walk_from_rest(gs, 0.1, 6 * gs.period);
  gs.swing_com_motion = false;
  const StartStats off = walk_from_rest(gs, 0.1, 6 * gs.period);
  // Moving the COM inside the support triangle during the swing splits the long diagonal
  // shift: the planned COM acceleration peaks lower, and the margin while swinging stays
  // at least shift_margin (both ends of the pre-shift lie in the inset triangle).
  EXPECT_LT(on.max_com_acc, 0.8 * off.max_com_acc) << on.max_com_acc << " vs " << off.max_com_acc;
  EXPECT_GE(on.min_swing_margin, gs.shift_margin - 1e-9);
}

}  // namespace
}  // namespace legd::impedance_qp
