// integrate / difference on the configuration manifold.
#include <gtest/gtest.h>

#include "legd/dynamics/configuration.hpp"
#include "legd/dynamics/kinematics.hpp"
#include "test_models.hpp"

namespace legd::dynamics {
namespace {

TEST(Configuration, DifferenceInvertsIntegrate) {
  const Model m = model_from_urdf_file(test::fixture("quadruped.urdf"));
  std::mt19937 rng(12);
  Eigen::VectorXd q, v, q1(m.nq), v1(m.nv), q2(m.nq);
  double worst_small = 0, worst_large = 0, worst_q = 0;
  for (int s = 0; s < 500; ++s) {
    test::random_state(m, rng, q, v);
    const double dt = s % 2 == 0 ? 1e-7 : 0.5;  // Taylor branch and closed-form branch
    integrate(m, q, v, dt, q1);
    difference(m, q, q1, v1);
    // (at dt = 1e-7 the representable change of q limits the relative error to ~1e-9)
    double& worst = s % 2 == 0 ? worst_small : worst_large;
    worst = std::max(worst, (v1 - dt * v).norm() / (dt * v.norm()));
    integrate(m, q, v1, 1.0, q2);
    worst_q = std::max(worst_q, (q2 - q1).norm());
    EXPECT_NEAR(q1.segment<4>(3).norm(), 1.0, 1e-15);
  }
  EXPECT_LT(worst_small, 1e-8);
  EXPECT_LT(worst_large, 1e-12);
  EXPECT_LT(worst_q, 1e-12);
}

TEST(Configuration, QuaternionSignDoesNotMatter) {
  const Model m = model_from_urdf_file(test::fixture("quadruped.urdf"));
  std::mt19937 rng(13);
  Eigen::VectorXd q, v, d1(m.nv);
  test::random_state(m, rng, q, v);
  Eigen::VectorXd qn = q;
  qn.segment<4>(3) *= -1.0;
  difference(m, q, qn, d1);
  EXPECT_LT(d1.norm(), 1e-15);
}

TEST(Configuration, IntegrateFollowsAConstantBodyTwist) {
  // Integrating in two halves equals integrating once (a one-parameter subgroup), and the
  // base moves along its own body axes: a pure v_B = e_x moves the base along R_WB e_x.
  const Model m = model_from_urdf_file(test::fixture("quadruped.urdf"));
  std::mt19937 rng(14);
  Eigen::VectorXd q, v, qa(m.nq), qb(m.nq);
  test::random_state(m, rng, q, v);
  integrate(m, q, v, 0.3, qa);
  integrate(m, q, v, 0.15, qb);
  integrate(m, qb, v, 0.15, qb);  // aliasing allowed
  EXPECT_LT((qa - qb).norm(), 1e-13);
  Eigen::VectorXd vx = Eigen::VectorXd::Zero(m.nv);
  vx[0] = 1.0;
  integrate(m, q, vx, 0.2, qa);
  const Eigen::Matrix3d R = Eigen::Quaterniond(q[3], q[4], q[5], q[6]).toRotationMatrix();
  EXPECT_LT((qa.head<3>() - q.head<3>() - 0.2 * R.col(0)).norm(), 1e-15);
  EXPECT_LT((qa.segment<4>(3) - q.segment<4>(3)).norm(), 1e-15);
}

TEST(Configuration, NeutralAndNormalize) {
  const Model m = model_from_urdf_file(test::fixture("quadruped.urdf"));
  Eigen::VectorXd q = neutral(m);
  EXPECT_EQ(q[3], 1.0);
  EXPECT_EQ(q.norm(), 1.0);
  q.segment<4>(3) << 2.0, 0.0, 0.0, 0.0;
  normalize(m, q);
  EXPECT_EQ(q[3], 1.0);
}

}  // namespace
}  // namespace legd::dynamics
