// The estimator on synthetic inputs: convergence with exact data, refused inputs,
// covariance health over random updates, zero allocation, the contact detector's force.

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "estimator_test_util.hpp"
#include "legd/dynamics/dynamics.hpp"
#include "legd/estimator/contact_detector.hpp"
#include "legd/estimator/error_stats.hpp"
#include "legd/estimator/state_estimator.hpp"
#include "legd/testing/alloc_counter.hpp"

namespace legd::estimator {
namespace {

constexpr double kDt = 0.0025;
const Eigen::Vector3d kGravity(0.0, 0.0, -9.81);

// A base moving with constant world velocity v and constant body angular velocity w over
// feet fixed on flat ground (z = 0): exact joint angles (IK), joint rates, gyro and
// accelerometer. The nominal stance is at the middle of [0, duration], so that the legs
// reach the ground throughout.
class ConstantTwist {
 public:
  ConstantTwist(const dynamics::Model& model, Eigen::Vector3d v_WB, Eigen::Vector3d omega_B,
                double duration = 3.0)
      : ik_(model), v_WB_(std::move(v_WB)), omega_B_(std::move(omega_B)), t_mid_(0.5 * duration) {
    p0_ = Eigen::Vector3d(0.1, -0.2, 0.0);
    R0_ = (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(0.04, Eigen::Vector3d::UnitX()))
              .toRotationMatrix();
    q_ = test::nominal_q();
    q_nominal_ = q_;
    double min_z = 0.0;
    for (std::size_t f = 0; f < kNumLegs; ++f) min_z = std::min(min_z, (R0_ * ik_.p_BF(q_, f)).z());
    p0_.z() = -min_z;  // the lowest foot on the ground
    for (std::size_t f = 0; f < kNumLegs; ++f) {
      p_WF_[f] = p0_ + R0_ * ik_.p_BF(q_, f);
      p_WF_[f].z() = 0.0;
    }
  }

  Eigen::Vector3d p_WB(double t) const { return p0_ + v_WB_ * (t - t_mid_); }
  Eigen::Matrix3d R_WB(double t) const {
    const double angle = omega_B_.norm() * (t - t_mid_);
    if (angle == 0.0) return R0_;
    return R0_ * Eigen::AngleAxisd(angle, omega_B_.normalized()).toRotationMatrix();
  }
  const Eigen::Vector3d& v_WB() const { return v_WB_; }
  const std::array<Eigen::Vector3d, kNumLegs>& p_WF() const { return p_WF_; }

  EstimatorInput input(double t) {
    const Eigen::Matrix3d R = R_WB(t);
    if (t == 0.0) q_ = q_nominal_;  // a fresh start for the IK
    std::array<Eigen::Vector3d, kNumLegs> target;
    for (std::size_t f = 0; f < kNumLegs; ++f) target[f] = R.transpose() * (p_WF_[f] - p_WB(t));
    EXPECT_LT(ik_.solve(q_, target), 1e-10);
    EstimatorInput in;
    in.q = q_;
    for (std::size_t f = 0; f < kNumLegs; ++f) {
      // d/dt p_BF = -w x p_BF - R' v for a foot still in W.
      const Eigen::Vector3d rate = -omega_B_.cross(target[f]) - R.transpose() * v_WB_;
      in.dq.segment<3>(3 * static_cast<Eigen::Index>(f)) = ik_.J_leg(q_, f).partialPivLu().solve(rate);
    }
    in.quat_WI = test::wxyz(Eigen::Quaterniond(R));
    in.omega_I = omega_B_;
    in.accel_I = R.transpose() * (Eigen::Vector3d::Zero() - kGravity);  // no acceleration
    in.stance = {1.0, 1.0, 1.0, 1.0};
    in.dt = kDt;
    return in;
  }

