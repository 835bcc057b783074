// The QP of eq. (37)/(38): friction-pyramid rows, the unconstrained case reproduces eq. (25)
// (tau = (P B)^+ tau_m up to the documented regularisation), and active constraints hold.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include "legd/impedance_qp/contact_qp.hpp"
#include "test_util.hpp"

namespace legd::impedance_qp {
namespace {

using test::Vec19;

TEST(FrictionRows, InsideTheConeSatisfiesOutsideViolates) {
  for (const Vec3& n_raw : {Vec3(0, 0, 1), Vec3(0.5, 0.0, 0.866), Vec3(-0.2, 0.3, 0.9)}) {
    const Vec3 n = n_raw.normalized();
    Vec3 t1, t2;
    tangent_basis(n, t1, t2);
    EXPECT_NEAR(t1.dot(n), 0.0, 1e-12);
    EXPECT_NEAR(t2.dot(n), 0.0, 1e-12);
    EXPECT_LT((t1.cross(t2) - n).norm(), 1e-12);
    const double mu = 0.5, f_min = 10.0;
    Eigen::Matrix<double, 5, 3> C;
    Eigen::Matrix<double, 5, 1> lower;
    friction_rows(mu, n, t1, t2, f_min, C, lower);
    const auto ok = [&](const Vec3& f) { return ((C * f - lower).array() >= 0.0).all(); };
    EXPECT_TRUE(ok(100.0 * n));
    EXPECT_TRUE(ok(100.0 * n + 40.0 * t1 - 30.0 * t2));   // |t1|, |t2| < mu n
    EXPECT_FALSE(ok(100.0 * n + 60.0 * t1));              // beyond mu along t1
    EXPECT_FALSE(ok(100.0 * n - 55.0 * t2));              // beyond mu along -t2
    EXPECT_FALSE(ok(5.0 * n));                            // below the minimum normal force
    EXPECT_FALSE(ok(-100.0 * n));                         // pulling
    // The pyramid with edges mu / sqrt(2) lies inside the cone.
    friction_rows(mu / std::sqrt(2.0), n, t1, t2, f_min, C, lower);
    EXPECT_TRUE(ok(100.0 * n + 35.0 * t1 + 35.0 * t2));   // |t| = 49.5 < 50: inside both
    EXPECT_FALSE(ok(100.0 * n + 40.0 * t1));              // inside the cone, outside the pyramid
    // With a reserve the pyramid's apex is at n . lambda = reserve: a foot at the least
    // normal force may carry no tangential force, a loaded one mu (f_n - reserve).
    friction_rows(mu, n, t1, t2, f_min, C, lower, f_min);
    EXPECT_TRUE(ok((f_min + 1e-9) * n));
    EXPECT_FALSE(ok(f_min * n + 0.5 * t1));
    EXPECT_TRUE(ok(100.0 * n + 44.0 * t1));               // 44 < 0.5 (100 - 10)
    EXPECT_FALSE(ok(100.0 * n - 46.0 * t2));              // 46 > 45
  }
}

class Qp : public ::testing::Test {
 protected:
  Qp() : c_(test::anymal(), ControllerSettings{}) {
    q_ = test::stance_q(0.5);
    c_.set_state(q_, Vec18::Zero());
    double z = 0.0;
    for (int f = 0; f < kFeet; ++f) z += c_.p_foot(f).z() / kFeet;
    q_[2] -= z;  // feet on the ground z = 0
    c_.set_state(q_, Vec18::Zero());
  }
  Targets hold() const {
    Targets t;
    t.p_WB = c_.p_torso();
    t.R_WB = c_.R_WB();
    for (int f = 0; f < kFeet; ++f) t.foot[static_cast<std::size_t>(f)] = c_.p_foot(f);
    return t;
  }
  static bool constraints_hold(const ContactQp& qp, const ContactQpResult& r, double tol) {
    const qp::Problem& p = qp.problem();
    Vec12 tau_star = r.tau;  // plain eq. (37): tau* = tau
    const Eigen::VectorXd Ax = p.A_in * tau_star;
    for (int i = 0; i < Ax.size(); ++i)
      if (Ax[i] < p.lb_in[i] - tol || Ax[i] > p.ub_in[i] + tol) return false;
    return ((tau_star - p.lb).array() >= -tol).all() && ((p.ub - tau_star).array() >= -tol).all();
  }
  WholeBodyController c_;
  Vec19 q_;
};

TEST_F(Qp, WithNoConstraintActiveItReproducesTauM) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const bool three = trial % 2 == 1;  // four feet, or LF swinging
    Vec19 q = q_;
    if (three) {
      // At the nominal stance the COM lies on the RF-LH diagonal, the edge of the triangle
      // left when LF lifts. Turn the right legs' HAA inward (feet to +y) so that the COM is
      // inside the triangle, the way the gait's COM shift does it.
      q[7 + 3] = 0.25;
      q[7 + 9] = 0.25;
    }
    c_.set_state(q, Vec18::Zero());
    Targets t = hold();
    t.p_WB += 0.01 * Vec3(u(rng), u(rng), u(rng));
    if (three) {
      t.stance = 0xEu;
      t.foot[0] = c_.p_foot(0) + Vec3(0.0, 0.0, 0.01);
    }
    ASSERT_TRUE(c_.compute_motion_torque(t));
    // The paper's cost alone (tangential_weight 0): the regularised least squares.
    c_.settings().qp.tangential_weight = 0.0;
    const ContactQpResult r = c_.solve_qp();
    ASSERT_EQ(r.status, qp::Status::kOptimal);
    EXPECT_EQ(r.active_count, 0) << std::hex << r.active_bits;
    const Mat18& P = c_.projection().P();
    const double eps = c_.settings().qp.regularization;
    const Mat12 H = P.bottomRightCorner<kNj, kNj>() + eps * Mat12::Identity();
    const Vec12 closed = H.llt().solve(Vec12(c_.tau_m().tail<kNj>()));
    EXPECT_LT((r.tau - closed).norm(), 1e-8 * (1.0 + closed.norm()));
    // ... is eq. (25)'s (P B)^+ tau_m up to the regularisation, and P B tau = tau_m.
    const Vec12 pinv = motion_to_joint_torque(P, c_.tau_m());
    EXPECT_LT((r.tau - pinv).norm(), 1e-2 * (1.0 + pinv.norm()));
    Vec18 Btau = Vec18::Zero();
    Btau.tail<kNj>() = r.tau;
    EXPECT_LT((P * Btau - c_.tau_m()).norm(), 1e-2 * (1.0 + c_.tau_m().norm()));

