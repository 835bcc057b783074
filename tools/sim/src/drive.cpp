#include "legd/sim/drive.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace legd::sim {
namespace {

using Mat3 = std::array<std::array<double, 3>, 3>;

Mat3 multiply(const Mat3& a, const Mat3& b) {
  Mat3 c{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) c[i][j] += a[i][k] * b[k][j];
  return c;
}

// exp(M) by scaling and squaring with a Taylor series: M is tiny and well conditioned
// here (a 2x2 filter augmented with its input column), so 20 terms after scaling the
// norm below 0.5 are exact to rounding.
Mat3 expm(Mat3 m) {
  double norm = 0.0;
  for (const auto& row : m)
    for (double v : row) norm = std::max(norm, std::abs(v));
  int squarings = 0;
  while (norm > 0.5) {
    norm *= 0.5;
    ++squarings;
  }
  const double scale = std::ldexp(1.0, -squarings);
  for (auto& row : m)
    for (double& v : row) v *= scale;
  Mat3 result{};
  Mat3 term{};
  for (int i = 0; i < 3; ++i) result[i][i] = term[i][i] = 1.0;
  for (int n = 1; n <= 20; ++n) {
    term = multiply(term, m);
    for (auto& row : term)
      for (double& v : row) v /= n;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) result[i][j] += term[i][j];
  }
  for (int s = 0; s < squarings; ++s) result = multiply(result, result);
  return result;
}

}  // namespace

SeaDrive::SeaDrive(const DriveParams& params, double dt) : params_(params) {
  if (!(dt > 0.0)) throw std::invalid_argument("SeaDrive: dt must be > 0");
  if (!(params.bandwidth_hz > 0.0))
    throw std::invalid_argument("SeaDrive: bandwidth_hz must be > 0");
  if (params.order != 1 && params.order != 2)
    throw std::invalid_argument("SeaDrive: order must be 1 or 2, got " +
                                std::to_string(params.order));
  if (params.order == 2 && !(params.damping_ratio > 0.0))
    throw std::invalid_argument("SeaDrive: damping_ratio must be > 0");
  if (!(params.torque_limit > 0.0))
    throw std::invalid_argument("SeaDrive: torque_limit must be > 0");
  if (params.freeze_kp < 0.0 || params.freeze_kd < 0.0)
    throw std::invalid_argument("SeaDrive: freeze gains must be >= 0");

  const double omega = 2.0 * std::numbers::pi * params.bandwidth_hz;
  if (params.order == 1) {
    // tau' = omega (u - tau): exact ZOH step.
    const double e = std::exp(-omega * dt);
    ad_ = {e, 0.0, 0.0, 0.0};
    bd_ = {1.0 - e, 0.0};
  } else {
    // x = [tau, tau']: x' = [[0, 1], [-w^2, -2 zeta w]] x + [0, w^2] u.
    const double z = params.damping_ratio;
    Mat3 m{};
    m[0][1] = dt;
    m[1][0] = -omega * omega * dt;
    m[1][1] = -2.0 * z * omega * dt;
    m[1][2] = omega * omega * dt;
    const Mat3 e = expm(m);
    ad_ = {e[0][0], e[0][1], e[1][0], e[1][1]};
    bd_ = {e[0][2], e[1][2]};
  }
}

void SeaDrive::set_command(const JointCommand& command, double q) {
  if (command.mode == DriveMode::kFreeze && command_.mode != DriveMode::kFreeze) {
    q_frozen_ = q;
  }
  command_ = command;
}

double SeaDrive::control_law(double q, double dq) const {
  const JointCommand& c = command_;
  switch (c.mode) {
    case DriveMode::kOff:
      return 0.0;
    case DriveMode::kDamping:
      return -c.kd * dq;
    case DriveMode::kTorque:
      return c.tau_ff;
    case DriveMode::kImpedance:
      return c.tau_ff + c.kp * (c.q_des - q) + c.kd * (c.dq_des - dq);
    case DriveMode::kFreeze:
      return params_.freeze_kp * (q_frozen_ - q) - params_.freeze_kd * dq;
  }
  return 0.0;
}

double SeaDrive::step(double q, double dq) {
  const double limit = params_.torque_limit;
  const double raw = control_law(q, dq);
  // A non-finite command (NaN gains or set point) is treated as zero torque.
  reference_ = std::isfinite(raw) ? std::clamp(raw, -limit, limit) : 0.0;
  const double x0 = state_[0];
  const double x1 = state_[1];
  state_[0] = ad_[0] * x0 + ad_[1] * x1 + bd_[0] * reference_;
  state_[1] = ad_[2] * x0 + ad_[3] * x1 + bd_[1] * reference_;
  state_[0] = std::clamp(state_[0], -limit, limit);
  return state_[0];
}

void SeaDrive::reset() {
  command_ = JointCommand{};
  q_frozen_ = 0.0;
  reference_ = 0.0;
  state_ = {0.0, 0.0};
}

}  // namespace legd::sim
