// SimRobot behaviour: falling and lying, standing on a joint-impedance hold, IMU
// readings, push and payload, slopes, slip, model error, noise, determinism, no allocation
// in step().

#include "legd/sim/sim_robot.hpp"

#include <cmath>
#include <cstring>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "legd/config/config.hpp"
#include "legd/testing/alloc_counter.hpp"
#include "legd/testing/paths.hpp"

namespace legd::sim {
namespace {

constexpr double kTick = 0.0025;  // 400 Hz
constexpr double kG = 9.81;

SimConfig quiet_config() {
  SimConfig c;
  c.model.urdf = legd::testing::source_path("config/robot/anymal_b.urdf");
  c.sensors = SensorParams::noiseless();
  return c;
}

std::array<JointCommand, kNumJoints> hold(double kp = 200.0, double kd = 4.0) {
  std::array<JointCommand, kNumJoints> c{};
  const auto q0 = nominal_joint_positions();
  for (std::size_t j = 0; j < kNumJoints; ++j) c[j] = {DriveMode::kImpedance, 0.0, q0[j], 0.0, kp, kd};
  return c;
}

std::array<JointCommand, kNumJoints> all(DriveMode mode, double kd = 0.0) {
  std::array<JointCommand, kNumJoints> c{};
  for (auto& j : c) j = {mode, 0.0, 0.0, 0.0, 0.0, kd};
  return c;
}

void run(SimRobot& robot, double seconds) {
  const auto ticks = std::lround(seconds / kTick);
  for (long k = 0; k < ticks; ++k) robot.step(kTick);
}

// Mean over `seconds` of the total vertical ground force (feet and base box).
double mean_vertical_force(SimRobot& robot, double seconds) {
  double sum = 0.0;
  const auto ticks = std::lround(seconds / kTick);
  for (long k = 0; k < ticks; ++k) {
    robot.step(kTick);
    double fz = robot.truth().f_W_base.z() + robot.truth().f_W_legs.z();
    for (const auto& f : robot.truth().f_WF) fz += f.z();
    sum += fz;
  }
  return sum / static_cast<double>(ticks);
}

bool finite(const Truth& t) {
  bool ok = t.p_WB.allFinite() && t.quat_WB.allFinite() && t.v_WB.allFinite() &&
            t.omega_B.allFinite();
  for (std::size_t j = 0; j < kNumJoints; ++j) ok = ok && std::isfinite(t.q[j]) && std::isfinite(t.dq[j]);
  return ok;
}

// Angle between the base's z axis and the world's [rad].
double tilt(const Eigen::Vector4d& q) {
  return std::acos(std::clamp(1.0 - 2.0 * (q[1] * q[1] + q[2] * q[2]), -1.0, 1.0));
}

// R^T v for the rotation of quaternion q (w, x, y, z): a world vector in the body frame.
Eigen::Vector3d to_body(const Eigen::Vector4d& q, const Eigen::Vector3d& v) {
  mjtNum out[3];
  const mjtNum conj[4] = {q[0], -q[1], -q[2], -q[3]};
  mju_rotVecQuat(out, v.data(), conj);
  return {out[0], out[1], out[2]};
}

TEST(SimRobot, StartsStandingWithFeetOnTheGround) {
  SimRobot robot(quiet_config());
  // shared/robot/anymal-b.md: the nominal stance puts the feet about 0.495 m below the base.
  EXPECT_NEAR(robot.standing_height(), 0.495, 0.005);
  EXPECT_DOUBLE_EQ(robot.timestep(), 0.0005);
  const Truth& t = robot.truth();
  EXPECT_NEAR(t.mass, 30.422, 1e-9);
  EXPECT_NEAR(t.p_WB.z(), robot.standing_height(), 1e-12);
  for (std::size_t f = 0; f < kNumFeet; ++f) {
    // Foot frame 0.00775 above the sphere's lowest point, the lowest point on the plane.
    EXPECT_NEAR(t.p_WF[f].z(), 0.031 - 0.02325, 2e-3) << f;
  }
  EXPECT_NEAR(std::abs(t.p_WF[0].x()), 0.46, 0.02);
  EXPECT_NEAR(std::abs(t.p_WF[0].y()), 0.246, 0.005);
}

TEST(SimRobot, WithDrivesOffItFallsAndComesToRest) {
  SimRobot robot(quiet_config());
  robot.set_commands(all(DriveMode::kOff));
  run(robot, 3.0);
  const Truth& t = robot.truth();
  ASSERT_TRUE(finite(t));
  // On its belly: the base box (half height 0.07) on the ground, level within 10 deg
  // (legs folding under the body may prop one side by a few cm).
  EXPECT_TRUE(t.base_contact);
  EXPECT_GT(t.p_WB.z(), robot.lying_height() - 0.005);  // 5 mm: at most contact softness
  EXPECT_LT(t.p_WB.z(), robot.lying_height() + 0.05);
  EXPECT_LT(t.v_WB.norm(), 0.05);
  EXPECT_LT(t.omega_B.norm(), 0.2);
  // The legs rest too: their capsules and feet lie on the ground instead of swinging
  // through it (no joint friction is configured, so nothing else would stop them).
  for (std::size_t j = 0; j < kNumJoints; ++j) EXPECT_LT(std::abs(t.dq[j]), 0.05) << j;
  // At rest everything the ground holds is the weight.
  EXPECT_NEAR(mean_vertical_force(robot, 0.5), t.mass * kG, 0.03 * t.mass * kG);
}

TEST(SimRobot, LyingStateIsAtRest) {
  SimRobot robot(quiet_config());
  robot.reset(robot.lying_state());
  EXPECT_NEAR(robot.lying_height(), 0.07, 1e-12);
  robot.set_commands(all(DriveMode::kDamping, 1.0));
  run(robot, 1.0);
  const Truth& t = robot.truth();
  EXPECT_NEAR(t.p_WB.z(), 0.07, 0.005);
  EXPECT_LT(tilt(t.quat_WB), 2.0 * std::numbers::pi / 180.0);
  EXPECT_TRUE(t.base_contact);
  for (std::size_t j = 0; j < kNumJoints; ++j) EXPECT_LT(std::abs(t.dq[j]), 0.05) << j;
}

TEST(SimRobot, ImpedanceHoldStandsForFiveSeconds) {
  SimRobot robot(quiet_config());
  robot.set_commands(hold());
  const double h0 = robot.standing_height();
  double lowest = h0;
  double highest = 0.0;
  double max_tilt = 0.0;
  for (int k = 0; k < 2000; ++k) {  // 5 s
    robot.step(kTick);
    lowest = std::min(lowest, robot.truth().p_WB.z());
    highest = std::max(highest, robot.truth().p_WB.z());
    max_tilt = std::max(max_tilt, tilt(robot.truth().quat_WB));
  }
  // Joint springs of 200 Nm/rad under ~75 N per foot sag the base by ~3.5 cm (the
  // knee and hip deflect ~0.05 rad each); no gravity feed-forward here.
  EXPECT_GT(lowest, h0 - 0.05);
  EXPECT_LT(highest, h0 + 0.005);
  EXPECT_LT(max_tilt, 1.0 * std::numbers::pi / 180.0);
  const Truth& t = robot.truth();
  for (bool c : t.foot_contact) EXPECT_TRUE(c);
  EXPECT_FALSE(t.base_contact);
  EXPECT_FALSE(t.leg_contact);  // the leg capsules stay clear in a stance
  EXPECT_LT(t.v_WB.norm(), 0.01);
  // Soft contacts (solref 5 ms, solimp 0.9-0.95 over 1 mm): each foot sinks ~1.3 mm
  // into the ground (rubber feet deflect a few mm); 2 mm bounds it.
  for (int g : robot.index().foot_geom) {
    const double bottom = robot.data()->geom_xpos[3 * g + 2] - robot.index().foot_radius;
    EXPECT_LT(bottom, 0.0);
    EXPECT_GT(bottom, -0.002);
  }
  // Standing still: the ground carries the weight, shared equally by symmetry (the COM
  // is 2 mm behind the base origin: within 10 % per foot).
  const double weight = t.mass * kG;
  EXPECT_NEAR(mean_vertical_force(robot, 0.5), weight, 0.01 * weight);
  for (const auto& f : robot.truth().f_WF) EXPECT_NEAR(f.z(), weight / 4.0, 0.1 * weight / 4.0);
  // The measured torques are the applied ones (no noise configured).
  for (std::size_t j = 0; j < kNumJoints; ++j) EXPECT_EQ(robot.sensors().tau[j], t.tau[j]);
}

TEST(SimRobot, ImpedanceHoldWithStanceFeedForwardDoesNotSag) {
  SimRobot robot(quiet_config());
  auto commands = hold();
  const auto tau_ff = robot.stance_feedforward();
  for (std::size_t j = 0; j < kNumJoints; ++j) commands[j].tau_ff = tau_ff[j];
  // Knees carry the most: ~75 N at a ~0.2 m lever, well under the 40 Nm limit.
  EXPECT_GT(std::abs(tau_ff[2]), 5.0);
  EXPECT_LT(std::abs(tau_ff[2]), 30.0);
  robot.set_commands(commands);
  run(robot, 3.0);
  // What remains is the contact softness (~1.3 mm) and the 2 mm COM offset's tilt.
  EXPECT_NEAR(robot.truth().p_WB.z(), robot.standing_height(), 0.003);
  for (std::size_t j = 0; j < kNumJoints; ++j)
    EXPECT_NEAR(robot.truth().q[j], nominal_joint_positions()[j], 0.01) << j;
}

TEST(SimRobot, FreezeHoldsThePositionWhenEntered) {
  SimConfig c = quiet_config();
  for (auto& d : c.drives) {
    d.freeze_kp = 200.0;
    d.freeze_kd = 4.0;
  }
  SimRobot robot(c);
  robot.set_commands(hold());
  run(robot, 1.0);
  const auto q_entry = robot.truth().q;
  const double h_entry = robot.truth().p_WB.z();
  robot.set_commands(all(DriveMode::kFreeze));
  run(robot, 2.0);
  // Freeze holds the position, not the torque: the springs start relaxed at q_entry and
  // the legs deflect once more by the hold's sag (~0.07 rad at the knee, ~3.5 cm).
  for (std::size_t j = 0; j < kNumJoints; ++j) {
    EXPECT_DOUBLE_EQ(robot.drive(j).frozen_position(), q_entry[j]);
    EXPECT_NEAR(robot.truth().q[j], q_entry[j], 0.1) << j;
  }
  EXPECT_GT(robot.truth().p_WB.z(), h_entry - 0.05);
  EXPECT_LT(robot.truth().v_WB.norm(), 0.01);
}

// Knee speed after 0.2 s of free fall, drives off, knee started at 5 rad/s.
double knee_speed_after_spin(double damping, double frictionloss) {
  SimConfig c = quiet_config();
  for (auto& d : c.drives) {
    d.joint_damping = damping;
    d.joint_frictionloss = frictionloss;
  }
  SimRobot robot(c);
  InitialState s = robot.standing_state();
  s.p_WB.z() = 10.0;
  s.dq[2] = 5.0;  // LF_KFE
  robot.reset(s);
  run(robot, 0.2);
  EXPECT_EQ(robot.sensors().tau[2], 0.0);  // friction is not the drive's torque
  return std::abs(robot.truth().dq[2]);
}

TEST(SimRobot, JointDampingAndFrictionSlowTheJoints) {
  // Frictionless, the knee keeps spinning relative to the thigh (momentum is shared
  // with the rest of the floating robot, so it slows a little, not to rest).
  EXPECT_GT(knee_speed_after_spin(0.0, 0.0), 3.0);
  // 1 Nm s/rad on a shank of ~0.01 kg m^2: a ~10 ms time constant.
  EXPECT_LT(knee_speed_after_spin(1.0, 0.0), 0.05);
  // 1 Nm of Coulomb friction stops it within ~50 ms.
  EXPECT_LT(knee_speed_after_spin(0.0, 1.0), 0.05);
}

TEST(SimRobot, ImuAtRestReadsGravityAndNoRate) {
  SimRobot robot(quiet_config());
  robot.set_commands(hold());
  run(robot, 2.0);
  const Sensors& s = robot.sensors();
  const Truth& t = robot.truth();
  // Level within the hold's tilt (< 1 deg): z reads +g, x and y the tilt's share.
  EXPECT_NEAR(s.accel_I.z(), kG, 0.01);
  EXPECT_NEAR(s.accel_I.head<2>().norm(), 0.0, kG * 0.02);
  EXPECT_NEAR(s.omega_I.norm(), 0.0, 1e-3);
  // The IMU sits at the base origin with the base's axes.
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(s.quat_WI[k], t.quat_WB[k], 1e-9);
  const Eigen::Vector3d expected = to_body(t.quat_WB, Eigen::Vector3d(0.0, 0.0, kG));
  EXPECT_NEAR((s.accel_I - expected).norm(), 0.0, 0.02);
}

TEST(SimRobot, ImuOnASlopeReadsGravityInItsFrame) {
  SimConfig c = quiet_config();
  c.model.ground.slope = 0.2;  // rad, about y
  SimRobot robot(c);
  robot.reset(robot.lying_state());
  robot.set_commands(all(DriveMode::kDamping, 1.0));
  run(robot, 1.0);
  const Sensors& s = robot.sensors();
  // Aligned with the plane, pitched by +0.2 about y: g in I = (-g sin 0.2, 0, g cos 0.2).
  EXPECT_NEAR(s.accel_I.x(), -kG * std::sin(0.2), 0.02);
  EXPECT_NEAR(s.accel_I.y(), 0.0, 0.02);
  EXPECT_NEAR(s.accel_I.z(), kG * std::cos(0.2), 0.02);
}

TEST(SimRobot, ImuInFreeFallReadsNoForceAndTheBodyRate) {
  SimRobot robot(quiet_config());
  InitialState s = robot.standing_state();
  s.p_WB.z() = 10.0;
  robot.reset(s);
  run(robot, 0.1);
  // Not rotating, drives off: every point falls at g, the specific force is zero.
  EXPECT_NEAR(robot.sensors().accel_I.norm(), 0.0, 1e-6);
  // Linear velocity in W: falling straight down at g t.
  EXPECT_NEAR(robot.truth().v_WB.z(), -kG * 0.1, 1e-6);
  // Spinning: the gyro reads the base rate in the base frame (the IMU's axes are the
  // base's), which differs from the world-frame rate once the base has turned.
  s.omega_B = Eigen::Vector3d(0.3, -0.2, 1.0);
  robot.reset(s);
  run(robot, 1.0);
  const Truth& t = robot.truth();
  EXPECT_NEAR((robot.sensors().omega_I - t.omega_B).norm(), 0.0, 1e-9);
  EXPECT_GT(t.omega_B.norm(), 0.5);
  EXPECT_GT(tilt(t.quat_WB), 0.1);
  // Once tilted, the same rate in W (R_WB omega_B) differs: the comparison above would
  // catch a gyro reporting the world-frame rate.
  mjtNum w_W[3];
  mju_rotVecQuat(w_W, t.omega_B.data(), t.quat_WB.data());
  EXPECT_GT((Eigen::Vector3d(w_W[0], w_W[1], w_W[2]) - t.omega_B).norm(), 0.05);
  // v_B is v_WB in base coordinates.
  EXPECT_NEAR((t.v_B - to_body(t.quat_WB, t.v_WB)).norm(), 0.0, 1e-12);
  EXPECT_GT((t.v_B - t.v_WB).norm(), 0.1);
}

TEST(SimRobot, PushDownRaisesTheContactForceByThePush) {
  SimRobot robot(quiet_config());
  robot.set_commands(hold());
  run(robot, 2.0);
  const double before = mean_vertical_force(robot, 0.5);
  robot.set_base_wrench(Eigen::Vector3d(0.0, 0.0, -30.0), Eigen::Vector3d::Zero(), 2.0);
  run(robot, 0.5);  // settle
  const double during = mean_vertical_force(robot, 1.0);
  EXPECT_NEAR(during - before, 30.0, 1.0);  // 1 N: residual motion of the sag
  run(robot, 1.0);  // the push ended after 2 s
  EXPECT_NEAR(mean_vertical_force(robot, 0.5), before, 1.0);
}

TEST(SimRobot, PayloadRaisesTheContactForceByItsWeight) {
  SimRobot robot(quiet_config());
  robot.set_commands(hold());
  run(robot, 2.0);
  const double before = mean_vertical_force(robot, 0.5);
  robot.set_payload(10.0, Eigen::Vector3d(0.0, 0.0, 0.1), Eigen::Vector3d(0.02, 0.05, 0.05));
  EXPECT_NEAR(robot.truth().mass, 40.422, 1e-9);
  run(robot, 1.5);
  const double after = mean_vertical_force(robot, 1.0);
  EXPECT_NEAR(after - before, 10.0 * kG, 2.0);
  EXPECT_GT(robot.truth().p_WB.z(), robot.standing_height() - 0.08);  // still standing
  robot.set_payload(0.0);
  EXPECT_NEAR(robot.truth().mass, 30.422, 1e-9);
}

// On a 30 degree slope (about y) with damped drives: the robot collapses within ~0.7 s
// (the base swings ~0.5 m downhill about the feet) and its legs fold for another second;
// then it holds or slides.
struct Slide {
  double displacement;  // [m] downhill, from 2 s to 4 s
  double v1, v3;        // [m/s] downhill velocity at 2 s and 4 s
};

Slide slide(double mu) {
  SimConfig c = quiet_config();
  c.model.ground.slope = 30.0 * std::numbers::pi / 180.0;
  c.model.ground.slope_axis = Eigen::Vector3d::UnitY();
  c.model.ground.friction = mu;
  SimRobot robot(c);
  robot.set_commands(all(DriveMode::kDamping, 2.0));
  // Rotating x_W by +30 deg about y gives the plane's downhill direction.
  const double a = c.model.ground.slope;
  const Eigen::Vector3d downhill(std::cos(a), 0.0, -std::sin(a));
  run(robot, 2.0);
  const Eigen::Vector3d p1 = robot.truth().p_WB;
  const double v1 = robot.truth().v_WB.dot(downhill);
  run(robot, 2.0);
  EXPECT_TRUE(finite(robot.truth()));
  return {(robot.truth().p_WB - p1).dot(downhill), v1, robot.truth().v_WB.dot(downhill)};
}

TEST(SimRobot, SlidesOnASlipperySlopeAndNotOnAGrippyOne) {
  // tan 30 deg = 0.577. mu 1.0 holds: no motion after the collapse.
  const Slide grippy = slide(1.0);
  EXPECT_LT(std::abs(grippy.displacement), 0.002);
  EXPECT_LT(std::abs(grippy.v3), 0.005);
  // mu 0.22 slides at a = g (sin 30 - mu cos 30) = 3.04 m/s^2 (Coulomb friction of the
  // elliptic cone; 5 %: the box chatters a little at speed).
  const Slide slippery = slide(0.22);
  const double a = kG * (0.5 - 0.22 * std::cos(30.0 * std::numbers::pi / 180.0));
  EXPECT_GT(slippery.displacement, 0.5 * 0.9 * a * 4.0);
  EXPECT_NEAR((slippery.v3 - slippery.v1) / 2.0, a, 0.05 * a);
}

// A foot's slip velocity is the sliding of its contact point: none while standing on a
// grippy floor, the sliding speed while the standing robot slides down an icy slope.
TEST(SimRobot, SlipVelocityIsTheSlidingOfTheContactPoint) {
  auto hold_ff = [](const SimRobot& robot) {  // the hold with the static stance torques
    auto c = hold(400.0, 8.0);
    const auto ff = robot.stance_feedforward();
    for (std::size_t j = 0; j < kNumJoints; ++j) c[j].tau_ff = ff[j];
    return c;
  };
  {
    // Without the feed-forward the springs sag and the feet really do slide outward
    // (~2 cm/s while settling): that is slip too.
    SimRobot robot(quiet_config());
    robot.set_commands(hold_ff(robot));
    run(robot, 1.0);
    double worst = 0.0;
    for (int k = 0; k < 400; ++k) {
      robot.step(kTick);
      for (std::size_t f = 0; f < kNumFeet; ++f) {
        ASSERT_TRUE(robot.truth().foot_contact[f]);
        worst = std::max(worst, robot.truth().foot_slip_velocity[f].norm());
      }
    }
    EXPECT_LT(worst, 1e-3);  // [m/s] soft contacts creep, but not measurably
  }
  SimConfig c = quiet_config();
  c.model.ground.slope = 30.0 * std::numbers::pi / 180.0;
  c.model.ground.friction = 0.22;
  SimRobot robot(c);
  robot.set_commands(hold_ff(robot));
  run(robot, 0.3);  // sliding at ~0.9 m/s on four feet (later it chatters)
  const Eigen::Vector3d n(std::sin(c.model.ground.slope), 0.0, std::cos(c.model.ground.slope));
  int feet_down = 0;
  for (std::size_t f = 0; f < kNumFeet; ++f) {
    if (!robot.truth().foot_contact[f]) continue;
    ++feet_down;
    const Eigen::Vector3d& slip = robot.truth().foot_slip_velocity[f];
    EXPECT_NEAR(slip.dot(n), 0.0, 1e-9);  // tangential
    // The rigid stance slides as one body: the feet at the base's speed (10 %).
    EXPECT_GT(robot.truth().v_WB.norm(), 0.5);
    EXPECT_NEAR(slip.norm(), robot.truth().v_WB.norm(), 0.1 * robot.truth().v_WB.norm());
  }
  EXPECT_EQ(feet_down, 4);
  for (std::size_t f = 0; f < kNumFeet; ++f) {
    if (!robot.truth().foot_contact[f]) {
      EXPECT_EQ(robot.truth().foot_slip_velocity[f].norm(), 0.0);
    }
  }
}

// Model error: each body with mass perturbed within its ranges, seeded, and the physics
// carries the perturbed robot; without model error the model is the URDF's.
TEST(SimRobot, ModelErrorPerturbsTheBodiesWithinTheRangesSeeded) {
  SimConfig c = quiet_config();
  SimRobot nominal(c);
  EXPECT_TRUE(nominal.model_error().empty());
  EXPECT_NEAR(nominal.nominal_mass(), 30.422, 1e-3);
  c.model_error = {0.10, 0.02, 0.10, 5};
  SimRobot a(c);
  SimRobot b(c);
  c.model_error.seed = 6;
  SimRobot other(c);
  ASSERT_EQ(a.model_error().size(), 13u);  // base + 12 leg links
  EXPECT_DOUBLE_EQ(a.nominal_mass(), nominal.nominal_mass());
  double mass = 0.0, largest_offset = 0.0, smallest_factor = 2.0, largest_factor = 0.0;
  bool differs = false;
  for (std::size_t i = 0; i < a.model_error().size(); ++i) {
    const BodyError& e = a.model_error()[i];
    const int body = e.body;
    EXPECT_EQ(e.mass_nominal, nominal.model()->body_mass[body]);
    EXPECT_EQ(a.model()->body_mass[body], e.mass);
    EXPECT_EQ(b.model()->body_mass[body], e.mass);  // same seed, same robot
    differs = differs || other.model()->body_mass[body] != e.mass;
    EXPECT_LE(std::abs(e.mass / e.mass_nominal - 1.0), 0.10);
    smallest_factor = std::min(smallest_factor, e.mass / e.mass_nominal);
    largest_factor = std::max(largest_factor, e.mass / e.mass_nominal);
    for (int k = 0; k < 3; ++k) {
      EXPECT_LE(std::abs(e.com_offset[k]), 0.02);
      largest_offset = std::max(largest_offset, std::abs(e.com_offset[k]));
      EXPECT_NEAR(a.model()->body_ipos[3 * body + k] - nominal.model()->body_ipos[3 * body + k],
                  e.com_offset[k], 1e-12);
      EXPECT_NEAR(a.model()->body_inertia[3 * body + k],
                  e.inertia_factor * nominal.model()->body_inertia[3 * body + k], 1e-12);
    }
    EXPECT_LE(std::abs(e.inertia_factor - 1.0), 0.10);
    mass += e.mass;
  }
  EXPECT_TRUE(differs);
  // Spread over the range, not stuck at a point (13 uniform draws).
  EXPECT_LT(smallest_factor, 0.98);
  EXPECT_GT(largest_factor, 1.02);
  EXPECT_GT(largest_offset, 0.01);
  EXPECT_NEAR(a.truth().mass, mass, 1e-9);
  EXPECT_GT(std::abs(a.truth().mass - a.nominal_mass()), 1e-3);
  // Standing on the hold, the ground carries the perturbed weight.
  a.set_commands(hold());
  run(a, 2.0);
  EXPECT_NEAR(mean_vertical_force(a, 0.5), mass * kG, 0.01 * mass * kG);
  c.model_error = {0.95, 0.0, 0.0, 1};
  EXPECT_THROW(SimRobot bad(c), std::invalid_argument);
}

TEST(SimRobot, NoiseHasTheConfiguredSpreadAndQuantisation) {
  SimConfig c = quiet_config();
  c.sensors = SensorParams{};  // the defaults
  c.sensors.imu.gyro_std = 0.01;
  c.sensors.imu.accel_bias = Eigen::Vector3d(0.1, 0.0, 0.0);
  c.drives[0].torque_noise_std = 0.2;
  SimRobot robot(c);
  robot.reset(robot.lying_state());
  robot.set_commands(all(DriveMode::kDamping, 1.0));
  run(robot, 0.5);
  std::vector<double> gyro;
  std::vector<double> tau_err;
  double accel_x = 0.0;
  const int n = 4000;
  for (int k = 0; k < n; ++k) {
    robot.step(kTick);
    const Sensors& s = robot.sensors();
    gyro.push_back(s.omega_I.x() - robot.truth().omega_B.x());
    tau_err.push_back(s.tau[0] - robot.truth().tau[0]);
    accel_x += s.accel_I.x() / n;
    const double steps = s.q[5] / 2e-5;
    ASSERT_NEAR(steps, std::round(steps), 1e-6);
    ASSERT_NEAR(s.q[5], robot.truth().q[5], 1e-4);  // 1e-5 noise + 1e-5 quantum
  }
  auto stddev = [](const std::vector<double>& v) {
    double mean = 0.0, sq = 0.0;
    for (double x : v) mean += x / static_cast<double>(v.size());
    for (double x : v) sq += (x - mean) * (x - mean) / static_cast<double>(v.size() - 1);
    return std::sqrt(sq);
  };
  // 4000 samples: the standard deviation's own spread is ~1.1 %; 5 % is 4.5 sigma.
  EXPECT_NEAR(stddev(gyro), 0.01, 0.0005);
  EXPECT_NEAR(stddev(tau_err), 0.2, 0.01);
  EXPECT_NEAR(accel_x, 0.1, 0.005);  // the bias (the lying robot is level)
}

TEST(SimRobot, SameSeedSameTrajectoryOtherSeedOtherNoise) {
  auto trajectory = [](std::uint64_t seed) {
    SimConfig c = quiet_config();
    c.sensors = SensorParams{};
    c.seed = seed;
    SimRobot robot(c);
    robot.set_commands(hold());
    std::vector<double> out;
    for (int k = 0; k < 400; ++k) {
      if (k == 100) robot.set_base_wrench({5.0, 0.0, -30.0}, {0.0, 1.0, 0.0}, 0.2);
      robot.step(kTick);
      const mjData* d = robot.data();
      out.insert(out.end(), d->qpos, d->qpos + robot.model()->nq);
      out.insert(out.end(), d->qvel, d->qvel + robot.model()->nv);
      const Sensors& s = robot.sensors();
      out.insert(out.end(), s.q.begin(), s.q.end());
      out.insert(out.end(), s.omega_I.data(), s.omega_I.data() + 3);
    }
    return out;
  };
  const auto a = trajectory(7);
  const auto b = trajectory(7);
  const auto c = trajectory(8);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(0, std::memcmp(a.data(), b.data(), a.size() * sizeof(double)));  // bit-identical
  EXPECT_NE(0, std::memcmp(a.data(), c.data(), a.size() * sizeof(double)));
}

TEST(SimRobot, ResetRepeatsARun) {
  SimConfig c = quiet_config();
  c.sensors = SensorParams{};
  SimRobot robot(c);
  robot.set_commands(hold());
  run(robot, 0.5);
  const Truth first = robot.truth();
  const Sensors first_s = robot.sensors();
  robot.reset(robot.standing_state());
  robot.set_commands(hold());
  run(robot, 0.5);
  EXPECT_EQ(robot.truth().p_WB, first.p_WB);
  EXPECT_EQ(robot.sensors().omega_I, first_s.omega_I);
  EXPECT_DOUBLE_EQ(robot.time(), 0.5);
}

TEST(SimRobot, StepDurationsAddUpExactly) {
  SimRobot robot(quiet_config());
  for (int k = 0; k < 300; ++k) robot.step(0.0003);  // 0.6 physics steps each
  EXPECT_NEAR(robot.time(), 0.09, 0.00025 + 1e-12);  // within half a step
  robot.step(0.0);  // ignored
  robot.step(-1.0);
  EXPECT_NEAR(robot.time(), 0.09, 0.00025 + 1e-12);
}

TEST(SimRobot, StepDoesNotAllocate) {
  SimConfig c = quiet_config();
  c.sensors = SensorParams{};
  c.sensors.imu.gyro_bias_walk = 1e-4;
  SimRobot robot(c);
  robot.set_commands(hold());
  run(robot, 0.2);  // first contacts made
  {
    legd::testing::AllocationCounter control;  // the counter sees this binary's mallocs
    std::vector<double> v(16);
    ASSERT_GT(control.allocations(), 0u);
  }
  std::size_t allocations = 0;
  {
    legd::testing::AllocationCounter counter;
    for (int k = 0; k < 400; ++k) {
      if (k == 100) robot.set_base_wrench({0.0, 0.0, -30.0}, {0.0, 0.0, 0.0}, 0.1);
      if (k == 200) robot.set_commands(all(DriveMode::kFreeze));
      robot.step(kTick);
    }
    robot.set_payload(2.0);
    robot.step(kTick);
    allocations = counter.allocations();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_TRUE(finite(robot.truth()));
}

TEST(SimRobot, ConfigFromTheDaemonsYaml) {
  const auto config = legd::config::load_config(legd::testing::source_path("config/legd.yaml"));
  SimConfig c = sim_config_from(config);
  EXPECT_EQ(c.model.joint_order, config.robot.joint_order);
  EXPECT_DOUBLE_EQ(c.drives[3].torque_limit, 40.0);
  SimRobot robot(c);
  EXPECT_EQ(robot.model()->nq, 19);
}

TEST(SimRobot, RejectsANonFiniteResetState) {
  SimRobot robot(quiet_config());
  InitialState s = robot.standing_state();
  s.q[3] = std::nan("");
  EXPECT_THROW(robot.reset(s), std::invalid_argument);
}

}  // namespace
}  // namespace legd::sim