    // With the internal-force term (default): the same motion-space torque (nothing traded),
    // less tangential contact force.
    c_.settings().qp.tangential_weight = ControllerSettings{}.qp.tangential_weight;
    const ContactQpResult rt = c_.solve_qp();
    ASSERT_EQ(rt.status, qp::Status::kOptimal);
    EXPECT_EQ(rt.active_count, 0) << std::hex << rt.active_bits;
    Vec18 Btau_t = Vec18::Zero();
    Btau_t.tail<kNj>() = rt.tau;
    EXPECT_LT((P * (Btau_t - Btau)).norm(), 1e-6 * (1.0 + c_.tau_m().norm())) << "same motion";
    double tangential = 0.0, tangential_t = 0.0;
    for (int i = 0; i < r.lambda.size() / 3; ++i) {
      tangential += r.lambda.segment<2>(3 * i).squaredNorm();
      tangential_t += rt.lambda.segment<2>(3 * i).squaredNorm();
    }
    EXPECT_LT(tangential_t, tangential) << "fewer tangential forces";
    // Standing still at the target, the contact forces carry the weight.
    if (trial == 0) {
      double fz = 0.0;
      for (int i = 0; i < rt.lambda.size() / 3; ++i) fz += rt.lambda[3 * i + 2];
      EXPECT_NEAR(fz, c_.model().total_mass * 9.81, 0.05 * c_.model().total_mass * 9.81);
      EXPECT_LT(std::sqrt(tangential_t), 0.05 * fz) << "standing: nearly vertical forces";
    }
  }
}

TEST_F(Qp, ActiveFrictionAndTorqueConstraintsHoldAtTheSolution) {
  // A large sideways torso acceleration on low friction: the pyramid must become active.
  c_.settings().qp.mu = 0.1;
  Targets t = hold();
  t.a_WB = Vec3(0.0, 4.0, 0.0);
  ASSERT_TRUE(c_.compute_motion_torque(t));
  const ContactQpResult& r = c_.solve_qp();
  ASSERT_EQ(r.status, qp::Status::kOptimal);
  EXPECT_GT(r.active_count, 0);
  EXPECT_TRUE(constraints_hold(c_.qp(), r, 1e-7));
  EXPECT_GT(r.cost, 1.0) << "the trade-off costs tracking";
  // The forces the QP predicts lie in the pyramid with the minimum normal force.
  for (int i = 0; i < r.lambda.size() / 3; ++i) {
    const Vec3 f = r.lambda.segment<3>(3 * i);
    EXPECT_GE(f.z(), c_.settings().qp.min_normal_force - 1e-6);
    EXPECT_LE(std::abs(f.x()), 0.1 * f.z() + 1e-6);
    EXPECT_LE(std::abs(f.y()), 0.1 * f.z() + 1e-6);
  }
  // Tight torque limits (0.7 of the largest unconstrained torque) become active bounds.
  c_.settings().qp.mu = 0.6;
  ASSERT_TRUE(c_.compute_motion_torque(hold()));
  const double limit = 0.7 * c_.solve_qp().tau.cwiseAbs().maxCoeff();
  c_.settings().qp.torque_limit.setConstant(limit);
  const ContactQpResult& r2 = c_.solve_qp();
  ASSERT_EQ(r2.status, qp::Status::kOptimal);
  EXPECT_LE(r2.tau.cwiseAbs().maxCoeff(), limit + 1e-9);
  EXPECT_NE(r2.active_bits >> 20, 0u) << "a torque bound is active";
}

