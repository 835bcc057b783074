// The estimator with the simulated robot (legd::sim, noisy sensors): standing still, the
// base swaying over four planted feet, and a foot lifted and put down again. The motions
// come from joint-impedance set-points computed by inverse kinematics; the estimator sees
// only what the daemon would (encoders, IMU, stance from a schedule or the contact
// detector) and is compared with the simulator's truth. Prints FIGURE lines.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "estimator_test_util.hpp"
#include "legd/estimator/contact_detector.hpp"
#include "legd/estimator/error_stats.hpp"
#include "legd/estimator/state_estimator.hpp"
#include "legd/sim/sim_robot.hpp"

namespace legd::estimator {
namespace {

constexpr double kTick = 0.0025;  // 400 Hz
constexpr double kPi = std::numbers::pi;

/// The foot frame origin's height above the simulator's ground in stance, measured by the
/// standing test (it prints it): the frame is 0.02325 m below the sphere's centre along
/// the shank's z, which is tilted in the stance, and the sphere sinks in ~1.3 mm.
constexpr double kSimFootHeight = 0.008;

EstimatorParams sim_params() {
  EstimatorParams p;
  p.foot_height_in_stance = kSimFootHeight;
  return p;
}

/// Where the body should be relative to its nominal pose over the planted feet, and which
/// feet are lifted (by how much, [m] along z_W).
struct Pose {
  Eigen::Vector3d offset_W = Eigen::Vector3d::Zero();  ///< [m] base origin shift
  double roll = 0.0;                                   ///< [rad] about x_B
  double pitch = 0.0;                                  ///< [rad] about y_B
  std::array<double, kNumLegs> lift{};                 ///< [m]
  /// Scales each leg's share of the weight in the feed-forward (1: a quarter of it).
  std::array<double, kNumLegs> load{1.0, 1.0, 1.0, 1.0};
};

struct Tick {
  double time;
  const sim::Truth& truth;
  const EstimatorOutput& estimate;
  const ContactDetector& detector;
};

class Rig {
 public:
  explicit Rig(EstimatorParams params = sim_params(), std::uint64_t seed = 3)
      : model_(test::anymal()), ik_(model_), estimator_(model_, params), detector_(model_),
        robot_(config(seed)) {
    robot_.reset(robot_.standing_state());
    q_nominal_ = test::nominal_q();
    const auto ff = robot_.stance_feedforward();
    for (std::size_t j = 0; j < kNumJoints; ++j) tau_ff_[j] = ff[j];
    for (std::size_t f = 0; f < kNumLegs; ++f) p_BF_nominal_[f] = ik_.p_BF(q_nominal_, f);
    q_des_ = q_nominal_;
    detector_.set_contact(true);
  }

  static sim::SimConfig config(std::uint64_t seed) {
    sim::SimConfig c;
    c.model.urdf = legd::testing::source_path("config/robot/anymal_b.urdf").string();
    c.seed = seed;  // default sensor noise (docs/simulation.md, "Sensors and noise")
    return c;
  }

  /// Runs `seconds`: the body follows pose(t); stance(t, detector) gives the estimator's
  /// stance input; on_tick sees every tick after the estimator update.
  void run(double seconds, const std::function<Pose(double)>& pose,
           const std::function<std::array<double, kNumLegs>(double, const ContactDetector&)>& stance,
           const std::function<void(const Tick&)>& on_tick) {
    const long ticks = std::lround(seconds / kTick);
    for (long k = 0; k < ticks; ++k) {
      const double t = robot_.time();
      const Pose now = pose(t);
      const Vector12d q_now = setpoints(now);
      const Vector12d q_next = setpoints(pose(t + kTick));
      std::array<sim::JointCommand, sim::kNumJoints> cmd{};
      for (std::size_t j = 0; j < kNumJoints; ++j) {
        const auto i = static_cast<Eigen::Index>(j);
        const double ff = tau_ff_[j] * now.load[j / 3];
        cmd[j] = {sim::DriveMode::kImpedance, ff, q_now[i], (q_next[i] - q_now[i]) / kTick, kKp, kKd};
      }
      robot_.set_commands(cmd);
      robot_.step(kTick);

      const sim::Sensors& s = robot_.sensors();
      EstimatorInput in;
      Vector12d tau;
      for (std::size_t j = 0; j < kNumJoints; ++j) {
        const auto i = static_cast<Eigen::Index>(j);
        in.q[i] = s.q[j];
        in.dq[i] = s.dq[j];
        tau[i] = s.tau[j];
      }
      in.quat_WI = s.quat_WI;
      in.omega_I = s.omega_I;
      in.accel_I = s.accel_I;
      in.dt = kTick;
      detector_.update(in.q, tau, in.quat_WI);  // the IMU frame is the base frame here
      in.stance = stance(robot_.time(), detector_);
      EXPECT_TRUE(estimator_.update(in)) << to_string(estimator_.output().last_rejection);
      on_tick(Tick{robot_.time(), robot_.truth(), estimator_.output(), detector_});
    }
  }

  StateEstimator& estimator() { return estimator_; }
  sim::SimRobot& robot() { return robot_; }

