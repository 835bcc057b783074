// generalized_state: the base twist rotated into base axes, the quaternion normalised, and
// every unusable state refused; write_task_errors: desired minus actual, angular velocity
// error in base axes.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <limits>

#include "legd/controller_common/robot_state.hpp"

namespace legd::controller_common {
namespace {

legd_robot_state sample() {
  legd_robot_state s;
  std::memset(&s, 0, sizeof s);
  s.period = 0.0025;
  s.tick = 400;
  s.joint_count = 12;
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()));
  s.base.q_WB[0] = 2.0 * q.w();  // not unit: normalised
  s.base.q_WB[3] = 2.0 * q.z();
  s.base.p_WB[2] = 0.5;
  s.base.v_WB[0] = 1.0;  // world x
  s.base.omega_B[2] = 0.3;
  s.base.valid = 1;
  for (int i = 0; i < 12; ++i) {
    s.q[i] = 0.1 * i;
    s.dq[i] = -0.1 * i;
    s.joint_valid[i] = 1;
  }
  return s;
}

TEST(RobotState, GeneralizedStateInDynamicsConventions) {
  Eigen::Matrix<double, 19, 1> q;
  Eigen::Matrix<double, 18, 1> v;
  const legd_robot_state s = sample();
  ASSERT_TRUE(generalized_state(s, 12, q, v));
  EXPECT_NEAR(q.segment<4>(3).norm(), 1.0, 1e-15);
  EXPECT_NEAR(q[6], std::sin(0.25), 1e-15);
  // v_B = R_WB' v_WB: world x seen from a base turned 0.5 rad about z.
  EXPECT_NEAR(v[0], std::cos(0.5), 1e-15);
  EXPECT_NEAR(v[1], -std::sin(0.5), 1e-15);
  EXPECT_EQ(v[5], 0.3);
  EXPECT_EQ(q[7 + 11], 1.1);
  EXPECT_EQ(v[6 + 11], -1.1);
  EXPECT_DOUBLE_EQ(tick_time(s), 1.0);
}

TEST(RobotState, RefusesUnusableStates) {
  Eigen::Matrix<double, 19, 1> q;
  Eigen::Matrix<double, 18, 1> v;
  auto refused = [&](void (*spoil)(legd_robot_state&)) {
    legd_robot_state s = sample();
    spoil(s);
    return !generalized_state(s, 12, q, v);
  };
  EXPECT_TRUE(refused([](legd_robot_state& s) { s.base.valid = 0; }));
  EXPECT_TRUE(refused([](legd_robot_state& s) { s.joint_valid[4] = 0; }));
  EXPECT_TRUE(refused([](legd_robot_state& s) { s.joint_count = 11; }));
  EXPECT_TRUE(refused([](legd_robot_state& s) { s.period = 0.0; }));
  EXPECT_TRUE(refused([](legd_robot_state& s) { s.base.q_WB[0] = s.base.q_WB[3] = 0.1; }));
  EXPECT_TRUE(refused([](legd_robot_state& s) { s.dq[2] = std::numeric_limits<double>::quiet_NaN(); }));
  EXPECT_TRUE(refused([](legd_robot_state& s) { s.base.v_WB[1] = std::numeric_limits<double>::infinity(); }));
  Eigen::Matrix<double, 18, 1> short_q;
  EXPECT_FALSE(generalized_state(sample(), 12, short_q, v)) << "q of the wrong size";
}

TEST(RobotState, TaskErrorsAreDesiredMinusActual) {
  legd_controller_status st;
  std::memset(&st, 0, sizeof st);
  Eigen::Matrix<double, 6, 1> e, edot;
  e << 0.01, 0.02, 0.03, 0.1, 0.2, 0.3;
  edot << 1, 2, 3, 0.0, 0.0, 0.5;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.5 * M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  std::array<Eigen::Vector3d, 4> feet{};
  feet[1] = Eigen::Vector3d(0.1, 0.0, -0.2);
  write_task_errors(st, e, edot, R, feet, 0xDu);
  EXPECT_EQ(st.torso_position_error[2], -0.03);
  EXPECT_EQ(st.torso_orientation_error[0], -0.1);
  EXPECT_EQ(st.torso_velocity_error[1], -2.0);
  // The angular velocity error -0.5 rad/s about world z, in the axes of a base rolled 90 deg
  // about x: R_WB' (0, 0, -0.5) = (0, -0.5, 0).
  EXPECT_NEAR(st.torso_velocity_error[3 + 1], -0.5, 1e-15);
  EXPECT_EQ(st.swing_foot_error[1][2], 0.2);
  EXPECT_EQ(st.contact[0], 1);
  EXPECT_EQ(st.contact[1], 0);
  EXPECT_EQ(st.contact[3], 1);
}

}  // namespace
}  // namespace legd::controller_common
