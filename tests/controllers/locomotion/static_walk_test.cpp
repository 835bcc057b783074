// The static walk on its own (no dynamics): the support geometry, the plan over the whole
// declared envelope, the envelope clamp, and each closed-loop decision (lift-off gating,
// early and late touch-down, a lost stance foot, capture-point footholds, stop and go)
// against a kinematic robot that is exactly where the walk puts it unless a test says not.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "legd/locomotion/geometry.hpp"
#include "legd/testing/alloc_counter.hpp"
#include "legd/locomotion/static_walk.hpp"

namespace legd::locomotion {
namespace {

constexpr double kDt = 0.0025;  // [s] the daemon's 400 Hz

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

TEST(SwingTrajectory, AnApproachEndsTheHorizontalMotionAndComesStraightDownAtItsSpeed) {
  const Vec3 p0(0.41, 0.25, 0.0), p1(0.65, 0.20, -0.005);
  const double T = 0.3, h = 0.015, speed = 0.2, Ta = T - h / speed;  // descent 0.075 s
  SwingTrajectory s;
  s.start(p0, p1, 0.05, T, h, speed);
  EXPECT_NEAR(s.horizontal_duration(), Ta, 1e-12);
  Vec3 p, v, a, pp, vp, ap;
  // From the start of the descent: over the foothold, at rest horizontally, going down at
  // approach_speed, reaching the foothold at the swing's end and resting there.
  for (double t = Ta; t <= T - 1e-6; t += 0.005) {
    s.evaluate(t, p, v, a);
    EXPECT_LT((p.head<2>() - p1.head<2>()).norm(), 1e-9) << t;
    EXPECT_LT(v.head<2>().norm(), 1e-9) << t;
    EXPECT_NEAR(v.z(), -speed, 1e-9) << t;
    EXPECT_NEAR(p.z(), p1.z() + speed * (T - t), 1e-9) << t;
  }
  s.evaluate(T, p, v, a);
  EXPECT_LT((p - p1).norm(), 1e-9);
  // Continuous (position, velocity, acceleration) into the descent; above the line before it.
  s.evaluate(Ta - 1e-7, pp, vp, ap);
  s.evaluate(Ta + 1e-7, p, v, a);
  EXPECT_LT((p - pp).norm(), 1e-6);
  EXPECT_LT((v - vp).norm(), 1e-4);
  EXPECT_LT((a - ap).norm(), 1e-2);
  s.evaluate(0.5 * Ta, p, v, a);
  EXPECT_GT(p.z(), 0.04);
  // A re-target moves the foothold but still arrives at rest when the descent begins.
  s.retarget(0.5 * Ta, Vec3(0.67, 0.21, 0.0));
  s.evaluate(Ta, p, v, a);
  EXPECT_LT((p.head<2>() - Eigen::Vector2d(0.67, 0.21)).norm(), 1e-9);
  EXPECT_LT(v.head<2>().norm(), 1e-9);
  // Without an approach (height or speed 0) the swing is the plain one.
  SwingTrajectory plain, zero;
  plain.start(p0, p1, 0.05, T);
  zero.start(p0, p1, 0.05, T, 0.0, speed);
  for (double t = 0.0; t <= T; t += 0.01) {
    plain.evaluate(t, p, v, a);
    zero.evaluate(t, pp, vp, ap);
    EXPECT_LT((p - pp).norm() + (v - vp).norm(), 1e-12) << t;
  }
  plain.evaluate(T, p, v, a);
  EXPECT_LT(v.norm(), 1e-12);
  // A descent longer than a quarter of the swing is capped there (and faster, to cover its
  // height).
  SwingTrajectory capped;
  capped.start(p0, p1, 0.05, T, 0.1, speed);
  EXPECT_NEAR(capped.horizontal_duration(), 0.75 * T, 1e-12);
  capped.evaluate(0.9 * T, p, v, a);
  EXPECT_NEAR(v.z(), -0.1 / (0.25 * T), 1e-9);
}

std::array<Vec3, kFeet> nominal_feet(const WalkSettings& ws) {
  const double x = ws.foot_offset[0], y = ws.foot_offset[1];
  return {Vec3(x, y, 0), Vec3(x, -y, 0), Vec3(-x, y, 0), Vec3(-x, -y, 0)};
}

// A kinematic robot: the COM is where planned, each foot where its target is, a foot is in
// contact when it is at (or below) the ground z = 0. A test may override any of it before a
// tick through `edit`.
struct Robot {
  WalkSettings ws;
  StaticWalk walk;
  GaitMeasurement m;
  double t = 0.0;
  bool measure = true;