 private:
  static constexpr double kKp = 300.0;  // [Nm/rad]
  static constexpr double kKd = 6.0;    // [Nm s/rad]

  // Joint set-points putting the base at `pose` over the nominal footholds.
  Vector12d setpoints(const Pose& pose) {
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(pose.roll, Eigen::Vector3d::UnitX()) *
                               Eigen::AngleAxisd(pose.pitch, Eigen::Vector3d::UnitY()))
                                  .toRotationMatrix();
    std::array<Eigen::Vector3d, kNumLegs> target;
    for (std::size_t f = 0; f < kNumLegs; ++f) {
      const Eigen::Vector3d foot_W = p_BF_nominal_[f] + Eigen::Vector3d(0.0, 0.0, pose.lift[f]);
      target[f] = R.transpose() * (foot_W - pose.offset_W);
    }
    EXPECT_LT(ik_.solve(q_des_, target), 1e-9);
    return q_des_;
  }

  dynamics::Model model_;
  test::LegIk ik_;
  StateEstimator estimator_;
  ContactDetector detector_;
  sim::SimRobot robot_;
  Vector12d q_nominal_, q_des_;
  std::array<double, kNumJoints> tau_ff_{};
  std::array<Eigen::Vector3d, kNumLegs> p_BF_nominal_{};
};

std::array<double, kNumLegs> all_stance(double, const ContactDetector&) { return {1.0, 1.0, 1.0, 1.0}; }
Pose still(double) { return {}; }
double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

void add(ErrorStats& stats, const Tick& k) {
  stats.add(k.estimate, k.truth.p_WB, k.truth.quat_WB, k.truth.v_B, k.truth.omega_B);
}

TEST(EstimatorSim, StandingStillVelocityIsZeroAndPositionDoesNotDrift) {
  Rig rig;
  ErrorStats stats;
  double foot_height_sum = 0.0;
  long foot_samples = 0;
  Eigen::Vector3d first_error = Eigen::Vector3d::Zero();
  bool first = true;
  rig.run(10.0, still, all_stance, [&](const Tick& k) {
    if (first) first_error = k.estimate.p_WB - k.truth.p_WB;
    first = false;
    if (k.time < 0.5) return;  // the robot settles onto its springs
    add(stats, k);
    for (const auto& p : k.truth.p_WF) foot_height_sum += p.z();
    foot_samples += 4;
    ASSERT_TRUE(k.estimate.valid);
  });
  stats.print_figures(stdout, "stand");
  std::printf("true foot frame height in stance: %.4f m; initial position error (%.4f %.4f %.4f) m\n",
              foot_height_sum / static_cast<double>(foot_samples), first_error.x(), first_error.y(), first_error.z());
  const sim::Truth& t = rig.robot().truth();
  EXPECT_LT(t.v_B.norm(), 0.01);  // the robot really stands still
  EXPECT_LT(stats.velocity_error_rms(), 0.01);
  EXPECT_LT(rig.estimator().output().v_B.norm(), 0.02);
  // reset() without a pose starts at x = y = 0 and the kinematic height; the truth is at
  // the origin too: the whole error is drift plus the initial height error.
  EXPECT_LT(std::abs(first_error.z()), 0.005);
  EXPECT_LT(stats.position_drift(), 0.01);
  EXPECT_LT((rig.estimator().output().p_WB - t.p_WB).norm(), 0.01);
  EXPECT_LT(stats.orientation_error_rms(), 0.005);
}

// The base sways over four planted feet: x, y, z and roll sinusoids of a few cm / degrees.
Pose sway(double t) {
  const double a = smoothstep((t - 0.5) / 1.0);  // ramps in from 0.5 s to 1.5 s
  Pose p;
  p.offset_W = a * Eigen::Vector3d(0.04 * std::sin(2 * kPi * 0.8 * t), 0.04 * std::sin(2 * kPi * 0.5 * t),
                                   0.03 * std::sin(2 * kPi * 1.1 * t));
  p.roll = a * 0.06 * std::sin(2 * kPi * 0.6 * t);
  p.pitch = a * 0.04 * std::sin(2 * kPi * 0.9 * t + 1.0);
  return p;
}

TEST(EstimatorSim, SwayingBaseVelocityMatchesTheTruth) {
  Rig rig;
  rig.estimator().reset(rig.robot().truth().p_WB, rig.robot().truth().v_WB);
  ErrorStats stats;
  long detector_all_four = 0, ticks = 0;
  bool stayed_up = true;
  rig.run(12.0, sway, all_stance, [&](const Tick& k) {
    stayed_up = stayed_up && !k.truth.base_contact && !k.truth.leg_contact;
    if (k.time < 1.5) return;
    add(stats, k);
    ++ticks;
    const auto& c = k.detector.contact();
    detector_all_four += (c[0] && c[1] && c[2] && c[3]) ? 1 : 0;
  });
  stats.print_figures(stdout, "sway");
  EXPECT_TRUE(stayed_up);
  EXPECT_GT(stats.truth_speed_rms(), 0.15);  // it really moved
  EXPECT_LT(stats.velocity_error_rms(), 0.05);
  EXPECT_LT(stats.position_error_rms(), 0.03);
  EXPECT_LT(stats.orientation_error_rms(), 0.005);
  EXPECT_LT(stats.angular_velocity_error_rms(), 0.01);
  // The contact detector agrees that all four feet stay down.
  EXPECT_GT(static_cast<double>(detector_all_four) / static_cast<double>(ticks), 0.99);
}

// Lifting the right front foot: the base first shifts left and back over the triangle of
// the other three feet, RF lifts 6 cm and comes down again, the base shifts back; twice.
// Stance comes from the contact detector alone, so touch-down and lift-off are detected.
constexpr double kCycle = 4.0;  // [s] one shift-lift-lower-return cycle
Pose step_rf(double t) {
  const double c = std::fmod(t, kCycle);
  const double shift = smoothstep((c - 0.2) / 0.8) - smoothstep((c - 3.0) / 0.8);
  Pose p;
  p.offset_W = shift * Eigen::Vector3d(-0.06, 0.07, -0.02);
  const double up = smoothstep((c - 1.2) / 0.4) - smoothstep((c - 2.2) / 0.4);
  p.lift[1] = 0.06 * up;
  // The lifted leg stops pushing; the other three take its share.
  const double unload = smoothstep((c - 1.0) / 0.3) - smoothstep((c - 2.4) / 0.3);
  p.load = {1.0 + unload / 3.0, 1.0 - unload, 1.0 + unload / 3.0, 1.0 + unload / 3.0};
  return p;
}
bool rf_lifted(double t) {  // well inside the lift (set-points >= 4 cm up)
  const double c = std::fmod(t, kCycle);
  return c > 1.45 && c < 2.35;
}

std::array<double, kNumLegs> detected(double, const ContactDetector& d) { return d.stance_probability(); }

TEST(EstimatorSim, LiftingAFootSwitchesItToSwingAndBack) {
  Rig rig;
  rig.estimator().reset(rig.robot().truth().p_WB, rig.robot().truth().v_WB);
  ErrorStats stats;
  bool stayed_up = true;
  long lifted_ticks = 0, rf_detected_swing = 0, rf_truth_air = 0, others_stance = 0;
  double swing_foot_error_max = 0.0;  // [m] estimated vs true RF position relative to the base
  double planted_foot_drift_max = 0.0;  // [m] LF, LH, RH estimated foot positions vs truth
  std::array<Eigen::Vector3d, kNumLegs> foot_offset{};
  rig.run(2 * kCycle, step_rf, detected, [&](const Tick& k) {
    stayed_up = stayed_up && !k.truth.base_contact && !k.truth.leg_contact && k.truth.p_WB.z() > 0.4;
    if (k.time < 0.01) {
      for (std::size_t f = 0; f < kNumLegs; ++f) foot_offset[f] = k.estimate.p_WF[f] - k.truth.p_WF[f];
    }
    add(stats, k);
    for (std::size_t f : {0U, 2U, 3U}) {
      planted_foot_drift_max =
          std::max(planted_foot_drift_max, (k.estimate.p_WF[f] - k.truth.p_WF[f] - foot_offset[f]).norm());
    }
    if (!rf_lifted(k.time)) return;
    ++lifted_ticks;
    rf_truth_air += k.truth.foot_contact[1] ? 0 : 1;
    rf_detected_swing += k.estimate.stance[1] ? 0 : 1;
    others_stance += (k.estimate.stance[0] && k.estimate.stance[2] && k.estimate.stance[3]) ? 1 : 0;
    const Eigen::Vector3d rel_est = k.estimate.p_WF[1] - k.estimate.p_WB;
    const Eigen::Vector3d rel_true = k.truth.p_WF[1] - k.truth.p_WB;
    swing_foot_error_max = std::max(swing_foot_error_max, (rel_est - rel_true).norm());
  });
  stats.print_figures(stdout, "step");
  std::printf("RF lifted %ld ticks: in the air (truth) %ld, swing (estimator) %ld; swing foot error max "
              "%.4f m; planted feet drift max %.4f m\n",
              lifted_ticks, rf_truth_air, rf_detected_swing, swing_foot_error_max, planted_foot_drift_max);
  ASSERT_TRUE(stayed_up);
  ASSERT_GT(lifted_ticks, 600);
  EXPECT_EQ(rf_truth_air, lifted_ticks);       // the foot really was in the air
  EXPECT_EQ(rf_detected_swing, lifted_ticks);  // and the estimator treated it as swing
  EXPECT_EQ(others_stance, lifted_ticks);      // while the other three stood
  EXPECT_LT(swing_foot_error_max, 0.01);       // the swing foot follows its kinematics
  EXPECT_LT(planted_foot_drift_max, 0.02);     // the planted feet stay where they are
  EXPECT_LT(stats.velocity_error_rms(), 0.05);
  EXPECT_LT(stats.position_error_rms(), 0.03);
  // After touch-down every foot is in stance again.
  const auto& stance = rig.estimator().output().stance;
  EXPECT_TRUE(stance[0] && stance[1] && stance[2] && stance[3]);
}

}  // namespace
}  // namespace legd::estimator
