// The crawl planner: swing trajectories (end points, zero end velocity, apex), and over
// simulated-in-test walks (feet placed exactly where planned) the support-triangle margin,
// one swing leg at a time in the configured order, progress at the commanded velocity.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "legd/locomotion/gait.hpp"

namespace legd::locomotion {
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

// Stop and go (issue 4): walk, the command stops (walk false, zero velocity, as when the
// daemon's velocity command times out) at time `stop`, and comes back `pause` later. Feet
// placed exactly where planned. Per tick: the jumps of the COM target (position,
// velocity, acceleration) and of each foot target, the swing legs in order, every swing
// run to its end, and what the gait does around the stop and the resume.
struct StopGoStats {
  double max_com_step = 0.0;      // [m] per tick, xy
  double max_com_vel_jump = 0.0;  // [m/s] per tick, xy
  double max_com_acc_jump = 0.0;  // [m/s^2] per tick, xy
  double max_com_acc = 0.0;       // [m/s^2] xy
  double max_foot_step = 0.0;     // [m] per tick, any foot target
  double max_foot_vel_jump = 0.0; // [m/s] per tick, any foot target
  double min_swing_margin = 1e9;
  double max_air_when_standing = 0.0;  // [m] highest foot while the gait stands
  double max_landing_miss = 0.0;  // [m] last swing target of a swing to its foothold
  double max_landing_speed = 0.0; // [m/s] of the last swing target
  double stood_after = -1.0;      // [s] from the stop to the first stand tick
  double resumed_after = -1.0;    // [s] from the resume to the first non-stand tick
  int swings = 0;
  bool order_kept = true;
  int holds = 0;
  double centroid_at_resume = 0.0, centroid_end = 0.0;  // x [m]
};

StopGoStats stop_and_go(double stop, double pause, double after, double vx = 0.1) {
  const double dt = 0.0025;
  const GaitSettings gs;
  CrawlGait gait(gs);
  std::array<Vec3, kFeet> feet{Vec3(0.46, 0.246, 0), Vec3(0.46, -0.246, 0), Vec3(-0.46, 0.246, 0),
                               Vec3(-0.46, -0.246, 0)};
  gait.reset(0.0, feet, Vec3(0.0, 0.0, 0.47), 0.0);
  StopGoStats s;
  GaitTargets prev = gait.update(dt, GaitCommand{true, vx, 0.0, 0.0, 0.0}, feet);
  int last_leg = -1, next_in_order = 0;
  Vec3 foothold = Vec3::Zero();
  const int ticks = static_cast<int>((stop + pause + after) / dt);
  for (int i = 2; i <= ticks; ++i) {
    const double t = i * dt;
    const bool go = t < stop || t >= stop + pause;
    const GaitCommand cmd{go, go ? vx : 0.0, 0.0, 0.0, 0.0};
    const GaitTargets& o = gait.update(t, cmd, feet);
    for (int f = 0; f < kFeet; ++f)
      if (!in_stance(o.stance, f)) feet[static_cast<std::size_t>(f)] = o.foot[static_cast<std::size_t>(f)];
    const auto xy = [](const Vec3& v) { return Vec3(v.x(), v.y(), 0.0); };
    s.max_com_step = std::max(s.max_com_step, xy(o.com - prev.com).norm());
    s.max_com_vel_jump = std::max(s.max_com_vel_jump, xy(o.com_vel - prev.com_vel).norm());
    s.max_com_acc_jump = std::max(s.max_com_acc_jump, xy(o.com_acc - prev.com_acc).norm());
    s.max_com_acc = std::max(s.max_com_acc, xy(o.com_acc).norm());
    for (int f = 0; f < kFeet; ++f) {
      const std::size_t k = static_cast<std::size_t>(f);
      s.max_foot_step = std::max(s.max_foot_step, (o.foot[k] - prev.foot[k]).norm());
      s.max_foot_vel_jump = std::max(s.max_foot_vel_jump, (o.foot_vel[k] - prev.foot_vel[k]).norm());
    }
    if (o.phase == GaitPhase::kSwing) {
      s.min_swing_margin = std::min(s.min_swing_margin, o.margin);
      if (o.swing_leg != last_leg) {
        ++s.swings;
        if (o.swing_leg != gs.order[static_cast<std::size_t>(next_in_order)]) s.order_kept = false;
        next_in_order = (next_in_order + 1) % 4;
        foothold = gait.swing().p1;
      }
    } else if (last_leg >= 0) {
      // The previous tick was the swing's last (one tick before its end; the touch-down
      // tick is the next slot's): the swing ran to its end, on its foothold, at rest.
      const std::size_t l = static_cast<std::size_t>(last_leg);
      s.max_landing_miss = std::max(s.max_landing_miss, (prev.foot[l] - foothold).norm());
      s.max_landing_speed = std::max(s.max_landing_speed, prev.foot_vel[l].norm());
    }
    if (o.phase == GaitPhase::kHold) ++s.holds;
    if (o.phase == GaitPhase::kStand) {
      EXPECT_EQ(o.stance, kAllStance);
      for (const Vec3& p : feet) s.max_air_when_standing = std::max(s.max_air_when_standing, p.z());
      if (t >= stop && t < stop + pause && s.stood_after < 0.0) s.stood_after = t - stop;
    } else if (t >= stop + pause && s.resumed_after < 0.0) {
      s.resumed_after = t - (stop + pause);
      s.centroid_at_resume = centroid(feet).x();
    }
    last_leg = o.phase == GaitPhase::kSwing ? o.swing_leg : -1;
    prev = o;
  }
  s.centroid_end = centroid(feet).x();
  return s;
}

TEST(CrawlGait, StopAndGoAtAnyPointOfTheCycleKeepsTheTargetsContinuous) {
  const GaitSettings gs;
  const double dt = 0.0025;
  const double slot = gs.period / 4.0, shift = gs.shift_fraction * slot;
  // A walk that has run two cycles (steady), stopped at 28 points spread over the third,
  // for a short (under one shift: the stop may never take effect), a medium (resumed while
  // the COM moves to the stand) and a long pause.
  for (int k = 0; k < 28; ++k) {
    for (const double pause : {0.1, 0.45, 1.0}) {
      const double stop = 2.0 * gs.period + (k + 0.5) * gs.period / 28.0;
      SCOPED_TRACE(::testing::Message() << "stop " << stop << " s, pause " << pause << " s");
      const StopGoStats s = stop_and_go(stop, pause, 2.0 * gs.period);
      // Position, velocity and acceleration of the COM target continuous: the per-tick
      // changes are those of a quintic (peak acceleration below 5 m/s^2, jerk below
      // 200 m/s^3); the old resume restarted a COM quintic at rest from a moving point (a
      // 0.14 m/s step).
      EXPECT_LT(s.max_com_step, 1.0 * dt);
      EXPECT_LT(s.max_com_vel_jump, 5.0 * dt);
      EXPECT_LT(s.max_com_acc_jump, 200.0 * dt);
      EXPECT_LT(s.max_com_acc, 5.0);
      // Foot targets continuous (a swing foot's speed stays below 3 m/s).
      EXPECT_LT(s.max_foot_step, 3.0 * dt);
      EXPECT_LT(s.max_foot_vel_jump, 0.5);
      // No foot left in the air (a swing's last tick is one before its end, where the
      // foot is 2 um above its foothold), no swing cut short, legs in order, no holds,
      // margin.
      EXPECT_LT(s.max_air_when_standing, 1e-5);
      EXPECT_LT(s.max_landing_miss, 1e-5);
      EXPECT_LT(s.max_landing_speed, 0.01);
      EXPECT_TRUE(s.order_kept);
      EXPECT_EQ(s.holds, 0);
      EXPECT_GE(s.min_swing_margin, gs.min_margin);
      // Stops within a slot (a lift-off or a touch-down comes within shift or swing time).
      if (pause > slot) {
        ASSERT_GE(s.stood_after, 0.0) << "never stood";
        EXPECT_LE(s.stood_after, std::max(shift, slot - shift) + dt);
      }
      // Walks on at the resume, at the command: two cycles after the resume the feet
      // have advanced by at least 0.7 of the commanded 0.56 m.
      ASSERT_GE(s.resumed_after, 0.0) << "never walked on";
      EXPECT_LE(s.resumed_after, 1.5 * dt);
      EXPECT_GT(s.centroid_end - s.centroid_at_resume, 0.7 * 0.1 * (2.0 * gs.period - s.resumed_after));
    }
  }
}

TEST(CrawlGait, AStopFinishesTheSwingAndALegNotYetLiftedStaysDown) {
  const GaitSettings gs;
  const double dt = 0.0025;
  const double slot = gs.period / 4.0, shift = gs.shift_fraction * slot;
  std::array<Vec3, kFeet> start{Vec3(0.46, 0.246, 0), Vec3(0.46, -0.246, 0), Vec3(-0.46, 0.246, 0),
                                Vec3(-0.46, -0.246, 0)};
  const GaitCommand go{true, 0.1, 0.0, 0.0, 0.0}, stop{};
  for (const double into_slot : {0.5 * shift, shift + 0.5 * (slot - shift)}) {
    SCOPED_TRACE(into_slot);
    CrawlGait gait(gs);
    std::array<Vec3, kFeet> feet = start;
    gait.reset(0.0, feet, Vec3(0.0, 0.0, 0.47), 0.0);
    // Walk into the sixth slot (the second cycle's LF), stop there.
    int i = 1;
    const double t_stop = 5.0 * slot + into_slot;
    for (; i * dt < t_stop; ++i) {
      const GaitTargets& o = gait.update(i * dt, go, feet);
      for (int f = 0; f < kFeet; ++f)
        if (!in_stance(o.stance, f)) feet[static_cast<std::size_t>(f)] = o.foot[static_cast<std::size_t>(f)];
    }
    const bool swinging = gait.targets().phase == GaitPhase::kSwing;
    EXPECT_EQ(swinging, into_slot > shift);
    const int leg = gs.order[1];  // the slot's leg
    const Vec3 foothold = gait.swing().p1;
    const Vec3 before = feet[static_cast<std::size_t>(leg)];
    int swing_ticks_after_stop = 0;
    for (; i * dt < t_stop + slot; ++i) {
      const GaitTargets& o = gait.update(i * dt, stop, feet);
      for (int f = 0; f < kFeet; ++f)
        if (!in_stance(o.stance, f)) feet[static_cast<std::size_t>(f)] = o.foot[static_cast<std::size_t>(f)];
      if (o.phase == GaitPhase::kSwing) {
        ++swing_ticks_after_stop;
        EXPECT_EQ(o.swing_leg, leg) << "no new swing after the stop";
      }
    }
    const GaitTargets& o = gait.targets();
    EXPECT_EQ(o.phase, GaitPhase::kStand);
    EXPECT_EQ(o.stance, kAllStance);
    if (swinging) {
      // The swing went on to its foothold and landed there.
      EXPECT_GT(swing_ticks_after_stop, 0);
      EXPECT_LT((feet[static_cast<std::size_t>(leg)] - foothold).norm(), 1e-5);
    } else {
      EXPECT_EQ(swing_ticks_after_stop, 0) << "a leg that had not lifted stays down";
      EXPECT_LT((feet[static_cast<std::size_t>(leg)] - before).norm(), 1e-12);
    }
    // Standing: the COM target settles at rest on the centroid of the four feet.
    Vec3 c = centroid(feet);
    EXPECT_LT(Vec3(o.com.x() - c.x(), o.com.y() - c.y(), 0.0).norm(), 1e-9);
    EXPECT_LT(Vec3(o.com_vel.x(), o.com_vel.y(), 0.0).norm(), 1e-9);
    // Resuming: the next swing is the next leg in the order (the one that stayed down, or
    // the one after the leg that landed).
    int first = -1;
    for (int k = 0; k < static_cast<int>(slot / dt) + 2 && first < 0; ++k, ++i) {
      const GaitTargets& r = gait.update(i * dt, go, feet);
      if (r.phase == GaitPhase::kSwing) first = r.swing_leg;
    }
    EXPECT_EQ(first, swinging ? gs.order[2] : gs.order[1]);
  }
}

// A walk from a stance far from the nominal one (feet further out, as after a soft
// stand-up): the first cycle steps in place onto the nominal stance (square-up), then the
// walk at the command starts from there. Feet placed exactly where planned.
TEST(CrawlGait, AnOddStanceIsSquaredUpInTheFirstCycleThenWalks) {
  const GaitSettings gs;
  const double dt = 0.0025;
  const GaitCommand go{true, 0.1, 0.0, 0.0, 0.0};
  struct Case {
    double dx, dy;  // [m] each foot further out along x and y
  };
  for (const Case& k : {Case{0.07, 0.0}, Case{0.0, 0.09}, Case{0.05, 0.09}, Case{-0.05, -0.04}, Case{0.09, 0.05}}) {
    SCOPED_TRACE(::testing::Message() << "feet out by " << k.dx << ", " << k.dy << " m");
    std::array<Vec3, kFeet> feet;
    for (int f = 0; f < kFeet; ++f) {
      const double sx = f < 2 ? 1.0 : -1.0, sy = f % 2 == 0 ? 1.0 : -1.0;
      feet[static_cast<std::size_t>(f)] = Vec3(sx * (gs.foot_offset[0] + k.dx), sy * (gs.foot_offset[1] + k.dy), 0.0);
    }
    CrawlGait gait(gs);
    gait.reset(0.0, feet, Vec3(0.0, 0.0, 0.47), 0.0);
    GaitTargets prev = gait.update(dt, go, feet);
    EXPECT_GT(gait.start_deviation(), gs.square_up_threshold);
    EXPECT_EQ(gait.square_up_slots(), 4);
    const Vec3 start = centroid(feet);
    double max_vel_jump = 0.0, min_margin = 1e9, max_step_along_v = 0.0;
    int holds = 0;
    Vec3 square_centroid = Vec3::Zero();
    double square_t = -1.0;
    for (int i = 2; i <= static_cast<int>(3.0 * gs.period / dt); ++i) {
      const GaitTargets& o = gait.update(i * dt, go, feet);
      for (int f = 0; f < kFeet; ++f)
        if (!in_stance(o.stance, f)) feet[static_cast<std::size_t>(f)] = o.foot[static_cast<std::size_t>(f)];
      if (o.phase == GaitPhase::kSwing) min_margin = std::min(min_margin, o.margin);
      if (o.phase == GaitPhase::kSwing && gait.square_up_slots() > 0)
        max_step_along_v = std::max(max_step_along_v, std::abs(gait.swing().p1.x() - gait.swing().p0.x()));
      if (o.phase == GaitPhase::kHold) ++holds;
      max_vel_jump = std::max(max_vel_jump, Vec3(o.com_vel.x() - prev.com_vel.x(), o.com_vel.y() - prev.com_vel.y(), 0.0).norm());
      if (square_t < 0.0 && gait.square_up_slots() == 0) {
        // Squared up: every foot on its nominal offset from the centroid.
        square_t = i * dt;
        square_centroid = centroid(feet);
        for (int f = 0; f < kFeet; ++f) {
          const double sx = f < 2 ? 1.0 : -1.0, sy = f % 2 == 0 ? 1.0 : -1.0;
          const Vec3 d = feet[static_cast<std::size_t>(f)] - square_centroid -
                         Vec3(sx * gs.foot_offset[0], sy * gs.foot_offset[1], 0.0);
          EXPECT_LT(std::hypot(d.x(), d.y()), 0.01) << "foot " << f;
        }
      }
      prev = o;
    }
    // One cycle in place: the torso stays near the start (the in-place steps move the
    // centroid by a quarter of each correction), then it walks at the command.
    EXPECT_NEAR(square_t, gs.period, 2.0 * dt);
    EXPECT_LT((square_centroid - start).head<2>().norm(), 0.5 * std::hypot(k.dx, k.dy));
    EXPECT_LT(max_step_along_v, std::abs(k.dx) + 0.02) << "in-place steps";
    const double walked = centroid(feet).x() - square_centroid.x();
    EXPECT_GT(walked, 0.7 * 0.1 * 2.0 * gs.period);
    EXPECT_EQ(holds, 0);
    EXPECT_GE(min_margin, gs.min_margin);
    EXPECT_LT(max_vel_jump, 5.0 * dt) << "COM target continuous";
  }
  // From the nominal stance, and on a resume after a stop (the walking pattern this gait
  // stepped), no square-up.
  std::array<Vec3, kFeet> feet{Vec3(0.46, 0.246, 0), Vec3(0.46, -0.246, 0), Vec3(-0.46, 0.246, 0),
                               Vec3(-0.46, -0.246, 0)};
  CrawlGait gait(gs);
  gait.reset(0.0, feet, Vec3(0.0, 0.0, 0.47), 0.0);
  gait.update(dt, go, feet);
  EXPECT_EQ(gait.square_up_slots(), 0);
  int i = 2;
  for (; i * dt < 2.0 * gs.period + 0.2; ++i) {
    const GaitTargets& o = gait.update(i * dt, go, feet);
    for (int f = 0; f < kFeet; ++f)
      if (!in_stance(o.stance, f)) feet[static_cast<std::size_t>(f)] = o.foot[static_cast<std::size_t>(f)];
  }
  for (; i * dt < 2.0 * gs.period + 1.2; ++i) gait.update(i * dt, GaitCommand{}, feet);
  ASSERT_EQ(gait.targets().phase, GaitPhase::kStand);
  gait.update(i * dt, go, feet);
  EXPECT_NE(gait.targets().phase, GaitPhase::kStand);
  EXPECT_EQ(gait.square_up_slots(), 0) << "a resume walks on at once";
}

}  // namespace
}  // namespace legd::locomotion
