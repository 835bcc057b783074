#pragma once
// The base state estimator run by the daemon every tick (docs/estimator.md).
//
//   legd::estimator::StateEstimator est(model);        // not real-time safe
//   est.update(input);                                 // every tick: real-time safe
//   const legd::estimator::EstimatorOutput& out = est.output();
//
// Orientation and angular velocity come from the IMU (R_WB = R_WI R_BI', w_B = R_BI w_I);
// base position and velocity from a linear Kalman filter (BaseKalmanFilter) that
// integrates the IMU acceleration and corrects it with the stance legs' kinematics.
//
// update() is real-time safe: no allocation, no exceptions, no logging. An input with a
// non-finite value, a bad dt, quaternion or stance probability is refused: the estimate
// keeps its last value, output().last_rejection says why and counters() counts it.

#include "legd/dynamics/model.hpp"
#include "legd/estimator/base_kf.hpp"
#include "legd/estimator/leg_kinematics.hpp"
#include "legd/estimator/types.hpp"

namespace legd::estimator {

/// Throws std::invalid_argument naming the field if a parameter is out of range.
void validate(const EstimatorParams& params);

class StateEstimator {
 public:
  /// `model`: the robot (floating base), e.g. legd::dynamics::model_from_urdf_file of
  /// config/robot/anymal_b.urdf. Not real-time safe; throws std::invalid_argument for bad
  /// parameters or names missing from the model.
  explicit StateEstimator(const dynamics::Model& model, const EstimatorParams& params = {},
                          const LegKinematicsNames& names = {});

  /// Starts over at the next accepted input: base x, y = 0, z from the stance feet
  /// (p_WB,z = foot_height_in_stance - mean over stance feet of (R_WB p_BF)_z; 0 without
  /// stance feet), velocity 0, feet from the kinematics. Real-time safe.
  void reset();
  /// Starts over at the next accepted input from a known base position and velocity (W).
  void reset(const Eigen::Vector3d& p_WB, const Eigen::Vector3d& v_WB = Eigen::Vector3d::Zero());

  /// One tick. Returns false if the input was refused (see Rejection). Real-time safe.
  bool update(const EstimatorInput& input);

  const EstimatorOutput& output() const { return out_; }
  const EstimatorCounters& counters() const { return counters_; }
  /// Full filter covariance (state order in types.hpp).
  const StateMatrix& covariance() const { return kf_.P(); }
  const StateVector& state() const { return kf_.x(); }
  const EstimatorParams& params() const { return params_; }
  const LegKinematics& kinematics() const { return kin_; }
  bool initialized() const { return initialized_; }

 private:
  Rejection check(const EstimatorInput& in) const;
  void initialize_filter();
  bool reject(Rejection why);
  void write_output();

  EstimatorParams params_;
  LegKinematics kin_;
  BaseKalmanFilter kf_;
  EstimatorOutput out_;
  EstimatorCounters counters_;
  bool initialized_ = false;
  bool reset_to_given_ = false;
  Eigen::Vector3d reset_p_WB_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d reset_v_WB_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_prev_W_ = Eigen::Vector3d::Zero();
  std::array<double, kNumLegs> stance_weight_{};  // of the current input, in [0, 1]
};

}  // namespace legd::estimator
