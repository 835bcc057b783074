#pragma once
// Estimation error against a ground truth (simulation only: the robot has none), and
// the FIGURE lines the tests and the walk scenario print:
//
//   legd::estimator::ErrorStats stats;
//   each tick:  stats.add(estimator.output(), truth.p_WB, truth.quat_WB, truth.v_B, truth.omega_B);
//   at the end: stats.print_figures(stdout, "walk");
//     FIGURE estimator.walk.velocity_error_rms 0.0123 m/s
//     ...
//
// Velocities are compared in the base frame (v_B, the dynamics convention); the norm of
// the 3-D error vector is what the RMS is taken of. Position errors are absolute (reset
// the estimator to the true pose to compare from the start) and the "drift" figures are
// the change of the position error since the first sample. Not real-time code, but add()
// allocates nothing.

#include <cstdio>
#include <string_view>

#include <Eigen/Core>

#include "legd/estimator/types.hpp"

namespace legd::estimator {

class ErrorStats {
 public:
  /// One sample; quat_WB (w, x, y, z), v_B [m/s] in B, omega_B [rad/s] in B.
  void add(const EstimatorOutput& estimate, const Eigen::Vector3d& p_WB, const Eigen::Vector4d& quat_WB,
           const Eigen::Vector3d& v_B, const Eigen::Vector3d& omega_B);

  long samples() const { return n_; }
  double velocity_error_rms() const;           ///< [m/s] RMS of |v_B,est - v_B|
  double velocity_error_max() const { return v_max_; }  ///< [m/s]
  double velocity_error_rms_axis(int axis) const;  ///< [m/s] per base axis x, y, z
  double horizontal_velocity_error_rms() const;    ///< [m/s] of the x, y (base) part
  double position_error_rms() const;           ///< [m] RMS of |p_WB,est - p_WB|
  double position_drift() const;               ///< [m] |e_p(last) - e_p(first)|
  double height_drift() const;                 ///< [m] |e_z(last) - e_z(first)|
  double orientation_error_rms() const;        ///< [rad] RMS of the rotation angle of R_est' R
  double angular_velocity_error_rms() const;   ///< [rad/s]
  double truth_speed_rms() const;              ///< [m/s] RMS of |v_B| (for scale)

  /// FIGURE estimator.<scenario>.<name> <value> <unit>, one per line.
  void print_figures(std::FILE* out, std::string_view scenario) const;

 private:
  long n_ = 0;
  double v_sq_ = 0.0;
  Eigen::Vector3d v_axis_sq_ = Eigen::Vector3d::Zero();
  double v_max_ = 0.0;
  double p_sq_ = 0.0;
  double r_sq_ = 0.0;
  double w_sq_ = 0.0;
  double speed_sq_ = 0.0;
  Eigen::Vector3d e_p_first_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d e_p_last_ = Eigen::Vector3d::Zero();
};

}  // namespace legd::estimator
