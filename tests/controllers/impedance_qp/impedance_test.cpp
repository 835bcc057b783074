// Motion-space Cartesian impedance (eq. 15-18, 24) and the SO(3) error, against their
// definitions: Lambda_c symmetric PD, the closed loop of eq. (18) through the true
// constrained dynamics gives the impedance of eq. (10), the orientation error is a
// rotation vector.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "legd/impedance_qp/contact_qp.hpp"
#include "legd/impedance_qp/impedance.hpp"
#include "test_util.hpp"

namespace legd::impedance_qp {
namespace {

using test::Vec19;

Mat3 exp_so3(const Vec3& w) {
  const double a = w.norm();
  if (a < 1e-15) return Mat3::Identity();
  return Eigen::AngleAxisd(a, w / a).toRotationMatrix();
}

TEST(OrientationError, ZeroAtTheDesiredPoseAndTheRotationVectorOtherwise) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const Mat3 Rd = exp_so3(Vec3(u(rng), u(rng), u(rng)) * 2.0);
    EXPECT_LT(orientation_error(Rd, Rd).norm(), 1e-12);
    // R = exp([w]) Rd (a rotation by w in world axes) has error exactly w, for any angle < pi.
    Vec3 w(u(rng), u(rng), u(rng));
    const double scale = trial < 100 ? 1e-4 : 3.0;  // small rotations, then large ones
    w = w.normalized() * std::abs(u(rng)) * scale;
    const Mat3 R = exp_so3(w) * Rd;
    EXPECT_LT((orientation_error(R, Rd) - w).norm(), 1e-9) << w.transpose();
  }
  // Near pi the axis is still right (up to the sign ambiguity at exactly pi).
  const Vec3 w = Vec3(0.3, -0.5, 0.8).normalized() * (3.14159265358979 - 1e-6);
  EXPECT_LT((orientation_error(exp_so3(w), Mat3::Identity()) - w).norm(), 1e-5);
}

TEST(RobustInverse, ExactWhenWellConditionedFiniteWhenSingular) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Mat6 X;
  for (int i = 0; i < 36; ++i) X.data()[i] = u(rng);
  const Mat6 A = X * X.transpose() + 0.1 * Mat6::Identity();
  EXPECT_LT((robust_inverse<6>(A, 1e-8) * A - Mat6::Identity()).norm(), 1e-8);
  // Rank 3: the robust inverse stays finite, symmetric PSD, and inverts on the range.
  Eigen::Matrix<double, 6, 3> Y;
  for (int i = 0; i < 18; ++i) Y.data()[i] = u(rng);
  const Mat6 S = Y * Y.transpose();
  const Mat6 Si = robust_inverse<6>(S, 1e-6);
  EXPECT_TRUE(Si.allFinite());
  EXPECT_LT((Si - Si.transpose()).norm(), 1e-12);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Mat6>(Si).eigenvalues().minCoeff(), -1e-9);
  EXPECT_LT((S * Si * S - S).norm(), 1e-6 * S.norm());
}

class Impedance : public ::testing::Test {
 protected:
  Impedance() : c_(test::anymal(), settings()) {}
  static ControllerSettings settings() {
    ControllerSettings s;
    s.lambda_damping = 1e-12;
    return s;
  }
  WholeBodyController c_;
  std::mt19937_64 rng_{11};
};

TEST_F(Impedance, LambdaIsSymmetricPositiveDefinite) {
  for (int trial = 0; trial < 50; ++trial) {
    Vec19 q;
    Vec18 v;
    test::random_state(rng_, q, v);
    c_.set_state(q, v);
    for (StanceMask m : {0xFu, 0xEu, 0x7u}) {
      Targets t;
      t.stance = m;
      for (int f = 0; f < kFeet; ++f) t.foot[static_cast<std::size_t>(f)] = c_.p_foot(f);
      ASSERT_TRUE(c_.compute_motion_torque(t));
      const Mat6& L = c_.torso_lambda();
      EXPECT_LT((L - L.transpose()).norm(), 1e-9 * L.norm());
      EXPECT_GT(Eigen::SelfAdjointEigenSolver<Mat6>(L).eigenvalues().minCoeff(), 1e-6);
      // It is the inverse of Jx Mc^-1 P Jx' (Jx: the torso task, COM rows for x, y)..
      const Mat6 inv = c_.J_torso() * c_.projection().Mc_inv_P() * c_.J_torso().transpose();
      EXPECT_LT((L * inv - Mat6::Identity()).norm(), 1e-6);
    }
  }
}

