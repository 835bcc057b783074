// Projected inverse dynamics (eq. 3-9, 35) against their definitions on the ANYmal model at
// random states, for four, three and two stance feet.
#include <gtest/gtest.h>

#include "legd/impedance_qp/projection.hpp"
#include "test_util.hpp"

namespace legd::impedance_qp {
namespace {

using test::Vec19;

struct Tick {
  MatK18 Jc;
  VecK drift;
};

Tick stack(const WholeBodyController& c, StanceMask m) {
  Tick t;
  int k = 0;
  for (int f = 0; f < kFeet; ++f) k += in_stance(m, f) ? 3 : 0;
  t.Jc.resize(k, kNv);
  t.drift.resize(k);
  int r = 0;
  for (int f = 0; f < kFeet; ++f) {
    if (!in_stance(m, f)) continue;
    t.Jc.middleRows<3>(r) = c.J_foot(f);
    t.drift.segment<3>(r) = c.foot_drift(f);
    r += 3;
  }
  return t;
}

class Projection : public ::testing::Test {
 protected:
  Projection() : c_(test::anymal(), ControllerSettings{}) {}
  WholeBodyController c_;
  std::mt19937_64 rng_{42};
};

TEST_F(Projection, IsAnOrthogonalProjectorOntoTheNullSpaceOfJc) {
  for (int trial = 0; trial < 50; ++trial) {
    Vec19 q;
    Vec18 v;
    test::random_state(rng_, q, v);
    c_.set_state(q, v);
    for (StanceMask m : test::kMasks) {
      const Tick t = stack(c_, m);
      ProjectedDynamics pd;
      ASSERT_TRUE(pd.compute(c_.M(), t.Jc, t.drift));
      const Mat18& P = pd.P();
      EXPECT_LT((P * P - P).norm(), 1e-12) << "P P = P";
      EXPECT_LT((P - P.transpose()).norm(), 1e-12) << "P = P'";
      EXPECT_LT((P * t.Jc.transpose()).norm(), 1e-12) << "P Jc' = 0";
      EXPECT_LT((t.Jc * P).norm(), 1e-12) << "Jc P = 0";
      // rank P = nv - k
      EXPECT_NEAR(P.trace(), kNv - t.Jc.rows(), 1e-9);
      // Mc invertible: Mc^-1 Mc = I, and well conditioned against M.
      Eigen::JacobiSVD<Mat18> svd(pd.Mc());
      const auto& s = svd.singularValues();
      EXPECT_GT(s[kNv - 1], 1e-6) << "Mc singular";
      EXPECT_LT(s[0] / s[kNv - 1], 1e8);
      const Mat18 McInvP = pd.Mc().fullPivLu().solve(P);
      EXPECT_LT((McInvP - pd.Mc_inv_P()).norm(), 1e-9 * (1.0 + McInvP.norm()));
    }
  }
}

TEST_F(Projection, DynamicsOfEq7AndContactForcesOfEq35MatchTheConstrainedDynamics) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    Vec19 q;
    Vec18 v;
    test::random_state(rng_, q, v);
    c_.set_state(q, v);
    for (StanceMask m : test::kMasks) {
      const Tick t = stack(c_, m);
      ProjectedDynamics pd;
      ASSERT_TRUE(pd.compute(c_.M(), t.Jc, t.drift));
      Vec12 tau;
      for (int i = 0; i < kNj; ++i) tau[i] = 30.0 * u(rng_);
      Vec18 Btau = Vec18::Zero();
      Btau.tail<kNj>() = tau;
      Vec18 qdd;
      Eigen::VectorXd lambda;
      test::constrained_dynamics(c_.M(), c_.h(), t.Jc, t.drift, Btau, qdd, lambda);
      // eq. (7): qdd = Mc^-1 (P B tau - P h + Pdot qdot)
      const Vec18 qdd7 = pd.solve_Mc(Vec18(pd.P() * Btau - pd.P() * c_.h() + pd.Pdot_v()));
      EXPECT_LT((qdd7 - qdd).norm(), 1e-8 * (1.0 + qdd.norm())) << "mask " << m;
      // eq. (35): lambda = eta + rho = A tau + rho
      MatK12 A;
      VecK rho;
      pd.contact_force_map(c_.M(), c_.h(), A, rho);
      const VecK lambda35 = A * tau + rho;
      EXPECT_LT((lambda35 - lambda).norm(), 1e-8 * (1.0 + lambda.norm())) << "mask " << m;
      // Pdot qdot = (I - P) qdd (eq. 5, from Jc qdd = -Jcdot qdot)
      EXPECT_LT((pd.Pdot_v() - (Mat18::Identity() - pd.P()) * qdd).norm(), 1e-8 * (1.0 + qdd.norm()));
    }
  }
}

TEST_F(Projection, NoContactIsTheFreeSystem) {
  Vec19 q;
  Vec18 v;
  test::random_state(rng_, q, v);
  c_.set_state(q, v);
  ProjectedDynamics pd;
  MatK18 Jc(0, kNv);
  VecK d(0);
  ASSERT_TRUE(pd.compute(c_.M(), Jc, d));
  EXPECT_LT((pd.P() - Mat18::Identity()).norm(), 1e-15);
  EXPECT_LT((pd.Mc() - c_.M()).norm(), 1e-12);
}

}  // namespace
}  // namespace legd::impedance_qp
