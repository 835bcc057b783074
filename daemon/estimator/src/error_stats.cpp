#include "legd/estimator/error_stats.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

namespace legd::estimator {

void ErrorStats::add(const EstimatorOutput& est, const Eigen::Vector3d& p_WB, const Eigen::Vector4d& quat_WB,
                     const Eigen::Vector3d& v_B, const Eigen::Vector3d& omega_B) {
  const Eigen::Vector3d e_v = est.v_B - v_B;
  v_sq_ += e_v.squaredNorm();
  v_axis_sq_ += e_v.cwiseAbs2();
  v_max_ = std::max(v_max_, e_v.norm());
  const Eigen::Vector3d e_p = est.p_WB - p_WB;
  p_sq_ += e_p.squaredNorm();
  if (n_ == 0) e_p_first_ = e_p;
  e_p_last_ = e_p;
  const Eigen::Quaterniond q_true(quat_WB[0], quat_WB[1], quat_WB[2], quat_WB[3]);
  const Eigen::AngleAxisd diff(est.R_WB.transpose() * q_true.normalized().toRotationMatrix());
  r_sq_ += diff.angle() * diff.angle();
  w_sq_ += (est.omega_B - omega_B).squaredNorm();
  speed_sq_ += v_B.squaredNorm();
  ++n_;
}

namespace {
double rms(double sum_sq, long n) { return n > 0 ? std::sqrt(sum_sq / static_cast<double>(n)) : 0.0; }
}  // namespace

double ErrorStats::velocity_error_rms() const { return rms(v_sq_, n_); }
double ErrorStats::velocity_error_rms_axis(int axis) const { return rms(v_axis_sq_[axis], n_); }
double ErrorStats::horizontal_velocity_error_rms() const { return rms(v_axis_sq_[0] + v_axis_sq_[1], n_); }
double ErrorStats::position_error_rms() const { return rms(p_sq_, n_); }
double ErrorStats::position_drift() const { return (e_p_last_ - e_p_first_).norm(); }
double ErrorStats::height_drift() const { return std::abs(e_p_last_.z() - e_p_first_.z()); }
double ErrorStats::orientation_error_rms() const { return rms(r_sq_, n_); }
double ErrorStats::angular_velocity_error_rms() const { return rms(w_sq_, n_); }
double ErrorStats::truth_speed_rms() const { return rms(speed_sq_, n_); }

void ErrorStats::print_figures(std::FILE* out, std::string_view scenario) const {
  const int len = static_cast<int>(scenario.size());
  const char* s = scenario.data();
  std::fprintf(out, "FIGURE estimator.%.*s.velocity_error_rms %.4f m/s\n", len, s, velocity_error_rms());
  std::fprintf(out, "FIGURE estimator.%.*s.velocity_error_rms_x %.4f m/s\n", len, s, velocity_error_rms_axis(0));
  std::fprintf(out, "FIGURE estimator.%.*s.velocity_error_rms_y %.4f m/s\n", len, s, velocity_error_rms_axis(1));
  std::fprintf(out, "FIGURE estimator.%.*s.velocity_error_rms_z %.4f m/s\n", len, s, velocity_error_rms_axis(2));
  std::fprintf(out, "FIGURE estimator.%.*s.velocity_error_max %.4f m/s\n", len, s, velocity_error_max());
  std::fprintf(out, "FIGURE estimator.%.*s.speed_rms %.4f m/s\n", len, s, truth_speed_rms());
  std::fprintf(out, "FIGURE estimator.%.*s.position_error_rms %.4f m\n", len, s, position_error_rms());
  std::fprintf(out, "FIGURE estimator.%.*s.position_drift %.4f m\n", len, s, position_drift());
  std::fprintf(out, "FIGURE estimator.%.*s.orientation_error_rms %.4f deg\n", len, s,
               orientation_error_rms() * 180.0 / std::numbers::pi);
  std::fprintf(out, "FIGURE estimator.%.*s.angular_velocity_error_rms %.4f rad/s\n", len, s,
               angular_velocity_error_rms());
}

}  // namespace legd::estimator