// eq. (18) closes the loop of eq. (10) with Lambda_d = Lambda_c and F_x = 0: through the
// true constrained dynamics (KKT), with the joint torques of eq. (24) tau = (P B)^+ tau_m,
// the torso obeys Lambda_c (xdd - xdd_d) + D edot + K e = 0 (four stance feet: the motion
// space is reachable with joint torques alone).
TEST_F(Impedance, TorsoClosedLoopIsTheDesiredImpedance) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 30; ++trial) {
    Vec19 q;
    Vec18 v;
    test::random_state(rng_, q, v);
    c_.set_state(q, v);
    // Make the feet's velocities consistent with the contact (project v onto N(Jc)).
    Targets t0;
    ASSERT_TRUE(c_.compute_motion_torque(t0));
    v = c_.projection().P() * v;
    c_.set_state(q, v);
    Targets t;
    t.p_WB = c_.p_torso() + 0.02 * Vec3(u(rng_), u(rng_), u(rng_));
    t.R_WB = Eigen::AngleAxisd(0.05, Vec3(u(rng_), u(rng_), 1.0).normalized()).toRotationMatrix() * c_.R_WB();
    t.v_WB = 0.1 * Vec3(u(rng_), u(rng_), u(rng_));
    t.a_WB = Vec3(u(rng_), u(rng_), u(rng_));
    t.dw_WB = Vec3(u(rng_), u(rng_), u(rng_));
    ASSERT_TRUE(c_.compute_motion_torque(t));
    const Vec12 tau = motion_to_joint_torque(c_.projection().P(), c_.tau_m());
    Vec18 Btau = Vec18::Zero();
    Btau.tail<kNj>() = tau;
    EXPECT_LT((c_.projection().P() * Btau - c_.tau_m()).norm(), 1e-6 * (1.0 + c_.tau_m().norm()))
        << "tau_m is reachable with joint torques";
    Vec18 qdd;
    Eigen::VectorXd lambda;
    test::constrained_dynamics(c_.M(), c_.h(), c_.Jc(), c_.Jc_drift(), Btau, qdd, lambda);
    const Vec6 xdd = c_.J_torso() * qdd + c_.torso_drift();
    Vec6 xdd_d;
    xdd_d << t.a_WB, t.dw_WB;
    const Vec6 residual = c_.torso_lambda() * (xdd - xdd_d) +
                          c_.settings().torso_damping.cwiseProduct(c_.torso_error_rate()) +
                          c_.settings().torso_stiffness.cwiseProduct(c_.torso_error());
    EXPECT_LT(residual.norm(), 1e-6 * (1.0 + c_.torso_force().norm())) << residual.transpose();
  }
}

}  // namespace
}  // namespace legd::impedance_qp

#include "legd/dynamics/com.hpp"
#include "legd/dynamics/configuration.hpp"

namespace legd::impedance_qp {
namespace {

// com_task: the torso task's x, y rows are the COM Jacobian's (R_WB M[0:3, :] / m) and its
// drift the COM's acceleration at zero generalized acceleration (R_WB h[0:3] / m + g),
// against legd::dynamics::com_jacobian and a central difference of J_com v along v.
TEST(ComTask, RowsAreTheComJacobianAndItsDrift) {
  WholeBodyController c(test::anymal(), ControllerSettings{});
  dynamics::Data data(c.model());
  std::mt19937_64 rng(7);
  for (int k = 0; k < 20; ++k) {
    Vec19 q;
    Vec18 v;
    test::random_state(rng, q, v);
    c.set_state(q, v);
    const dynamics::Matrix3Xd J = dynamics::com_jacobian(c.model(), data, q);
    EXPECT_LT((c.J_torso().topRows<2>() - J.topRows<2>()).norm(), 1e-9 * (1.0 + J.norm()));
    EXPECT_LT((c.p_torso().head<2>() - data.p_WC.head<2>()).norm(), 1e-12);
    // d/dt (J_com v) at constant v = Jdot v = the drift (with v' = 0).
    const double h = 1e-6;
    Eigen::VectorXd qp(c.model().nq), qm(c.model().nq);
    dynamics::integrate(c.model(), q, v, h, qp);
    dynamics::integrate(c.model(), q, v, -h, qm);
    const Eigen::Vector3d vp = dynamics::com_jacobian(c.model(), data, qp) * v;
    const Eigen::Vector3d vm = dynamics::com_jacobian(c.model(), data, qm) * v;
    const Eigen::Vector3d fd = (vp - vm) / (2.0 * h);
    EXPECT_LT((c.torso_drift().head<2>() - fd.head<2>()).norm(), 1e-5 * (1.0 + fd.norm())) << k;
    EXPECT_NEAR(c.torso_drift()[2], c.base_drift()[2], 1e-12) << "z stays the base's";
  }
}

}  // namespace
}  // namespace legd::impedance_qp