TEST_F(Qp, TheFootholdHoldMovesInternalForcesOnlyAndIgnoresAShiftOrTurnOfTheStance) {
  ASSERT_TRUE(c_.compute_motion_torque(hold()));
  ContactQpSettings s = c_.settings().qp;
  s.hold_stiffness = 1000.0;
  ContactQp qp(s);
  const MatK18 none(0, kNv);
  const auto solve = [&](const std::array<Vec3, kFeet>& d) {
    qp.set_foot_offsets(d);
    return qp.solve(c_.projection(), c_.M(), c_.h(), kAllStance, c_.tau_m(), none);
  };
  std::array<Vec3, kFeet> zero;
  for (Vec3& z : zero) z.setZero();
  const ContactQpResult r0 = solve(zero);
  ASSERT_EQ(r0.status, qp::Status::kOptimal);
  // LF crept 5 mm outward (+y): its ground force turns toward +y, which drives it back on a
  // creeping contact; the others balance it, and the motion (tracking cost) is the same.
  std::array<Vec3, kFeet> d = zero;
  d[0] = Vec3(0.0, 0.005, 0.0);
  const ContactQpResult r1 = solve(d);
  ASSERT_EQ(r1.status, qp::Status::kOptimal);
  EXPECT_GT(r1.lambda[1] - r0.lambda[1], 1.0);
  Vec3 net = Vec3::Zero();
  for (int i = 0; i < kFeet; ++i) net += r1.lambda.segment<3>(3 * i) - r0.lambda.segment<3>(3 * i);
  EXPECT_LT(net.norm(), 1e-6) << "internal forces only";
  EXPECT_NEAR(r1.cost, r0.cost, 1e-9 * (1.0 + r0.cost));
  // All feet moved alike, or the stance turned about its centroid (what an error of the
  // base estimate looks like): nothing changes.
  Vec3 centre = Vec3::Zero();
  for (int f = 0; f < kFeet; ++f) centre += c_.p_foot(f) / kFeet;
  std::array<Vec3, kFeet> shift = zero, turn = zero;
  for (int f = 0; f < kFeet; ++f) {
    shift[static_cast<std::size_t>(f)] = Vec3(0.01, -0.004, 0.0);
    turn[static_cast<std::size_t>(f)] = Vec3(0.0, 0.0, 0.02).cross(c_.p_foot(f) - centre);
  }
  for (const auto& o : {shift, turn}) {
    const ContactQpResult r = solve(o);
    ASSERT_EQ(r.status, qp::Status::kOptimal);
    EXPECT_LT((r.lambda - r0.lambda).norm(), 1e-6);
  }
}

TEST_F(Qp, SwingNullSpaceVariantKeepsTheConstraintsOnTheFinalTorque) {
  c_.settings().swing_null_space = true;
  c_.settings().qp.mu = 0.15;
  Targets t = hold();
  t.stance = 0xBu;  // LH swinging
  t.foot[2] = c_.p_foot(2) + Vec3(0.05, 0.0, 0.05);
  t.a_WB = Vec3(1.0, 1.0, 0.0);
  ASSERT_TRUE(c_.compute_motion_torque(t));
  const ContactQpResult& r = c_.solve_qp();
  ASSERT_EQ(r.status, qp::Status::kOptimal);
  const VecK lambda = c_.qp().A() * r.tau + c_.qp().rho();
  EXPECT_LT((lambda - r.lambda).norm(), 1e-9 * (1.0 + lambda.norm()));
  for (int i = 0; i < lambda.size() / 3; ++i) {
    const Vec3 f = lambda.segment<3>(3 * i);
    EXPECT_GE(f.z(), c_.settings().qp.min_normal_force - 1e-6);
    EXPECT_LE(std::abs(f.x()), 0.15 * f.z() + 1e-6);
    EXPECT_LE(std::abs(f.y()), 0.15 * f.z() + 1e-6);
  }
  EXPECT_LE(r.tau.cwiseAbs().maxCoeff(), 40.0 + 1e-9);
}

}  // namespace
}  // namespace legd::impedance_qp
