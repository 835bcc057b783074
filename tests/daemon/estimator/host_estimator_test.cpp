// HostEstimator: the estimator as the daemon and legd-scenario wire it (stance from the
// plan or the detector, the three-feet start rule, dt from ticks, the plugin's fields),
// and params_from / set_param.

#include "legd/estimator/host_estimator.hpp"

#include <cstring>

#include <gtest/gtest.h>

#include "estimator_test_util.hpp"
#include "legd/dynamics/dynamics.hpp"

namespace legd::estimator {
namespace {

constexpr double kDt = 0.0025;

// Standing still, level, exact readings.
EstimatorInput standing_input() {
  EstimatorInput in;
  in.q = test::nominal_q();
  in.quat_WI = Eigen::Vector4d(1.0, 0.0, 0.0, 0.0);
  in.accel_I = Eigen::Vector3d(0.0, 0.0, 9.81);
  return in;
}

// Joint torques with which each foot in `loaded` pushes 80 N down on the ground
// (tau = -J_leg' f; the legs' own weight, which the detector adds back, is a few N at
// the foot: well below its 20 N / 40 N thresholds) and the others nothing.
Vector12d torques(const dynamics::Model& model, const std::array<bool, kNumLegs>& loaded) {
  test::LegIk ik(model);
  const Vector12d q = test::nominal_q();
  Vector12d tau = Vector12d::Zero();
  for (std::size_t f = 0; f < kNumLegs; ++f) {
    if (!loaded[f]) continue;
    const Eigen::Vector3d force(0.0, 0.0, 80.0);
    tau.segment<3>(static_cast<Eigen::Index>(3 * f)) = -ik.J_leg(q, f).transpose() * force;
  }
  return tau;
}

TEST(HostEstimator, WaitsForThreeStanceFeetThenTakesThePlanOverTheDetector) {
  const dynamics::Model model = test::anymal();
  HostEstimator est(model, params_from({{"foot_height_in_stance", 0.00775}}, model));
  EstimatorInput in = standing_input();
  const std::uint8_t all_down[4] = {1, 1, 1, 1};
  const std::uint8_t lh_up[4] = {1, 1, 0, 1};

  // No load on the feet and no plan: the detector sees no foot down, nothing starts.
  const Vector12d none = Vector12d::Zero();
  EXPECT_EQ(est.update(in, none, nullptr, 0, kDt), HostEstimator::Result::kWaiting);
  EXPECT_FALSE(est.started());
  legd_base_state base;
  legd_contact_state contact;
  std::memset(&base, 0xff, sizeof base);
  std::memset(&contact, 0, sizeof contact);
  est.fill(base, contact);
  EXPECT_EQ(base.valid, 0);
  EXPECT_EQ(contact.measured_valid, 0);

  // A plan with four feet down starts it, though the detector still sees none.
  EXPECT_EQ(est.update(in, none, all_down, 1, kDt), HostEstimator::Result::kUpdated);
  EXPECT_TRUE(est.started());
  EXPECT_DOUBLE_EQ(in.dt, kDt);
  for (double s : in.stance) EXPECT_EQ(s, 1.0);
  est.fill(base, contact);
  EXPECT_EQ(contact.measured_valid, 1);
  for (int f = 0; f < 4; ++f) EXPECT_EQ(contact.measured[f], 0);  // the detector's view
  // Valid once the velocity has converged (initial std 0.5 m/s = max_velocity_std).
  for (std::uint64_t tick = 2; tick < 40; ++tick) est.update(in, none, all_down, tick, kDt);
  est.fill(base, contact);
  EXPECT_EQ(base.valid, 1);
  EXPECT_EQ(base.p_WB[2], est.estimator().output().p_WB.z());
  EXPECT_EQ(base.q_WB[0], est.estimator().output().quat_WB[0]);
  EXPECT_GT(base.p_WB[2], 0.4);  // height from the feet

  // The plan's swing foot is swing for the filter, whatever the detector says.
  const Vector12d loaded = torques(model, {true, true, true, true});
  EXPECT_EQ(est.update(in, loaded, lh_up, 40, kDt), HostEstimator::Result::kUpdated);
  EXPECT_EQ(in.stance[2], 0.0);
  EXPECT_FALSE(est.estimator().output().stance[2]);
  est.fill(base, contact);
  for (int f = 0; f < 4; ++f) EXPECT_EQ(contact.measured[f], 1) << f;  // measured: all loaded

  // Without a plan the detector decides: LH unloaded is swing.
  const Vector12d three = torques(model, {true, true, false, true});
  EXPECT_EQ(est.update(in, three, nullptr, 41, kDt), HostEstimator::Result::kUpdated);
  EXPECT_EQ(in.stance[2], 0.0);
  EXPECT_EQ(in.stance[0], 1.0);

  // Skipped ticks: one prediction over the elapsed time.
  EXPECT_EQ(est.update(in, three, nullptr, 45, kDt), HostEstimator::Result::kUpdated);
  EXPECT_DOUBLE_EQ(in.dt, 4 * kDt);

  // A refused input is reported and does not move the tick of the last accepted one.
  EstimatorInput bad = in;
  bad.q[0] = std::nan("");
  EXPECT_EQ(est.update(bad, three, nullptr, 46, kDt), HostEstimator::Result::kRefused);
  EXPECT_EQ(est.update(in, three, nullptr, 47, kDt), HostEstimator::Result::kUpdated);
  EXPECT_DOUBLE_EQ(in.dt, 2 * kDt);

  // restart: waits for three feet again.
  est.restart();
  EXPECT_FALSE(est.started());
  EXPECT_EQ(est.update(in, none, nullptr, 48, kDt), HostEstimator::Result::kWaiting);
}

TEST(HostEstimator, ParamsFromKnownKeysAndTheImuFrame) {
  const dynamics::Model model = test::anymal();
  const EstimatorParams p = params_from({{"kinematic_velocity_std", 0.07}, {"use_foot_height", 0.0}}, model);
  EXPECT_EQ(p.kinematic_velocity_std, 0.07);
  EXPECT_FALSE(p.use_foot_height);
  EXPECT_EQ(p.max_dt, 0.25);
  EXPECT_TRUE(p.R_BI.isIdentity(0.0));
  EXPECT_THROW(params_from({{"kinematic_velocity_sd", 0.07}}, model), std::invalid_argument);
  EXPECT_THROW(params_from({{"kinematic_velocity_std", -1.0}}, model), std::invalid_argument);
  EstimatorParams q;
  EXPECT_TRUE(set_param(q, "foot_height_std", 0.5));
  EXPECT_EQ(q.foot_height_std, 0.5);
  EXPECT_FALSE(set_param(q, "foot_height", 0.5));
}

}  // namespace
}  // namespace legd::estimator
