#include "legd/estimator/state_estimator.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

namespace legd::estimator {

const char* to_string(Rejection r) {
  switch (r) {
    case Rejection::kNone: return "none";
    case Rejection::kNonFiniteInput: return "non_finite_input";
    case Rejection::kBadTimeStep: return "bad_time_step";
    case Rejection::kBadQuaternion: return "bad_quaternion";
    case Rejection::kBadStance: return "bad_stance";
    case Rejection::kNumericalFailure: return "numerical_failure";
  }
  return "unknown";
}

void validate(const EstimatorParams& p) {
  auto require = [](bool ok, const char* key, const char* why) {
    if (!ok) throw std::invalid_argument(std::string("legd::estimator: parameter ") + key + " " + why);
  };
  const bool rotation = p.R_BI.allFinite() &&
                        (p.R_BI.transpose() * p.R_BI - Eigen::Matrix3d::Identity()).norm() < 1e-6 &&
                        p.R_BI.determinant() > 0.0;
  require(rotation, "R_BI", "must be a rotation matrix");
  require(p.p_BI.allFinite(), "p_BI", "must be finite");
  require(p.gravity_W.allFinite(), "gravity_W", "must be finite");
  auto positive = [&](double v, const char* key) { require(std::isfinite(v) && v > 0.0, key, "must be > 0"); };
  auto non_negative = [&](double v, const char* key) {
    require(std::isfinite(v) && v >= 0.0, key, "must be >= 0");
  };
  non_negative(p.accel_noise_density, "accel_noise_density");
  non_negative(p.base_position_random_walk, "base_position_random_walk");
  non_negative(p.foot_stance_random_walk, "foot_stance_random_walk");
  positive(p.foot_swing_random_walk, "foot_swing_random_walk");
  positive(p.kinematic_position_std, "kinematic_position_std");
  positive(p.kinematic_velocity_std, "kinematic_velocity_std");
  positive(p.foot_height_std, "foot_height_std");
  require(std::isfinite(p.foot_height_in_stance), "foot_height_in_stance", "must be finite");
  require(std::isfinite(p.stance_threshold) && p.stance_threshold > 0.0 && p.stance_threshold <= 1.0,
          "stance_threshold", "must be in (0, 1]");
  non_negative(p.stance_noise_exponent, "stance_noise_exponent");
  positive(p.initial_position_std, "initial_position_std");
  positive(p.initial_velocity_std, "initial_velocity_std");
  positive(p.max_dt, "max_dt");
  positive(p.max_variance, "max_variance");
  positive(p.max_velocity_std, "max_velocity_std");
  require(p.max_consecutive_rejections >= 0, "max_consecutive_rejections", "must be >= 0");
}

namespace {
const EstimatorParams& validated(const EstimatorParams& p) {
  validate(p);
  return p;
}
}  // namespace

StateEstimator::StateEstimator(const dynamics::Model& model, const EstimatorParams& params,
                               const LegKinematicsNames& names)
    : params_(validated(params)), kin_(model, names) {
  for (auto& p : out_.p_WF) p.setZero();
}

void StateEstimator::reset() {
  initialized_ = false;
  reset_to_given_ = false;
}

void StateEstimator::reset(const Eigen::Vector3d& p_WB, const Eigen::Vector3d& v_WB) {
  initialized_ = false;
  reset_to_given_ = true;
  reset_p_WB_ = p_WB;
  reset_v_WB_ = v_WB;
}

Rejection StateEstimator::check(const EstimatorInput& in) const {
  bool finite = in.q.allFinite() && in.dq.allFinite() && in.quat_WI.allFinite() &&
                in.omega_I.allFinite() && in.accel_I.allFinite() && std::isfinite(in.dt);
  for (double s : in.stance) finite = finite && std::isfinite(s);
  if (!finite) return Rejection::kNonFiniteInput;
  if (!(in.dt > 0.0) || in.dt > params_.max_dt) return Rejection::kBadTimeStep;
  const double n = in.quat_WI.norm();
  if (n < 0.9 || n > 1.1) return Rejection::kBadQuaternion;
  for (double s : in.stance) {
    if (s < 0.0 || s > 1.0) return Rejection::kBadStance;
  }
  return Rejection::kNone;
}

bool StateEstimator::reject(Rejection why) {
  ++counters_.rejected[static_cast<std::size_t>(why)];
  ++counters_.consecutive_rejections;
  out_.last_rejection = why;
  if (counters_.consecutive_rejections > static_cast<std::uint64_t>(params_.max_consecutive_rejections)) {
    out_.valid = false;
  }
  return false;
}

void StateEstimator::initialize_filter() {
  StateVector x = StateVector::Zero();
  Eigen::Vector3d p_WB = reset_p_WB_;
  if (!reset_to_given_) {
    // Height from the stance feet standing at foot_height_in_stance.
    double z = 0.0;
    int n = 0;
    for (std::size_t f = 0; f < kNumLegs; ++f) {
      if (stance_weight_[f] >= params_.stance_threshold) {
        z += params_.foot_height_in_stance - (out_.R_WB * kin_.p_BF(f)).z();
        ++n;
      }
    }
    p_WB = Eigen::Vector3d(0.0, 0.0, n > 0 ? z / n : 0.0);
  }
  x.segment<3>(BaseKalmanFilter::kP) = p_WB;
  x.segment<3>(BaseKalmanFilter::kV) = reset_to_given_ ? reset_v_WB_ : Eigen::Vector3d::Zero();
  for (std::size_t f = 0; f < kNumLegs; ++f) {
    x.segment<3>(BaseKalmanFilter::foot(f)) = p_WB + out_.R_WB * kin_.p_BF(f);
  }
  const double sp = params_.initial_position_std;
  const double sv = params_.initial_velocity_std;
  StateVector var = StateVector::Constant(2.0 * sp * sp);  // feet: base and kinematics
  var.segment<3>(BaseKalmanFilter::kP).setConstant(sp * sp);
  var.segment<3>(BaseKalmanFilter::kV).setConstant(sv * sv);
  kf_.initialize(x, var);
  initialized_ = true;
}

bool StateEstimator::update(const EstimatorInput& in) {
  if (const Rejection why = check(in); why != Rejection::kNone) return reject(why);

  // Orientation and angular velocity from the IMU.
  const Eigen::Quaterniond quat_WI(in.quat_WI[0], in.quat_WI[1], in.quat_WI[2], in.quat_WI[3]);
  const Eigen::Matrix3d R_WI = quat_WI.normalized().toRotationMatrix();
  const Eigen::Matrix3d R_WB = R_WI * params_.R_BI.transpose();
  const Eigen::Vector3d omega_B = params_.R_BI * in.omega_I;
  // Base-origin acceleration in W: specific force rotated to W plus gravity, minus the
  // centripetal acceleration of the IMU's lever arm (angular acceleration neglected).
  Eigen::Vector3d a_W = R_WI * in.accel_I + params_.gravity_W;
  a_W -= R_WB * omega_B.cross(omega_B.cross(params_.p_BI));

  kin_.compute(in.q, in.dq, omega_B);

  std::array<bool, kNumLegs> stance{};
  for (std::size_t f = 0; f < kNumLegs; ++f) {
    stance_weight_[f] = in.stance[f];
    stance[f] = in.stance[f] >= params_.stance_threshold;
  }

  out_.R_WB = R_WB;
  out_.omega_B = omega_B;
  if (!initialized_) {
    initialize_filter();
    a_prev_W_ = a_W;
  } else {
    const StateVector x_saved = kf_.x();
    const StateMatrix P_saved = kf_.P();

    // Prediction with the mean of the last two accelerations (trapezoidal rule).
    std::array<double, kNumLegs> q_feet{};
    for (std::size_t f = 0; f < kNumLegs; ++f) {
      const double w = stance[f] ? params_.foot_stance_random_walk : params_.foot_swing_random_walk;
      q_feet[f] = w * w;
    }
    kf_.predict(0.5 * (a_prev_W_ + a_W), in.dt, params_.accel_noise_density * params_.accel_noise_density,
                params_.base_position_random_walk * params_.base_position_random_walk, q_feet);

    const double r_pos = params_.kinematic_position_std * params_.kinematic_position_std;
    for (std::size_t f = 0; f < kNumLegs; ++f) {
      const int F = BaseKalmanFilter::foot(f);
      // Leg kinematics, every foot: p_WF - p_WB = R_WB p_BF(q).
      const Eigen::Vector3d d_W = R_WB * kin_.p_BF(f);
      for (int k = 0; k < 3; ++k) kf_.update(F + k, BaseKalmanFilter::kP + k, d_W[k], r_pos);
      if (!stance[f]) continue;
      // Less certain contacts count less: variance / stance^exponent.
      const double scale = 1.0 / std::pow(stance_weight_[f], params_.stance_noise_exponent);
      // Stance foot still: 0 = v_WB + R_WB (w_B x p_BF + J dq).
      const Eigen::Vector3d v_W = -(R_WB * kin_.v_BF(f));
      const double r_vel = params_.kinematic_velocity_std * params_.kinematic_velocity_std * scale;
      for (int k = 0; k < 3; ++k) kf_.update(BaseKalmanFilter::kV + k, -1, v_W[k], r_vel);
      // Flat ground: a stance foot at z = foot_height_in_stance.
      if (params_.use_foot_height) {
        kf_.update(F + 2, -1, params_.foot_height_in_stance,
                   params_.foot_height_std * params_.foot_height_std * scale);
      }
    }
    kf_.condition(params_.max_variance);

    if (!kf_.x().allFinite() || !kf_.P().allFinite()) {
      kf_.x() = x_saved;
      kf_.P() = P_saved;
      return reject(Rejection::kNumericalFailure);
    }
    a_prev_W_ = a_W;
  }
  out_.a_WB = a_W;
  out_.stance = stance;
  counters_.consecutive_rejections = 0;
  ++counters_.accepted;
  ++out_.updates;
  out_.last_rejection = Rejection::kNone;
  write_output();
  return true;
}

void StateEstimator::write_output() {
  const StateVector& x = kf_.x();
  out_.p_WB = x.segment<3>(BaseKalmanFilter::kP);
  out_.v_WB = x.segment<3>(BaseKalmanFilter::kV);
  out_.v_B = out_.R_WB.transpose() * out_.v_WB;
  const Eigen::Quaterniond quat(out_.R_WB);
  out_.quat_WB = Eigen::Vector4d(quat.w(), quat.x(), quat.y(), quat.z());
  if (out_.quat_WB[0] < 0.0) out_.quat_WB = -out_.quat_WB;
  for (std::size_t f = 0; f < kNumLegs; ++f) out_.p_WF[f] = x.segment<3>(BaseKalmanFilter::foot(f));
  out_.covariance_diagonal = kf_.P().diagonal();
  const double var_v = kf_.P().block<3, 3>(BaseKalmanFilter::kV, BaseKalmanFilter::kV).diagonal().maxCoeff();
  out_.valid = initialized_ && var_v < params_.max_velocity_std * params_.max_velocity_std;
}

}  // namespace legd::estimator
