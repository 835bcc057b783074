// Gait-phase triggers, the metric kinds on synthetic runs (a tumble is not travel, slip
// only in contact, n/a versus unavailable), the criteria, the diagnosis, the envelope.

#include "metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "envelope.hpp"
#include "events.hpp"

namespace legd::scenario {
namespace {

constexpr double kDt = 0.0025;

// A walk in a straight line: n ticks at `speed` along the heading `yaw`, the command
// (vx, 0) in the heading frame.
std::vector<Sample> walk(int n, double speed, double yaw, double vx_cmd) {
  std::vector<Sample> s(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    Sample& x = s[static_cast<std::size_t>(k)];
    x.t = (k + 1) * kDt;
    x.p_G = Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0.0) * speed * x.t;
    x.p_G.z() = 0.45;
    x.p = x.p_G;
    x.yaw = yaw;
    x.walk = 1;
    x.cmd_vx = vx_cmd;
    x.update_status = 0;
  }
  return s;
}

Metric metric(std::string kind, double from = 0.0, double to = INFINITY) {
  Metric m;
  m.name = kind;
  m.kind = std::move(kind);
  m.from = from;
  m.to = to;
  return m;
}

RunContext ctx(double end) {
  RunContext c;
  c.plugin = "test_plugin";
  c.end = c.stopped_at = end;
  return c;
}

TEST(FootEvents, LiftOffsAndTouchDownsFromThePlannedContacts) {
  FootEvents ev;
  const std::uint8_t all[4] = {1, 1, 1, 1}, lh_up[4] = {1, 1, 0, 1};
  ev.observe(0.0, lh_up);  // the first call sets the reference only
  EXPECT_TRUE(ev.events(2, FootEvent::kLiftOff).empty());
  ev.observe(1.0, all);
  ev.observe(2.0, lh_up);
  ev.observe(3.0, all);
  ev.observe(4.0, lh_up);
  EXPECT_EQ(ev.events(2, FootEvent::kTouchDown), (std::vector<double>{1.0, 3.0}));
  EXPECT_EQ(ev.events(2, FootEvent::kLiftOff), (std::vector<double>{2.0, 4.0}));
  EXPECT_TRUE(ev.events(0, FootEvent::kLiftOff).empty());
  EXPECT_EQ(*ev.time_of(2, FootEvent::kLiftOff, 2, 0.0), 4.0);
  EXPECT_EQ(*ev.time_of(2, FootEvent::kLiftOff, 1, 2.5), 4.0);  // counted from `after`
  EXPECT_FALSE(ev.time_of(2, FootEvent::kLiftOff, 3, 0.0));
  Trigger t;
  t.foot = 2;
  t.nth = 1;
  t.after = 2.5;
  t.delay = 0.1;
  EXPECT_DOUBLE_EQ(*fire_time(t, ev), 4.1);
  t.event = FootEvent::kTouchDown;
  EXPECT_DOUBLE_EQ(*fire_time(t, ev), 3.1);
  t.nth = 2;
  EXPECT_FALSE(fire_time(t, ev));  // no second touch-down after 2.5 s yet
  Trigger by_time;
  by_time.t = 7.0;
  EXPECT_EQ(*fire_time(by_time, ev), 7.0);
}

TEST(Metrics, ATumbleIsNotTravel) {
  // 4 s at 0.1 m/s, then fallen and rolling 0.5 m further along x.
  auto s = walk(1600, 0.1, 0.0, 0.1);
  for (int k = 0; k < 400; ++k) {
    Sample x = s.back();
    x.t += kDt;
    x.p_G.x() += 0.5 / 400.0;
    x.p = x.p_G;
    x.fallen = kFallBase;
    s.push_back(x);
  }
  const Figure d = compute(
      [] {
        auto m = metric("distance");
        m.along = "x";
        return m;
      }(),
      s, ctx(5.0));
  EXPECT_NEAR(d.value, 0.4 - 0.1 * kDt, 1e-9);
  EXPECT_EQ(d.unit, "m");
  const Figure along = compute(metric("speed_along_command"), s, ctx(5.0));
  EXPECT_NEAR(along.value, (0.4 - 0.1 * kDt) / (5.0 - kDt), 1e-9);
  EXPECT_GT(compute(metric("speed"), s, ctx(5.0)).value, 0.17);  // the old kind counts the roll
  EXPECT_EQ(compute(metric("fall"), s, ctx(5.0)).value, 1.0);
  EXPECT_NEAR(compute(metric("fall_time"), s, ctx(5.0)).value, 4.0025, 1e-9);
  EXPECT_EQ(compute(metric("fall", 0.0, 3.0), s, ctx(5.0)).value, 0.0);
  EXPECT_EQ(compute(metric("fall_time", 0.0, 3.0), s, ctx(5.0)).state, Figure::State::kNotApplicable);
}

TEST(Metrics, SpeedAlongTheCommandedDirection) {
  // Heading 90 deg, command 0.1 forward: the robot goes +y_G at 0.08 m/s.
  const auto s = walk(4000, 0.08, std::numbers::pi / 2, 0.1);
  EXPECT_NEAR(compute(metric("speed_ratio"), s, ctx(10.0)).value, 0.8, 1e-9);
  EXPECT_NEAR(compute(metric("command_speed"), s, ctx(10.0)).value, 0.1, 1e-4);
  auto along_y = metric("distance");
  along_y.along = "y";
  EXPECT_NEAR(compute(along_y, s, ctx(10.0)).value, 0.08 * (10.0 - kDt), 1e-9);
  // Backwards: walking forward against a backward command is negative speed.
  const auto back = walk(4000, 0.08, 0.0, -0.1);
  EXPECT_NEAR(compute(metric("speed_ratio"), back, ctx(10.0)).value, -0.8, 1e-9);
  // No planar command (turning on the spot): the ratio does not apply.
  const auto still = walk(4000, 0.0, 0.0, 0.0);
  const Figure r = compute(metric("speed_ratio"), still, ctx(10.0));
  EXPECT_EQ(r.state, Figure::State::kNotApplicable);
  EXPECT_NE(r.note.find("below 0.01 m/s"), std::string::npos);
}

TEST(Metrics, HeadingDriftAgainstTheCommandedYaw) {
  auto s = walk(12000, 0.1, 0.0, 0.1);  // 30 s
  for (std::size_t k = 0; k < s.size(); ++k) {
    s[k].yaw_cmd = 0.3 * s[k].t;               // commanded 0.3 rad/s
    s[k].yaw = 0.3 * s[k].t - 0.004 * s[k].t;  // turning 0.004 rad/s slower (unwrapped, > 2 pi)
  }
  const double drift_deg = 0.004 * (30.0 - kDt) * 180.0 / std::numbers::pi;
  EXPECT_NEAR(compute(metric("heading_drift"), s, ctx(30.0)).value, drift_deg, 1e-9);
  const Figure rate = compute(metric("heading_drift_rate"), s, ctx(30.0));
  EXPECT_NEAR(rate.value, 0.004 * 60.0 * 180.0 / std::numbers::pi, 1e-9);
  EXPECT_EQ(rate.unit, "deg/min");
}

TEST(Metrics, SlipIsTheSlideOfEachContactInContactOnly) {
  auto s = walk(400, 0.0, 0.0, 0.0);  // 1 s
  const double t = 1.0 - kDt;          // 399 intervals
  for (std::size_t k = 0; k < s.size(); ++k) {
    Sample& x = s[k];
    x.touch = {1, 1, 0, 1};
    // LF slides steadily along x; RF creeps back and forth along y (10 Hz, net ~0); LH
    // "slides" in the air (ignored); RH slides along y, but lifts off for the middle
    // 100 ticks: two contacts.
    x.slip[0] = Eigen::Vector3d(0.01, 0.0, 0.0);
    x.slip[1] = Eigen::Vector3d(0.0, 0.02 * std::cos(2 * std::numbers::pi * 10.0 * x.t), 0.0);
    x.slip[2] = Eigen::Vector3d(0.5, 0.0, 0.0);
    x.slip[3] = Eigen::Vector3d(0.0, -0.004, 0.0);
    if (k >= 150 && k < 250) x.touch[3] = 0;
  }
  auto foot = [&](const char* kind, int f) {
    auto m = metric(kind);
    m.foot = f;
    return compute(m, s, ctx(1.0)).value;
  };
  EXPECT_NEAR(foot("slip", 0), 1e3 * 0.01 * t, 1e-9);
  EXPECT_NEAR(foot("slip_path", 0), 1e3 * 0.01 * t, 1e-9);
  EXPECT_LT(foot("slip", 1), 0.5);                             // the creep's net is ~0
  EXPECT_NEAR(foot("slip_path", 1), 1e3 * 0.02 * 2 / std::numbers::pi * t, 0.3);  // mean |cos| = 2/pi
  EXPECT_EQ(foot("slip", 2), 0.0);                             // in the air
  EXPECT_NEAR(foot("slip", 3), 1e3 * 0.004 * (t - 100 * kDt), 1e-9);  // 299 intervals in contact
  EXPECT_NEAR(compute(metric("slip"), s, ctx(1.0)).value,
              foot("slip", 0) + foot("slip", 1) + foot("slip", 3), 1e-9);
  s.back().fallen = kFallLegs;  // fallen ticks do not count
  EXPECT_NEAR(foot("slip", 0), 1e3 * 0.01 * (t - kDt), 1e-9);
}

TEST(Metrics, StatisticsOfSignals) {
  auto s = walk(5, 0.0, 0.0, 0.0);
  const double ez[5] = {0.001, -0.004, 0.002, 0.003, -0.001};
  for (std::size_t k = 0; k < 5; ++k) {
    s[k].e_p[2] = ez[k];
    s[k].fhat[5] = static_cast<double>(k);
  }
  auto m = metric("max");
  m.of = "e_z";
  EXPECT_NEAR(compute(m, s, ctx(1.0)).value, 3.0, 1e-12);
  m.kind = "min";
  EXPECT_NEAR(compute(m, s, ctx(1.0)).value, -4.0, 1e-12);
  m.kind = "abs_max";
  EXPECT_NEAR(compute(m, s, ctx(1.0)).value, 4.0, 1e-12);
  m.kind = "mean";
  EXPECT_NEAR(compute(m, s, ctx(1.0)).value, 0.2, 1e-12);
  m.kind = "abs_mean";
  EXPECT_NEAR(compute(m, s, ctx(1.0)).value, 2.2, 1e-12);
  m.kind = "rms";
  EXPECT_NEAR(compute(m, s, ctx(1.0)).value, std::sqrt(31.0 / 5.0), 1e-12);
  m.kind = "max";
  m.of = "fhat_yaw";
  EXPECT_EQ(compute(m, s, ctx(1.0)).unit, "Nm");
  EXPECT_EQ(compute(m, s, ctx(1.0)).value, 4.0);
  m.from = 0.006;  // window [0.006, end]: the last three samples
  m.kind = "min";
  EXPECT_EQ(compute(m, s, ctx(1.0)).value, 2.0);
  // K_d,z e_z needs the plugin's torso.kp_z.
  auto kz = metric("kz_ez_mean");
  const Figure missing = compute(kz, s, ctx(1.0));
  EXPECT_EQ(missing.state, Figure::State::kUnavailable);
  EXPECT_NE(missing.note.find("torso.kp_z, which plugin 'test_plugin' does not declare"), std::string::npos);
  RunContext with = ctx(1.0);
  with.kp_z = 1000.0;
  EXPECT_NEAR(compute(kz, s, with).value, 0.2, 1e-12);
  // A window without samples is an error of the scenario.
  EXPECT_EQ(compute(metric("fall", 5.0, 6.0), s, ctx(1.0)).state, Figure::State::kError);
}

TEST(Metrics, StanceLostIsTheShareOfPlannedStanceOffTheGround) {
  auto s = walk(100, 0.0, 0.0, 0.0);
  for (std::size_t k = 0; k < s.size(); ++k) {
    s[k].planned = {1, 1, 0, 1};                  // LH swings
    s[k].touch = {1, k < 30 ? std::uint8_t{0} : std::uint8_t{1}, 1, 1};  // RF off for 30 ticks
  }
  EXPECT_NEAR(compute(metric("stance_lost"), s, ctx(1.0)).value, 100.0 * 30.0 / 300.0, 1e-9);
  auto rf = metric("stance_lost");
  rf.foot = 1;
  EXPECT_NEAR(compute(rf, s, ctx(1.0)).value, 30.0, 1e-9);
  for (auto& x : s) x.planned = {0, 0, 0, 0};
  EXPECT_EQ(compute(metric("stance_lost"), s, ctx(1.0)).state, Figure::State::kNotApplicable);
}

TEST(Metrics, QpFailuresCountFailedSolvesOfAnActiveController) {
  auto s = walk(6, 0.0, 0.0, 0.0);
  s[0].update_status = -1;  // not active yet: not counted
  s[0].qp_status = 5;
  s[1].qp_status = LEGD_QP_NOT_RUN;  // a plugin without a QP
  s[2].qp_status = LEGD_QP_INFEASIBLE;
  s[3].update_status = LEGD_STATUS_FAILED;
  EXPECT_EQ(compute(metric("qp_failures"), s, ctx(1.0)).value, 2.0);
}

TEST(Metrics, AWindowAfterAStoppedRunIsNotApplicable) {
  const auto s = walk(400, 0.1, 0.0, 0.1);
  RunContext c = ctx(10.0);
  c.stopped_at = 1.0;
  const Figure f = compute(metric("speed_ratio", 5.0), s, c);
  EXPECT_EQ(f.state, Figure::State::kNotApplicable);
  EXPECT_NE(f.note.find("the run ended at 1 s"), std::string::npos);
}

TEST(Criteria, VerdictLinesAndTargetsFromOtherMetrics) {
  Scenario sc;
  sc.criteria = {
      {"a", 0.8, 1.2, {}, {}, ""}, {"b", {}, {}, {}, 0.1, "w"}, {"c", {}, 0.0, {}, {}, ""}, {"d", {}, 1.0, {}, {}, ""}};
  auto fig = [](double v, const char* unit) {
    Figure f;
    f.value = v;
    f.unit = unit;
    return f;
  };
  Figure na;
  na.state = Figure::State::kNotApplicable;
  na.note = "no fall";
  Figure unavailable;
  unavailable.state = Figure::State::kUnavailable;
  unavailable.note = "needs torso.kp_z";
  std::vector<NamedFigure> figs = {
      {"a", fig(0.62, "ratio")}, {"b", fig(-80.0, "N")}, {"w", fig(-98.1, "N")}, {"c", na}, {"d", unavailable}};
  const Verdict v = judge(sc, figs);
  EXPECT_FALSE(v.pass);
  ASSERT_EQ(v.failures.size(), 3u);
  EXPECT_EQ(v.failures[0], "a = 0.62 ratio < min 0.8 (by 0.18)");
  EXPECT_EQ(v.failures[1], "b = -80 N not within 9.81 of -98.1 (w) (off by 18.1)");
  EXPECT_EQ(v.failures[2], "d: cannot be computed: needs torso.kp_z");
  ASSERT_EQ(v.notes.size(), 1u);
  EXPECT_EQ(v.notes[0], "c: n/a (no fall), its criterion not applied");
  figs[0].figure.value = 1.0;
  figs[1].figure.value = -95.0;
  sc.criteria.pop_back();
  EXPECT_TRUE(judge(sc, figs).pass);
  // A full-only criterion is not judged in a short run.
  sc.criteria[0].full_only = true;
  figs[0].figure.value = 0.5;
  EXPECT_FALSE(judge(sc, figs).pass);
  const Verdict brief = judge(sc, figs, true);
  EXPECT_TRUE(brief.pass);
  EXPECT_EQ(brief.notes.front(), "a: its criterion is judged in the full run only");
}

TEST(Diagnosis, TheStoryOfAFallInTimeOrder) {
  auto s = walk(800, 0.1, 0.0, 0.1);  // 2 s
  for (auto& x : s) x.planned = x.touch = {1, 1, 1, 1};
  for (std::size_t k = 399; k < 800; ++k) s[k].touch[3] = 0;  // RH off from 1.0 s
  s[299].e_p[2] = 0.035;   // the rise before the trouble
  s[650].e_p[2] = -0.300;  // the collapse, not reported
  for (std::size_t k = 599; k < 800; ++k) s[k].qp_status = LEGD_QP_INFEASIBLE;
  s[699].fallen = kFallBase | kFallLegs;
  s[699].planned = {1, 1, 0, 1};
  for (std::size_t k = 199; k < 240; ++k) s[k].push = Eigen::Vector3d(0, 60, 0);
  EXPECT_EQ(diagnose(s),
            "pushed (0, 60, 0) N from 0.500 to 0.600 s; e_z +35.0 mm at 0.750 s (largest in the second before); "
            "planned-stance RH off the ground from 1.000 s; "
            "QP/update failed first at 1.500 s (qp_status 1, update 0); fell at 1.750 s (base and thigh/shank on the "
            "ground; planned stance LF RF RH)");
  EXPECT_EQ(diagnose(walk(10, 0.1, 0.0, 0.1)), "");
}

TEST(Envelope, ClampKeepsTheDirection) {
  const Envelope e{0.25, 0.15, 0.15, 0.6};
  double n = 0.0;
  Command c = clamp(e, {0.1, 0.05, 0.2}, n);  // inside
  EXPECT_LT(n, 1.0);
  EXPECT_EQ(c.vx, 0.1);
  c = clamp(e, {0.5, 0.0, 0.0}, n);
  EXPECT_DOUBLE_EQ(n, 2.0);
  EXPECT_DOUBLE_EQ(c.vx, 0.25);
  c = clamp(e, {-0.3, 0.3, 1.2}, n);  // backward limit 0.15: n = sqrt(4 + 4 + 4)
  EXPECT_DOUBLE_EQ(n, std::sqrt(12.0));
  EXPECT_DOUBLE_EQ(c.vx / c.vy, -1.0);
  EXPECT_DOUBLE_EQ(c.yaw_rate / c.vy, 4.0);
  EXPECT_NEAR(std::pow(c.vx / 0.15, 2) + std::pow(c.vy / 0.15, 2) + std::pow(c.yaw_rate / 0.6, 2), 1.0, 1e-12);
}

}  // namespace
}  // namespace legd::scenario
