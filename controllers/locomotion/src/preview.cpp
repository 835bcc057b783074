#include "legd/locomotion/preview.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

namespace legd::locomotion {

void ZmpPreview::configure(double com_height, const PreviewSettings& settings, double gravity) {
  if (!(com_height > 0.0) || !std::isfinite(com_height))
    throw std::invalid_argument("preview: COM height must be > 0, got " + std::to_string(com_height));
  if (!(settings.dt > 0.0) || !(settings.horizon >= settings.dt) || !(settings.q > 0.0) || !(settings.r > 0.0))
    throw std::invalid_argument("preview: dt, horizon, q and r must be > 0 (horizon >= dt)");
  s_ = settings;
  h_ = com_height;
  g_ = gravity;
  const double dt = s_.dt;
  Eigen::Matrix3d A;
  A << 1, dt, 0.5 * dt * dt, 0, 1, dt, 0, 0, 1;
  const Eigen::Vector3d B(dt * dt * dt / 6.0, 0.5 * dt * dt, dt);
  const Eigen::RowVector3d C(1.0, 0.0, -h_ / g_);
  // Riccati iteration to the fixed point.
  Eigen::Matrix3d P = C.transpose() * s_.q * C;
  for (int it = 0; it < 100000; ++it) {
    const double den = s_.r + B.dot(P * B);
    const Eigen::RowVector3d BtPA = B.transpose() * P * A;
    const Eigen::Matrix3d next = C.transpose() * s_.q * C + A.transpose() * P * A - BtPA.transpose() * BtPA / den;
    const double change = (next - P).norm() / std::max(1.0, next.norm());
    P = next;
    if (change < 1e-13) break;
  }
  const double den = s_.r + B.dot(P * B);
  K_ = (B.transpose() * P * A) / den;
  const Eigen::Matrix3d Ac = A - B * K_;
  const int N = static_cast<int>(std::lround(s_.horizon / dt));
  gains_.assign(static_cast<std::size_t>(N), 0.0);
  Eigen::Vector3d w = C.transpose() * s_.q;  // ((A - BK)')^j C' q
  for (int j = 0; j < N; ++j) {
    gains_[static_cast<std::size_t>(j)] = B.dot(w) / den;
    w = Ac.transpose() * w;
  }
}

Eigen::Vector2d ZmpPreview::control(const ComState& x, const Eigen::Vector2d* ref) const noexcept {
  Eigen::Vector2d u = -(K_ * x).transpose();
  for (std::size_t j = 0; j < gains_.size(); ++j) u += gains_[j] * ref[j];
  return u;
}

ComState ZmpPreview::advance(const ComState& x, const Eigen::Vector2d& u, double t) noexcept {
  ComState y;
  const Eigen::RowVector2d j = u.transpose();
  y.row(0) = x.row(0) + t * x.row(1) + 0.5 * t * t * x.row(2) + (t * t * t / 6.0) * j;
  y.row(1) = x.row(1) + t * x.row(2) + 0.5 * t * t * j;
  y.row(2) = x.row(2) + t * j;
  return y;
}

}  // namespace legd::locomotion