 private:
  test::LegIk ik_;
  Eigen::Vector3d v_WB_, omega_B_, p0_;
  double t_mid_;
  Eigen::Matrix3d R0_;
  Vector12d q_, q_nominal_;
  std::array<Eigen::Vector3d, kNumLegs> p_WF_{};
};

TEST(StateEstimator, ConstantVelocityConvergesToTheTruthWithExactData) {
  const dynamics::Model model = test::anymal();
  ConstantTwist motion(model, Eigen::Vector3d(0.06, -0.03, 0.01), Eigen::Vector3d(0.0, 0.0, 0.05));
  StateEstimator est(model);  // defaults: the flat-ground foot height z = 0 applies
  est.reset(motion.p_WB(0.0), Eigen::Vector3d::Zero());  // velocity wrong by 0.068 m/s
  ASSERT_TRUE(est.update(motion.input(0.0)));
  const double initial_error = (est.output().v_WB - motion.v_WB()).norm();
  EXPECT_GT(initial_error, 0.06);
  double t = 0.0;
  double error_at_half_second = 0.0;
  for (int k = 1; k <= 1200; ++k) {  // 3 s
    t = k * kDt;
    ASSERT_TRUE(est.update(motion.input(t)));
    if (k == 200) error_at_half_second = (est.output().v_WB - motion.v_WB()).norm();
  }
  const EstimatorOutput& out = est.output();
  EXPECT_LT(error_at_half_second, 0.1 * initial_error);  // converges within a fraction of a second
  EXPECT_LT((out.v_WB - motion.v_WB()).norm(), 1e-6);
  EXPECT_LT((out.v_B - motion.R_WB(t).transpose() * motion.v_WB()).norm(), 1e-6);
  EXPECT_LT(Eigen::AngleAxisd(out.R_WB.transpose() * motion.R_WB(t)).angle(), 1e-9);
  EXPECT_LT((out.omega_B - Eigen::Vector3d(0.0, 0.0, 0.05)).norm(), 1e-12);
  // Position: only the initial velocity error's integral before convergence is lost.
  EXPECT_LT((out.p_WB - motion.p_WB(t)).norm(), 0.05);
  // The base-to-foot geometry is exact.
  for (std::size_t f = 0; f < kNumLegs; ++f) {
    EXPECT_LT(((out.p_WF[f] - out.p_WB) - (motion.p_WF()[f] - motion.p_WB(t))).norm(), 1e-6) << f;
  }
  EXPECT_TRUE(out.valid);
  EXPECT_EQ(est.counters().accepted, 1201U);
}

TEST(StateEstimator, StartedOnTheTruthItStaysOnIt) {
  const dynamics::Model model = test::anymal();
  ConstantTwist motion(model, Eigen::Vector3d(-0.04, 0.05, -0.01), Eigen::Vector3d(0.02, 0.0, -0.06));
  StateEstimator est(model);
  est.reset(motion.p_WB(0.0), motion.v_WB());
  double t = 0.0;
  for (int k = 0; k <= 1200; ++k) {
    t = k * kDt;
    ASSERT_TRUE(est.update(motion.input(t)));
  }
  EXPECT_LT((est.output().p_WB - motion.p_WB(t)).norm(), 1e-6);
  EXPECT_LT((est.output().v_WB - motion.v_WB()).norm(), 1e-6);
  for (std::size_t f = 0; f < kNumLegs; ++f) EXPECT_LT((est.output().p_WF[f] - motion.p_WF()[f]).norm(), 1e-6);
}

TEST(StateEstimator, ResetWithoutPoseTakesTheHeightFromTheStanceFeet) {
  const dynamics::Model model = test::anymal();
  ConstantTwist motion(model, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  StateEstimator est(model);
  ASSERT_FALSE(est.initialized());
  ASSERT_TRUE(est.update(motion.input(0.0)));
  ASSERT_TRUE(est.initialized());
  // The truth's lowest foot is at 0; the others within the tilt of 0.04 rad.
  EXPECT_NEAR(est.output().p_WB.z(), motion.p_WB(0.0).z(), 0.02);
  EXPECT_EQ(est.output().p_WB.x(), 0.0);
  EXPECT_EQ(est.output().p_WB.y(), 0.0);
}

// Everything the estimator exposes, to compare before and after a refused input.
struct Snapshot {
  StateVector x;
  StateMatrix P;
  Eigen::Vector3d p_WB, v_WB, v_B, omega_B;
  Eigen::Matrix3d R_WB;
  std::uint64_t updates;
  explicit Snapshot(const StateEstimator& e)
      : x(e.state()), P(e.covariance()), p_WB(e.output().p_WB), v_WB(e.output().v_WB), v_B(e.output().v_B),
        omega_B(e.output().omega_B), R_WB(e.output().R_WB), updates(e.output().updates) {}
  bool operator==(const Snapshot& o) const {
    return x == o.x && P == o.P && p_WB == o.p_WB && v_WB == o.v_WB && v_B == o.v_B && omega_B == o.omega_B &&
           R_WB == o.R_WB && updates == o.updates;
  }
};

TEST(StateEstimator, RefusedInputsLeaveTheEstimateUnchangedAndAreCounted) {
  const dynamics::Model model = test::anymal();
  ConstantTwist motion(model, Eigen::Vector3d(0.05, 0.0, 0.0), Eigen::Vector3d::Zero());
  EstimatorParams params;
  params.max_consecutive_rejections = 100;
  StateEstimator est(model, params);
  for (int k = 0; k < 100; ++k) ASSERT_TRUE(est.update(motion.input(k * kDt)));
  const EstimatorInput good = motion.input(100 * kDt);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();

  struct Case {
    const char* what;
    void (*spoil)(EstimatorInput&, double);
    double value;
    Rejection expected;
  };
  const Case cases[] = {
      {"q NaN", [](EstimatorInput& in, double x) { in.q[4] = x; }, nan, Rejection::kNonFiniteInput},
      {"dq inf", [](EstimatorInput& in, double x) { in.dq[11] = x; }, inf, Rejection::kNonFiniteInput},
      {"quat NaN", [](EstimatorInput& in, double x) { in.quat_WI[2] = x; }, nan, Rejection::kNonFiniteInput},
      {"gyro NaN", [](EstimatorInput& in, double x) { in.omega_I[0] = x; }, nan, Rejection::kNonFiniteInput},
      {"accel NaN", [](EstimatorInput& in, double x) { in.accel_I[2] = x; }, nan, Rejection::kNonFiniteInput},
      {"stance NaN", [](EstimatorInput& in, double x) { in.stance[3] = x; }, nan, Rejection::kNonFiniteInput},
      {"dt NaN", [](EstimatorInput& in, double x) { in.dt = x; }, nan, Rejection::kNonFiniteInput},
      {"dt 0", [](EstimatorInput& in, double x) { in.dt = x; }, 0.0, Rejection::kBadTimeStep},
      {"dt -1", [](EstimatorInput& in, double x) { in.dt = x; }, -1.0, Rejection::kBadTimeStep},
      {"dt 1 s", [](EstimatorInput& in, double x) { in.dt = x; }, 1.0, Rejection::kBadTimeStep},
      {"quat 0", [](EstimatorInput& in, double x) { in.quat_WI.setConstant(x); }, 0.0, Rejection::kBadQuaternion},
      {"quat x2", [](EstimatorInput& in, double x) { in.quat_WI *= x; }, 2.0, Rejection::kBadQuaternion},
      {"stance 1.5", [](EstimatorInput& in, double x) { in.stance[0] = x; }, 1.5, Rejection::kBadStance},
      {"stance -0.1", [](EstimatorInput& in, double x) { in.stance[1] = x; }, -0.1, Rejection::kBadStance},
  };
  std::array<std::uint64_t, kNumRejections> expected_counts{};
  for (const Case& c : cases) {
    const Snapshot before(est);
    EstimatorInput bad = good;
    c.spoil(bad, c.value);
    EXPECT_FALSE(est.update(bad)) << c.what;
    EXPECT_TRUE(Snapshot(est) == before) << c.what;
    EXPECT_EQ(est.output().last_rejection, c.expected) << c.what;
    ++expected_counts[static_cast<std::size_t>(c.expected)];
    EXPECT_EQ(est.counters().rejected, expected_counts) << c.what;
    EXPECT_TRUE(est.output().valid) << c.what;  // within max_consecutive_rejections
  }
  EXPECT_EQ(est.counters().consecutive_rejections, std::size(cases));
  EXPECT_EQ(est.counters().accepted, 100U);
  EXPECT_STREQ(to_string(Rejection::kNonFiniteInput), "non_finite_input");
  // The next good input is taken and clears the streak.
  EXPECT_TRUE(est.update(good));
  EXPECT_EQ(est.output().last_rejection, Rejection::kNone);
  EXPECT_EQ(est.counters().consecutive_rejections, 0U);
  EXPECT_EQ(est.counters().accepted, 101U);
}

TEST(StateEstimator, ConsecutiveRejectionsMakeTheOutputInvalid) {
  const dynamics::Model model = test::anymal();
  ConstantTwist motion(model, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  EstimatorParams params;
  params.max_consecutive_rejections = 3;
  StateEstimator est(model, params);
  EstimatorInput in = motion.input(0.0);
  EXPECT_FALSE(est.output().valid);  // not initialised
  ASSERT_TRUE(est.update(in));
  ASSERT_TRUE(est.update(in));
  EXPECT_TRUE(est.output().valid);
  EstimatorInput bad = in;
  bad.accel_I.x() = std::numeric_limits<double>::quiet_NaN();
  for (int k = 0; k < 3; ++k) {
    EXPECT_FALSE(est.update(bad));
    EXPECT_TRUE(est.output().valid) << k;
  }
  EXPECT_FALSE(est.update(bad));
  EXPECT_FALSE(est.output().valid);
  EXPECT_TRUE(est.update(in));
  EXPECT_TRUE(est.output().valid);
}

// Random inputs (poses, rates, accelerations, stance patterns, time steps): after every
// update P is exactly symmetric and positive definite, and the state finite.
TEST(StateEstimator, CovarianceStaysSymmetricPositiveDefiniteOverRandomUpdates) {
  const dynamics::Model model = test::anymal();
  StateEstimator est(model);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> pattern(0, 4);
  const Vector12d q0 = test::nominal_q();
  const double stance_levels[] = {0.0, 0.3, 0.6, 0.9, 1.0};
  double min_eigenvalue = std::numeric_limits<double>::infinity();
  double max_condition = 0.0;
  int stretches_without_stance = 0;
  std::array<double, kNumLegs> stance{1.0, 1.0, 1.0, 1.0};
  for (int k = 0; k < 10000; ++k) {
    EstimatorInput in;
    for (int j = 0; j < 12; ++j) {
      in.q[j] = q0[j] + 0.4 * u(rng);
      in.dq[j] = 3.0 * u(rng);
    }
    in.quat_WI = Eigen::Vector4d(1.0 + 0.3 * u(rng), 0.3 * u(rng), 0.3 * u(rng), u(rng)).normalized();
    in.omega_I = Eigen::Vector3d(u(rng), u(rng), u(rng));
    in.accel_I = Eigen::Vector3d(5 * u(rng), 5 * u(rng), 9.81 + 5 * u(rng));
    if (k % 50 == 0) {  // a new contact pattern every 50 ticks; sometimes a flight phase
      for (auto& s : stance) s = stance_levels[pattern(rng)];
      if (k % 1000 == 500) stance = {0.0, 0.0, 0.0, 0.0};
      if (stance == std::array<double, kNumLegs>{0.0, 0.0, 0.0, 0.0}) ++stretches_without_stance;
    }
    in.stance = stance;
    in.dt = 0.001 + 0.009 * 0.5 * (u(rng) + 1.0);
    ASSERT_TRUE(est.update(in)) << k << " " << to_string(est.output().last_rejection);
    const StateMatrix& P = est.covariance();
    ASSERT_TRUE(P.allFinite()) << k;
    ASSERT_TRUE(est.state().allFinite()) << k;
    ASSERT_EQ((P - P.transpose()).cwiseAbs().maxCoeff(), 0.0) << k;
    const Eigen::SelfAdjointEigenSolver<StateMatrix> eig(P, Eigen::EigenvaluesOnly);
    ASSERT_GT(eig.eigenvalues().minCoeff(), 0.0) << k;
    min_eigenvalue = std::min(min_eigenvalue, eig.eigenvalues().minCoeff());
    max_condition = std::max(max_condition, eig.eigenvalues().maxCoeff() / eig.eigenvalues().minCoeff());
    ASSERT_LE(P.diagonal().maxCoeff(), est.params().max_variance * (1 + 1e-12)) << k;
  }
  EXPECT_GE(stretches_without_stance, 10);  // flight phases were exercised
  std::printf("random updates: min eigenvalue of P %.3g, max condition number %.3g\n", min_eigenvalue,
              max_condition);
}

TEST(StateEstimator, UpdateAllocatesNothing) {
  const dynamics::Model model = test::anymal();
  ConstantTwist motion(model, Eigen::Vector3d(0.05, 0.03, 0.0), Eigen::Vector3d(0.0, 0.0, 0.05), 1.0);
  std::vector<EstimatorInput> inputs;
  for (int k = 0; k < 400; ++k) inputs.push_back(motion.input(k * kDt));
  inputs[100].accel_I.x() = std::numeric_limits<double>::quiet_NaN();  // a rejection too
  for (int k = 200; k < 300; ++k) inputs[static_cast<std::size_t>(k)].stance[k % 4] = 0.2;  // swing
  StateEstimator est(model);
  ContactDetector detector(model);
  ErrorStats stats;
  const Vector12d tau = Vector12d::Constant(5.0);
  ASSERT_TRUE(est.update(inputs[0]));  // first update initialises
  std::size_t allocations = 0;
  int accepted = 0;
  {
    legd::testing::AllocationCounter counter;
    for (std::size_t k = 1; k < inputs.size(); ++k) {
      detector.update(inputs[k].q, tau, inputs[k].quat_WI);
      accepted += est.update(inputs[k]) ? 1 : 0;
      stats.add(est.output(), Eigen::Vector3d::Zero(), inputs[k].quat_WI, Eigen::Vector3d::Zero(),
                Eigen::Vector3d::Zero());
    }
    allocations = counter.allocations();
  }
  EXPECT_EQ(allocations, 0U);
  EXPECT_EQ(accepted, 398);
  EXPECT_EQ(est.counters().count(Rejection::kNonFiniteInput), 1U);
}

TEST(StateEstimator, BadParametersAndNamesThrow) {
  const dynamics::Model model = test::anymal();
  EstimatorParams p;
  p.kinematic_velocity_std = 0.0;
  EXPECT_THROW(StateEstimator(model, p), std::invalid_argument);
  p = {};
  p.R_BI = 2.0 * Eigen::Matrix3d::Identity();
  EXPECT_THROW(StateEstimator(model, p), std::invalid_argument);
  p = {};
  p.stance_threshold = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(StateEstimator(model, p), std::invalid_argument);
  LegKinematicsNames names;
  names.feet[2] = "NO_SUCH_FOOT";
  EXPECT_THROW(StateEstimator(model, {}, names), std::invalid_argument);
  EXPECT_NO_THROW(StateEstimator{model});
}

TEST(StateEstimator, ImuMountingIsComposedIntoTheBaseOrientation) {
  const dynamics::Model model = test::anymal();
  ConstantTwist motion(model, Eigen::Vector3d(0.1, 0.0, 0.0), Eigen::Vector3d(0.1, -0.2, 0.3), 0.5);
  EstimatorParams params;
  params.R_BI = Eigen::AngleAxisd(0.5, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  StateEstimator est(model, params);
  StateEstimator reference(model);
  est.reset(motion.p_WB(0.0), motion.v_WB());
  reference.reset(motion.p_WB(0.0), motion.v_WB());
  for (int k = 0; k < 200; ++k) {
    EstimatorInput in = motion.input(k * kDt);
    ASSERT_TRUE(reference.update(in));
    // What an IMU mounted with R_BI reads: R_WI = R_WB R_BI, vectors in I = R_BI' (in B).
    const Eigen::Quaterniond q_WB(in.quat_WI[0], in.quat_WI[1], in.quat_WI[2], in.quat_WI[3]);
    in.quat_WI = test::wxyz(q_WB * Eigen::Quaterniond(params.R_BI));
    in.omega_I = params.R_BI.transpose() * in.omega_I;
    in.accel_I = params.R_BI.transpose() * in.accel_I;
    ASSERT_TRUE(est.update(in));
  }
  EXPECT_LT(Eigen::AngleAxisd(est.output().R_WB.transpose() * reference.output().R_WB).angle(), 1e-12);
  EXPECT_LT((est.output().omega_B - reference.output().omega_B).norm(), 1e-12);
  EXPECT_LT((est.output().v_WB - reference.output().v_WB).norm(), 1e-9);
  EXPECT_LT((est.output().v_WB - motion.v_WB()).norm(), 1e-6);
}

TEST(ContactDetector, RecoversAFootForceFromTheJointTorques) {
  const dynamics::Model model = test::anymal();
  dynamics::Data data(model);
  const LegKinematicsNames names;
  // A tilted base in the nominal stance; the ground pushes on LF and RH only.
  Eigen::VectorXd q = dynamics::neutral(model);
  const Vector12d qj = test::nominal_q();
  for (std::size_t j = 0; j < kNumJoints; ++j) q[model.joint_q_index(names.joints[j])] = qj[static_cast<Eigen::Index>(j)];
  const Eigen::Quaterniond quat(Eigen::AngleAxisd(0.2, Eigen::Vector3d(1, 1, 0).normalized()));
  q.segment<4>(3) = test::wxyz(quat);
  const Eigen::VectorXd g = dynamics::gravity_vector(model, data, q);
  dynamics::Matrix6Xd J(6, model.nv);
  std::array<Eigen::Vector3d, kNumLegs> f_true{Eigen::Vector3d(10, -5, 90), Eigen::Vector3d::Zero(),
                                               Eigen::Vector3d::Zero(), Eigen::Vector3d(-3, 4, 70)};
  Eigen::VectorXd tau = g;  // static: g = tau + sum J' f
  dynamics::forward_kinematics(model, data, q);
  for (std::size_t f = 0; f < kNumLegs; ++f) {
    dynamics::frame_jacobian(model, data, model.frame_id(names.feet[f]), dynamics::ReferenceFrame::kWorldAligned, J);
    tau -= J.topRows<3>().transpose() * f_true[f];
  }
  Vector12d tau_j;
  for (std::size_t j = 0; j < kNumJoints; ++j) tau_j[static_cast<Eigen::Index>(j)] = tau[model.joint_v_index(names.joints[j])];
  ContactDetector detector(model);
  ASSERT_TRUE(detector.update(qj, tau_j, test::wxyz(quat)));
  for (std::size_t f = 0; f < kNumLegs; ++f) {
    EXPECT_LT((detector.foot_forces()[f] - f_true[f]).norm(), 1e-9) << f;
  }
  EXPECT_EQ(detector.contact(), (std::array<bool, 4>{true, false, false, true}));
  EXPECT_EQ(detector.stance_probability(), (std::array<double, 4>{1.0, 0.0, 0.0, 1.0}));
  // Hysteresis: 30 N keeps a contact and does not make one.
  f_true = {Eigen::Vector3d(0, 0, 30), Eigen::Vector3d(0, 0, 30), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  tau = g;
  for (std::size_t f = 0; f < kNumLegs; ++f) {
    dynamics::frame_jacobian(model, data, model.frame_id(names.feet[f]), dynamics::ReferenceFrame::kWorldAligned, J);
    tau -= J.topRows<3>().transpose() * f_true[f];
  }
  for (std::size_t j = 0; j < kNumJoints; ++j) tau_j[static_cast<Eigen::Index>(j)] = tau[model.joint_v_index(names.joints[j])];
  ASSERT_TRUE(detector.update(qj, tau_j, test::wxyz(quat)));
  EXPECT_EQ(detector.contact(), (std::array<bool, 4>{true, false, false, false}));
  EXPECT_NEAR(detector.stance_probability()[0], 0.5, 1e-9);
  // Non-finite torques: refused, nothing changes.
  tau_j[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(detector.update(qj, tau_j, test::wxyz(quat)));
  EXPECT_EQ(detector.contact(), (std::array<bool, 4>{true, false, false, false}));
}

}  // namespace
}  // namespace legd::estimator