  explicit Robot(const WalkSettings& s = {}) : ws(s), walk(s) {
    walk.reset(0.0, nominal_feet(ws), Vec3(0.0, 0.0, ws.torso_height), 0.0);
    sense();
  }
  void sense() {
    const GaitTargets& g = walk.targets();
    m.com_valid = m.feet_valid = m.contact_valid = measure;
    m.com = g.com;
    m.base_z = g.com.z();  // the base at its height target
    m.com_vel = g.com_vel;
    for (std::size_t f = 0; f < kFeet; ++f) {
      m.feet[f] = g.foot[f];
      m.feet[f].z() = std::max(0.0, g.foot[f].z());  // the ground stops a foot
      m.feet_vel[f] = g.foot[f].z() > 0.0 ? g.foot_vel[f] : Vec3::Zero();
      m.contact[f] = g.foot[f].z() <= 1e-4;
    }
  }
  template <class Edit>
  const GaitTargets& step(const GaitCommand& c, Edit edit) {
    sense();
    edit(m);
    t += kDt;
    return walk.update(t, c, m);
  }
  const GaitTargets& step(const GaitCommand& c) {
    return step(c, [](GaitMeasurement&) {});
  }
};

GaitCommand walk_cmd(double vx, double vy, double w) { return GaitCommand{true, vx, vy, w, 0.0}; }

struct WalkStats {
  double min_swing_margin = 1e9;  // [m] planned ZMP in the planned support triangle
  double max_com_acc = 0.0;       // [m/s^2]
  double max_com_step = 0.0;      // [m] per tick
  int max_off_ground = 0;
  std::uint64_t swings = 0, holds = 0;
  Vec3 travel = Vec3::Zero();     // [m] of the feet's centroid, world
  double yaw = 0.0;
};

WalkStats walk_for(Robot& r, const GaitCommand& c, double seconds) {
  WalkStats s;
  const Vec3 c0 = centroid(r.walk.footholds());
  Vec3 last = r.walk.targets().com;
  for (int i = 0; i < static_cast<int>(seconds / kDt); ++i) {
    const GaitTargets& g = r.step(c);
    int off = 0;
    for (int f = 0; f < kFeet; ++f) off += in_stance(g.stance, f) ? 0 : 1;
    s.max_off_ground = std::max(s.max_off_ground, off);
    if (g.swing_leg >= 0) s.min_swing_margin = std::min(s.min_swing_margin, g.margin);
    Vec3 a = g.com_acc, d = g.com - last;
    a.z() = d.z() = 0.0;
    s.max_com_acc = std::max(s.max_com_acc, a.norm());
    s.max_com_step = std::max(s.max_com_step, d.norm());
    last = g.com;
  }
  s.travel = centroid(r.walk.footholds()) - c0;
  s.swings = r.walk.counters().swings;
  s.holds = r.walk.counters().holds;
  s.yaw = r.walk.targets().yaw;
  return s;
}

// Every command on the envelope's surface (axes, edges, corners of the normalised ball) and
// half-way: the plan keeps its ZMP inside the support triangles, one leg at a time, bounded
// COM acceleration, no hold on an ideal robot, and it goes where it is told.
TEST(StaticWalk, ThePlanIsFeasibleAndFollowsTheCommandOverTheEnvelope) {
  const WalkSettings ws;
  int cases = 0;
  for (int a = -1; a <= 1; ++a)
    for (int b = -1; b <= 1; ++b)
      for (int c = -1; c <= 1; ++c) {
        if (a == 0 && b == 0 && c == 0) continue;
        for (double scale : {0.5, 1.0}) {
          const double n = std::sqrt(double(a * a + b * b + c * c));
          const double vx = scale * a / n * (a >= 0 ? ws.vx_forward : ws.vx_backward);
          const double vy = scale * b / n * ws.vy, w = scale * c / n * ws.yaw_rate;
          SCOPED_TRACE(::testing::Message() << "command " << vx << " " << vy << " " << w);
          Robot r(ws);
          const double seconds = 16.0;
          const WalkStats s = walk_for(r, walk_cmd(vx, vy, w), seconds);
          ++cases;
          EXPECT_DOUBLE_EQ(r.walk.envelope_scale(), 1.0) << "inside the envelope: not clamped";
          EXPECT_EQ(s.holds, 0u);
          EXPECT_GE(s.min_swing_margin, ws.lift_zmp_margin) << "the plan never needs a ZMP nearer the edge than its lift-off gate";
          EXPECT_EQ(s.max_off_ground, 1) << "one leg at a time";
          EXPECT_LT(s.max_com_acc, 3.0) << "m/s^2";
          EXPECT_LT(s.max_com_step, 0.004) << "m per tick: continuous";
          EXPECT_GE(s.swings, 8u) << "at least two cycles";
          // Heading: the integral of the command from the walk's start (square-up: none).
          EXPECT_NEAR(s.yaw, w * seconds, 0.02 + 0.05 * std::abs(w * seconds));
          if (c == 0) {  // straight: the feet's centroid travels at the command
            const double dist = std::hypot(vx, vy) * seconds;
            const Vec3 dir = Vec3(vx, vy, 0).normalized();
            EXPECT_NEAR(s.travel.dot(dir), dist, 0.25 * dist + 0.05);
          }
        }
      }
  EXPECT_EQ(cases, 52);
}

TEST(StaticWalk, ACommandBeyondTheEnvelopeIsScaledIntoItKeepingItsDirection) {
  Robot r;
  const WalkSettings& ws = r.ws;
  r.step(walk_cmd(2.0 * ws.vx_forward, 0.0, 0.0));
  EXPECT_NEAR(r.walk.envelope_scale(), 0.5, 1e-12);
  EXPECT_NEAR(r.walk.command().v_x, ws.vx_forward, 1e-12);
  r.step(walk_cmd(-ws.vx_backward, ws.vy, 0.0));  // n = sqrt(2)
  EXPECT_NEAR(r.walk.envelope_scale(), 1.0 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(r.walk.command().v_x / r.walk.command().v_y, -ws.vx_backward / ws.vy, 1e-12);
  r.step(walk_cmd(std::nan(""), 0.1, 0.0));
  EXPECT_EQ(r.walk.command().v_x, 0.0) << "a non-finite command stops";
  EXPECT_EQ(r.walk.command().v_y, 0.0);
}

// Lift-off gating: a measured COM that stays at the four feet's centroid (it does not
// follow the plan's shift) never has the margin in the swing's triangle: the leg waits.
TEST(StaticWalk, ALegLiftsOnlyWhenTheMeasuredComHasTheMarginInItsTriangle) {
  Robot r;
  const Vec3 stuck = centroid(r.walk.footholds());
  int swinging = 0, held = 0, held_unloaded = 0;
  for (int i = 0; i < static_cast<int>(4.0 / kDt); ++i) {
    const GaitTargets& g = r.step(walk_cmd(0.1, 0.0, 0.0), [&](GaitMeasurement& m) {
      m.com = Vec3(stuck.x(), stuck.y(), m.com.z());
      m.com_vel.setZero();
    });
    if (g.swing_leg >= 0) ++swinging;
    // Held, every foot carries its share: the leg that waits is not left unloaded (that
    // stood the robot on three feet, two while another was still loading, and let pushes
    // during a hold tip it over).
    if (g.phase == GaitPhase::kHold && ++held > 2)
      held_unloaded += *std::min_element(g.load.begin(), g.load.end()) < 1.0 - 1e-9 ? 1 : 0;
  }
  EXPECT_EQ(swinging, 0);
  EXPECT_GE(r.walk.counters().holds, 1u);
  EXPECT_EQ(r.walk.targets().phase, GaitPhase::kHold);
  EXPECT_GT(held, 200);
  EXPECT_EQ(held_unloaded, 0);
  // Released: the waiting leg unloads over unload_time, then lifts; the walk goes on.
  std::vector<std::array<double, kFeet>> loads;
  int lifted = -1;
  for (int i = 0; i < static_cast<int>(1.0 / kDt) && lifted < 0; ++i) {
    const GaitTargets& g = r.step(walk_cmd(0.1, 0.0, 0.0));
    if (g.swing_leg >= 0) lifted = g.swing_leg;
    else loads.push_back(g.load);
  }
  ASSERT_GE(lifted, 0);
  std::vector<double> load;
  for (const auto& l : loads) load.push_back(l[static_cast<std::size_t>(lifted)]);
  const std::size_t ramp = static_cast<std::size_t>(r.ws.unload_time / kDt);
  ASSERT_GE(load.size(), ramp) << "the lift-off waited for the ramp";
  EXPECT_GT(load[load.size() - ramp], 0.99) << "loaded until the ramp";
  EXPECT_LT(load.back(), 0.01) << "unloaded at the lift-off";
  for (std::size_t k = load.size() - ramp + 1; k < load.size(); ++k) EXPECT_LE(load[k], load[k - 1] + 1e-12);
  const WalkStats s = walk_for(r, walk_cmd(0.1, 0.0, 0.0), 6.0);
  EXPECT_GE(s.swings, 4u);
}

// An unknown load: a torso that sags more than max_sag below its height target keeps every
// leg down (three legs would carry it less well than four); back within it, the walk goes on.
TEST(StaticWalk, ATorsoSaggingBeyondMaxSagKeepsEveryLegDown) {
  Robot r;
  int swinging = 0;
  for (int i = 0; i < static_cast<int>(4.0 / kDt); ++i) {
    const GaitTargets& g = r.step(walk_cmd(0.1, 0.0, 0.0), [&](GaitMeasurement& m) {
      m.base_z -= r.ws.max_sag + 0.01;
    });
    if (g.swing_leg >= 0) ++swinging;
  }
  EXPECT_EQ(swinging, 0);
  EXPECT_GE(r.walk.counters().sag_holds, 1u);
  EXPECT_EQ(r.walk.targets().phase, GaitPhase::kHold);
  // A sag within max_sag does not hold.
  std::uint64_t swings = r.walk.counters().swings;
  for (int i = 0; i < static_cast<int>(6.0 / kDt); ++i)
    r.step(walk_cmd(0.1, 0.0, 0.0), [&](GaitMeasurement& m) { m.base_z -= r.ws.max_sag - 0.01; });
  EXPECT_GE(r.walk.counters().swings, swings + 4);
}

// Runs until the first swing has lifted; returns its leg.
int until_lift(Robot& r, const GaitCommand& c) {
  for (int i = 0; i < static_cast<int>(6.0 / kDt); ++i)
    if (r.step(c).swing_leg >= 0) return r.walk.targets().swing_leg;
  return -1;
}

TEST(StaticWalk, ASwingThatMeetsTheGroundEarlyEndsThereAndTheFootholdIsWhereItLanded) {
  Robot r;
  const GaitCommand c = walk_cmd(0.1, 0.0, 0.0);
  const int leg = until_lift(r, c);
  ASSERT_GE(leg, 0);
  const std::size_t l = static_cast<std::size_t>(leg);
  const double swing_time = r.walk.swing(leg).duration();
  // A step up, within the contact window (touchdown_height): the ground under the swing
  // foot is 2 cm higher than where it lifted.
  const double ground = 0.02;
  ASSERT_LT(ground, r.ws.touchdown_height);
  double t_lift = r.t, t_down = -1.0;
  Vec3 landed = Vec3::Zero();
  for (int i = 0; i < static_cast<int>(2.0 / kDt) && t_down < 0.0; ++i) {
    const GaitTargets& g = r.step(c, [&](GaitMeasurement& m) {
      if (r.t - t_lift > 0.5 * swing_time && m.feet[l].z() < ground) {
        m.feet[l].z() = ground;
        m.feet_vel[l].setZero();
        m.contact[l] = true;
        landed = m.feet[l];
      }
    });
    if (g.leg[l] == LegState::kStance) t_down = r.t;
  }
  ASSERT_GT(t_down, 0.0) << "no touch-down";
  EXPECT_LT(t_down - t_lift, swing_time) << "ended before its planned end";
  EXPECT_NEAR(r.walk.footholds()[l].z(), ground, 1e-9);
  EXPECT_LT((r.walk.footholds()[l] - landed).norm(), 1e-9);
}

TEST(StaticWalk, ASwingThatFindsNoGroundReachesDownWithinItsLimit) {
  Robot r;
  const GaitCommand c = walk_cmd(0.1, 0.0, 0.0);
  const int leg = until_lift(r, c);
  ASSERT_GE(leg, 0);
  const std::size_t l = static_cast<std::size_t>(leg);
  // A hole: no contact and no ground for this foot.
  double lowest = 1e9;
  bool reached = false;
  for (int i = 0; i < static_cast<int>(2.0 / kDt); ++i) {
    const GaitTargets& g = r.step(c, [&](GaitMeasurement& m) {
      m.feet[l] = r.walk.targets().foot[l];
      m.contact[l] = false;
    });
    reached = reached || g.leg[l] == LegState::kReach;
    lowest = std::min(lowest, g.foot[l].z());
  }
  EXPECT_TRUE(reached);
  EXPECT_GE(r.walk.counters().reaches, 1u);
  EXPECT_LT(lowest, -0.5 * r.ws.reach_depth) << "it reaches down";
  EXPECT_GE(lowest, -r.ws.reach_depth - r.ws.touchdown_depth - 1e-6) << "within reach_depth";
}

TEST(StaticWalk, AStanceFootThatLosesContactIsReplacedAndNoLegLiftsMeanwhile) {
  WalkSettings ws;
  ws.contact_loss_ticks = 10;
  Robot r(ws);
  const GaitCommand c = walk_cmd(0.1, 0.0, 0.0);
  walk_for(r, c, 3.0);
  // RF (1) slides 5 cm away without contact while standing.
  int replacing = 0, swings_during = 0;
  const std::uint64_t swings0 = r.walk.counters().swings;
  for (int i = 0; i < 40; ++i) {
    const GaitTargets& g = r.step(c, [&](GaitMeasurement& m) {
      if (r.walk.targets().leg[1] != LegState::kStance && r.walk.targets().leg[1] != LegState::kReplace) return;
      m.feet[1] = r.walk.footholds()[1] + Vec3(0.05, 0.0, 0.0);
      m.contact[1] = false;
    });
    if (g.leg[1] == LegState::kReplace) ++replacing;
  }
  swings_during = static_cast<int>(r.walk.counters().swings - swings0);
  EXPECT_GE(r.walk.counters().contact_losses, 1u);
  EXPECT_GT(replacing, 0);
  EXPECT_LE(swings_during, 1) << "only a swing already under way";
  // Contact back: the walk goes on.
  const WalkStats s = walk_for(r, c, 6.0);
  EXPECT_GE(s.swings, swings0 + 3);
}

// A push toward the swing leg's corner: the measured capture point falls behind the plan's
// by more than emergency_margin, the swing lands at once, and the landing foot joins the
// stance on contact even while it still moves (a foot landing in a hurry meets the ground
// fast, and bounces or is dragged). A swing that is not landing waits for its foot to rest.
TEST(StaticWalk, APushLandsTheSwingAtOnceAndTheLandingFootIsStanceOnContactWhileMoving) {
  for (const bool push : {true, false}) {
    SCOPED_TRACE(push ? "pushed" : "not pushed");
    Robot r;
    const GaitCommand c = walk_cmd(0.0, 0.0, 0.0001);  // walking in place
    const int leg = until_lift(r, c);
    ASSERT_GE(leg, 0);
    const std::size_t l = static_cast<std::size_t>(leg);
    const Vec3 corner = nominal_feet(r.ws)[l].normalized();
    const double swing_time = r.walk.swing(leg).duration();
    bool landing = false;
    int down_at = -1;
    for (int i = 0; i < static_cast<int>(1.5 / kDt) && down_at < 0; ++i) {
      const GaitTargets& g = r.step(c, [&](GaitMeasurement& m) {
        if (push) m.com_vel += 0.3 * Vec3(corner.x(), corner.y(), 0.0);
        if (m.contact[l]) m.feet_vel[l] = Vec3(0.5, 0.0, 0.0);  // on the ground, sliding
      });
      landing = landing || g.leg[l] == LegState::kLanding;
      if (g.leg[l] == LegState::kStance) down_at = i;
    }
    if (push) {
      EXPECT_TRUE(landing);
      EXPECT_EQ(r.walk.counters().emergency_landings, 1u);
      ASSERT_GE(down_at, 0) << "the landing foot joined the stance";
      EXPECT_LT(down_at * kDt, r.ws.land_time + 0.02);
    } else {
      EXPECT_FALSE(landing);
      EXPECT_EQ(r.walk.counters().emergency_landings, 0u);
      // Only when it has reached down as far as allowed (after the swing's end).
      EXPECT_GT(down_at * kDt, swing_time) << "a sliding foot in a normal swing is not stance yet";
    }
  }
}

// A push: the measured COM (and its velocity) runs ahead of the plan; the swing foot is
// moved by the capture-point error, in its direction, within max_correction.
TEST(StaticWalk, ACapturePointErrorMovesTheSwingFootholdWithinItsLimit) {
  for (double push : {0.3, 2.0}) {  // [m/s] of measured COM velocity beyond the plan
    SCOPED_TRACE(::testing::Message() << "push " << push);
    Robot r;
    const GaitCommand c = walk_cmd(0.0, 0.0, 0.0001);  // walking in place
    const int leg = until_lift(r, c);
    ASSERT_GE(leg, 0);
    const std::size_t l = static_cast<std::size_t>(leg);
    const Vec3 planned = r.walk.swing(leg).target();
    for (int i = 0; i < 10; ++i) r.step(c, [&](GaitMeasurement& m) { m.com_vel.y() += push; });
    const Vec3 moved = r.walk.swing(leg).target() - planned;
    EXPECT_GT(moved.y(), 0.0) << "toward the push";
    EXPECT_LE(std::hypot(moved.x(), moved.y()), r.ws.max_correction + 1e-9);
    (void)l;
  }
}

// Stop and go anywhere in a cycle: the COM target stays continuous, a stop ends standing on
// four feet with the COM over them, a resume walks again.
TEST(StaticWalk, StopAndGoAtAnyTimeOfTheCycleIsContinuous) {
  const WalkSettings ws;
  for (double stop_at = 3.0; stop_at < 3.0 + ws.period; stop_at += ws.period / 7.0) {
    SCOPED_TRACE(::testing::Message() << "stop at " << stop_at);
    Robot r(ws);
    const GaitCommand go = walk_cmd(ws.vx_forward, 0.0, 0.0), stop{};
    WalkStats a = walk_for(r, go, stop_at);
    WalkStats b = walk_for(r, stop, 4.0);
    EXPECT_EQ(r.walk.targets().phase, GaitPhase::kStand);
    EXPECT_EQ(r.walk.targets().stance, kAllStance);
    EXPECT_GT(support_margin(r.walk.footholds(), kAllStance, r.walk.targets().com), 0.1);
    WalkStats c = walk_for(r, go, 4.0);
    EXPECT_LT(std::max({a.max_com_step, b.max_com_step, c.max_com_step}), 0.004);
    EXPECT_LT(std::max({a.max_com_acc, b.max_com_acc, c.max_com_acc}), 3.0);
    EXPECT_GT(c.swings, b.swings);
  }
}

// From an odd stance the first cycle steps in place onto the nominal one; after that, a stop
// and a resume anywhere walk on at once (no second square-up: seen in MuJoCo, a resume after
// a stop two steps after the square-up stepped in place for a whole cycle again).
TEST(StaticWalk, AWalkFromAStanceFarFromNominalStepsInPlaceOnceThenStopAndGoWalksAtOnce) {
  const WalkSettings ws;
  for (double stop_after : {0.5, 1.5, 2.5}) {  // [s] into the walk after the square-up
    SCOPED_TRACE(::testing::Message() << "stop " << stop_after << " s after the square-up");
    Robot r(ws);
    std::array<Vec3, kFeet> feet = nominal_feet(ws);
    feet[0] += Vec3(0.08, 0.03, 0.0);  // LF far off
    r.walk.reset(0.0, feet, Vec3(0.0, 0.0, ws.torso_height), 0.0);
    const GaitCommand go = walk_cmd(0.1, 0.0, 0.0), stop{};
    r.step(go);
    EXPECT_GT(r.walk.start_deviation(), ws.square_up_threshold);
    EXPECT_EQ(r.walk.square_up_slots(), 4);
    int guard = 0;
    while (r.walk.square_up_slots() > 0 && ++guard < 4000) r.step(go);
    ASSERT_EQ(r.walk.square_up_slots(), 0);
    EXPECT_LT(r.walk.footholds()[0].x() - feet[0].x(), -0.05) << "LF stepped onto its nominal foot";
    walk_for(r, go, stop_after);
    walk_for(r, stop, 2.0);
    const Vec3 before = centroid(r.walk.footholds());
    walk_for(r, go, 0.05);
    EXPECT_EQ(r.walk.square_up_slots(), 0) << "a resume walks on";
    walk_for(r, go, 4.0);
    EXPECT_GT(centroid(r.walk.footholds()).x() - before.x(), 0.2) << "advanced after the resume";
    EXPECT_EQ(r.walk.counters().square_ups, 1u);
  }
}

// update() is on the real-time path: every closed-loop branch (holds, early and late
// touch-downs, a lost stance foot, stop and go, the envelope clamp) allocates nothing.
TEST(StaticWalk, UpdateAllocatesNothingOnAnyBranch) {
  WalkSettings ws;
  ws.contact_loss_ticks = 10;
  Robot r(ws);
  std::size_t allocations = 0;
  const auto count = [&](auto&& body) {
    legd::testing::AllocationCounter counter;
    body();
    allocations += counter.allocations();
  };
  const GaitCommand go = walk_cmd(0.1, 0.05, 0.1), far = walk_cmd(1.0, 1.0, 1.0), stop{};
  const Vec3 stuck = centroid(r.walk.footholds());
  count([&] {
    for (int i = 0; i < 800; ++i)  // held: the measured COM does not follow
      r.step(go, [&](GaitMeasurement& m) { m.com = Vec3(stuck.x(), stuck.y(), m.com.z()); });
    for (int i = 0; i < 4000; ++i) {  // walking, the clamp, holes and early ground, a lost foot
      r.step(i % 1000 < 500 ? go : far, [&](GaitMeasurement& m) {
        const int k = i % 1600;
        if (k > 400 && k < 600) m.contact.fill(false);           // no ground anywhere: reach, lose
        if (k > 900 && k < 950) m.com_vel.y() += 1.0;            // a push: re-target, land early
        if (k > 1200 && k < 1300) for (auto& f : m.feet) f.z() = std::max(f.z(), 0.02);  // early ground
      });
    }
    for (int i = 0; i < 800; ++i) r.step(stop);
    for (int i = 0; i < 800; ++i) r.step(go);
  });
  EXPECT_EQ(allocations, 0u);
  EXPECT_GT(r.walk.counters().swings, 4u);
  EXPECT_GT(r.walk.counters().holds, 0u);
  EXPECT_GT(r.walk.counters().clamped_commands, 0u);
}

TEST(StaticWalk, InconsistentSettingsAreRefused) {
  WalkSettings ws;
  ws.min_period = ws.period + 1.0;
  EXPECT_THROW(StaticWalk{ws}, std::invalid_argument);
  ws = WalkSettings{};
  ws.vy = 0.0;
  EXPECT_THROW(StaticWalk{ws}, std::invalid_argument);
}

}  // namespace
}  // namespace legd::locomotion
