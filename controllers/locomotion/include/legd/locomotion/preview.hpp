#pragma once
// ZMP preview control of the centre of mass (Kajita et al. 2003, "Biped walking pattern
// generation by using preview control of zero-moment point"), the planner's COM generator.
//
// Cart-table model per horizontal axis, sampled every dt: state x = [c, c', c''], input the
// jerk u, ZMP p = c - (h / g) c''. With A = [1 dt dt^2/2; 0 1 dt; 0 0 1],
// B = [dt^3/6; dt^2/2; dt], C = [1 0 -h/g] the infinite-horizon tracking cost
//   sum_k  q (C x_k - r_k)^2 + r u_k^2
// has the optimal control, with the reference known N steps ahead,
//   u_k = -K x_k + sum_{j=0}^{N-1} G_j r_{k+1+j},
//   K   = (r + B'PB)^-1 B'PA,   G_j = (r + B'PB)^-1 B' ((A - BK)')^j C' q,
// P the solution of the discrete algebraic Riccati equation (iterated at configure time).
//
// configure() allocates and is not real-time safe; control() and integrate() are.

#include <vector>

#include <Eigen/Core>

namespace legd::locomotion {

struct PreviewSettings {
  double dt = 0.01;       ///< [s] sample time of the preview
  double horizon = 1.6;   ///< [s] preview length (N = horizon / dt)
  double q = 1.0;         ///< weight of the ZMP error [1/m^2]
  double r = 1e-6;        ///< weight of the jerk [s^6/m^2]
};

/// COM state of both horizontal axes: rows c, c', c''; columns x, y.
using ComState = Eigen::Matrix<double, 3, 2>;

class ZmpPreview {
 public:
  /// h: COM height above the ground [m] (> 0). Throws std::invalid_argument on bad values.
  void configure(double com_height, const PreviewSettings& settings, double gravity = 9.81);

  int steps() const noexcept { return static_cast<int>(gains_.size()); }  ///< N
  double dt() const noexcept { return s_.dt; }
  double com_height() const noexcept { return h_; }
  /// h / g [s^2]: p = c - zmp_factor() c''.
  double zmp_factor() const noexcept { return h_ / g_; }

  /// The jerk for state x and the reference ZMP ref[j] at steps k + 1 + j, j < steps().
  Eigen::Vector2d control(const ComState& x, const Eigen::Vector2d* ref) const noexcept;
  /// x after `t` seconds of constant jerk u (exact).
  static ComState advance(const ComState& x, const Eigen::Vector2d& u, double t) noexcept;
  /// ZMP (xy) of a state.
  Eigen::Vector2d zmp(const ComState& x) const noexcept { return x.row(0).transpose() - zmp_factor() * x.row(2).transpose(); }

 private:
  PreviewSettings s_;
  double h_ = 0.47, g_ = 9.81;
  Eigen::RowVector3d K_ = Eigen::RowVector3d::Zero();
  std::vector<double> gains_;  // G_j
};

}  // namespace legd::locomotion
