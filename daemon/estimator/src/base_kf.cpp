#include "legd/estimator/base_kf.hpp"

#include <cmath>

namespace legd::estimator {

void BaseKalmanFilter::initialize(const StateVector& x, const StateVector& variances) {
  x_ = x;
  P_ = variances.asDiagonal();
}

void BaseKalmanFilter::predict(const Eigen::Vector3d& a_W, double dt, double q_accel,
                               double q_base_position, const std::array<double, kNumLegs>& q_feet) {
  // x = F x + B a, F = [I dt I; 0 I] on (p, v), identity on the feet.
  x_.segment<3>(kP) += dt * x_.segment<3>(kV) + (0.5 * dt * dt) * a_W;
  x_.segment<3>(kV) += dt * a_W;
  // F P F' using F's structure: rows then columns of p get dt times those of v.
  P_.middleRows<3>(kP) += dt * P_.middleRows<3>(kV);
  P_.middleCols<3>(kP) += dt * P_.middleCols<3>(kV);
  // Q: white acceleration noise integrated exactly over dt, plus random walks.
  const double dt2 = dt * dt;
  const double q_pp = q_accel * dt2 * dt / 3.0 + q_base_position * dt;
  const double q_pv = q_accel * dt2 / 2.0;
  const double q_vv = q_accel * dt;
  for (int k = 0; k < 3; ++k) {
    P_(kP + k, kP + k) += q_pp;
    P_(kP + k, kV + k) += q_pv;
    P_(kV + k, kP + k) += q_pv;
    P_(kV + k, kV + k) += q_vv;
  }
  for (std::size_t i = 0; i < kNumLegs; ++i) {
    for (int k = 0; k < 3; ++k) P_(foot(i) + k, foot(i) + k) += q_feet[i] * dt;
  }
}

bool BaseKalmanFilter::update(int plus, int minus, double y, double r) {
  // b = P h, s = h' P h + r, k = b / s.
  StateVector b = P_.col(plus);
  double hx = x_[plus];
  if (minus >= 0) {
    b -= P_.col(minus);
    hx -= x_[minus];
  }
  const double hPh = minus >= 0 ? b[plus] - b[minus] : b[plus];
  const double s = hPh + r;
  if (!(s > 0.0) || !std::isfinite(s)) return false;
  const StateVector k = b / s;
  x_ += k * (y - hx);
  // Joseph form with sparse h: (I - k h') P (I - k h')' + r k k'
  //   = P - k b' - b k' + (h' P h + r) k k'.
  P_.noalias() -= k * b.transpose();
  P_.noalias() -= b * k.transpose();
  P_.noalias() += (s * k) * k.transpose();
  return true;
}

void BaseKalmanFilter::condition(double max_variance) {
  P_ = 0.5 * (P_ + P_.transpose()).eval();
  for (int i = 0; i < kStateSize; ++i) {
    const double var = P_(i, i);
    if (var > max_variance) {
      const double scale = std::sqrt(max_variance / var);
      P_.row(i) *= scale;
      P_.col(i) *= scale;
    }
  }
}

}  // namespace legd::estimator
