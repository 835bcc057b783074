#pragma once
// Shared by the QP tests: KKT residuals measured from the problem data alone (not from the
// solver's internals) and seeded generators of random, degenerate and ill-conditioned QPs.

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <ostream>
#include <random>

#include "legd/qp/problem.hpp"
#include "legd/qp/solver.hpp"

namespace legd::qp::testing {

/// KKT residuals of (x, y) for `p`, in the multiplier convention of solver.hpp.
/// Each is an infinity norm divided by a scale of the terms that make it up, so that a
/// value of 1e-9 means "nine digits agree" whatever the size of the data.
struct Kkt {
  double stationarity = 0.0;     // |Hx + g - A_eq'y_eq - A_in'y_in - y_b| / (1 + max of |H||x| + |g| + |A|'|y|)
  double primal = 0.0;           // worst constraint violation / (1 + |b|)
  double dual = 0.0;             // worst multiplier of the wrong sign (or of an absent side)
  double complementarity = 0.0;  // worst |y * slack| / (1 + |y| |slack| scale)
  [[nodiscard]] double worst() const {
    return std::max({stationarity, primal, dual, complementarity});
  }
};

inline Kkt kkt_residuals(const Problem& p, const Eigen::VectorXd& x, const Eigen::VectorXd& y_eq,
                         const Eigen::VectorXd& y_in, const Eigen::VectorXd& y_b) {
  Kkt k;
  const Eigen::VectorXd hx = p.H * x;
  Eigen::VectorXd grad = hx + p.g;
  Eigen::VectorXd scale_vec = p.H.cwiseAbs() * x.cwiseAbs() + p.g.cwiseAbs();
  if (p.A_eq.rows() > 0) {
    grad -= p.A_eq.transpose() * y_eq;
    scale_vec += p.A_eq.cwiseAbs().transpose() * y_eq.cwiseAbs();
  }
  if (p.A_in.rows() > 0) {
    grad -= p.A_in.transpose() * y_in;
    scale_vec += p.A_in.cwiseAbs().transpose() * y_in.cwiseAbs();
  }
  grad -= y_b;
  scale_vec += y_b.cwiseAbs();
  k.stationarity = grad.cwiseAbs().maxCoeff() / (1.0 + scale_vec.maxCoeff());

  auto side = [&k](double value, double lo, double hi, double y) {
    // primal
    if (std::isfinite(lo)) k.primal = std::max(k.primal, (lo - value) / (1.0 + std::abs(lo)));
    if (std::isfinite(hi)) k.primal = std::max(k.primal, (value - hi) / (1.0 + std::abs(hi)));
    // dual: y > 0 needs a lower side, y < 0 an upper side
    if (y > 0.0 && !std::isfinite(lo)) k.dual = std::max(k.dual, y);
    if (y < 0.0 && !std::isfinite(hi)) k.dual = std::max(k.dual, -y);
    // complementarity: y > 0 only where value == lo, y < 0 only where value == hi
    if (y > 0.0 && std::isfinite(lo)) {
      const double s = std::abs(value - lo);
      k.complementarity = std::max(k.complementarity, y * s / (1.0 + y + std::abs(value)));
    }
    if (y < 0.0 && std::isfinite(hi)) {
      const double s = std::abs(hi - value);
      k.complementarity = std::max(k.complementarity, -y * s / (1.0 - y + std::abs(value)));
    }
  };
  if (p.A_eq.rows() > 0) {
    const Eigen::VectorXd r = p.A_eq * x - p.b_eq;
    for (Eigen::Index i = 0; i < r.size(); ++i) {
      k.primal = std::max(k.primal, std::abs(r[i]) / (1.0 + std::abs(p.b_eq[i])));
    }
  }
  if (p.A_in.rows() > 0) {
    const Eigen::VectorXd ax = p.A_in * x;
    for (Eigen::Index i = 0; i < ax.size(); ++i) side(ax[i], p.lb_in[i], p.ub_in[i], y_in[i]);
  }
  for (Eigen::Index i = 0; i < x.size(); ++i) side(x[i], p.lb[i], p.ub[i], y_b[i]);
  return k;
}

inline Kkt kkt_residuals(const Problem& p, const Solver& s) {
  return kkt_residuals(p, s.x(), s.y_eq(), s.y_in(), s.y_bound());
}

/// A symmetric positive definite matrix with eigenvalues spread log-uniformly over
/// [1/condition, 1], in a random orthonormal basis.
inline Eigen::MatrixXd random_spd(int n, double condition, std::mt19937_64& rng) {
  std::normal_distribution<double> normal;
  Eigen::MatrixXd m(n, n);
  for (int i = 0; i < n * n; ++i) m.data()[i] = normal(rng);
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(m);
  const Eigen::MatrixXd q = qr.householderQ();
  Eigen::VectorXd eig(n);
  for (int i = 0; i < n; ++i) {
    const double t = n == 1 ? 0.0 : static_cast<double>(i) / (n - 1);
    eig[i] = std::pow(condition, -t);
  }
  Eigen::MatrixXd h = q * eig.asDiagonal() * q.transpose();
  return 0.5 * (h + h.transpose());
}

struct RandomSpec {
  int n = 8;
  int n_eq = 0;
  int n_in = 10;
  double condition = 1e2;
  double gradient_scale = 10.0;  // large: the unconstrained minimum lies far outside
  double bound_probability = 0.7;
  double two_sided_probability = 0.3;
};

/// A random feasible problem: every constraint holds at a random point x_f, some with
/// equality, so the solution has many active constraints.
inline Problem random_feasible(const RandomSpec& spec, std::mt19937_64& rng) {
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int n = spec.n;
  Problem p({n, spec.n_eq, spec.n_in});
  p.H = random_spd(n, spec.condition, rng);
  Eigen::VectorXd xf(n);
  for (int i = 0; i < n; ++i) xf[i] = 2.0 * unit(rng) - 1.0;
  for (int i = 0; i < n; ++i) p.g[i] = spec.gradient_scale * normal(rng);
  for (int r = 0; r < spec.n_eq; ++r) {
    for (int c = 0; c < n; ++c) p.A_eq(r, c) = normal(rng);
  }
  if (spec.n_eq > 0) p.b_eq = p.A_eq * xf;
  for (int r = 0; r < spec.n_in; ++r) {
    for (int c = 0; c < n; ++c) p.A_in(r, c) = normal(rng);
    const double ax = p.A_in.row(r).dot(xf);
    const double roll = unit(rng);
    const double margin_lo = unit(rng) < 0.2 ? 0.0 : unit(rng);
    const double margin_hi = unit(rng) < 0.2 ? 0.0 : unit(rng);
    if (roll < spec.two_sided_probability) {
      p.lb_in[r] = ax - margin_lo;
      p.ub_in[r] = ax + margin_hi;
    } else if (roll < 0.5 + spec.two_sided_probability / 2) {
      p.lb_in[r] = ax - margin_lo;
    } else {
      p.ub_in[r] = ax + margin_hi;
    }
  }
  for (int i = 0; i < n; ++i) {
    if (unit(rng) < spec.bound_probability) p.lb[i] = xf[i] - 2.0 * unit(rng);
    if (unit(rng) < spec.bound_probability) p.ub[i] = xf[i] + 2.0 * unit(rng);
  }
  return p;
}

/// A standing quadruped's force distribution (the shape of the WBC's QP): 12 contact
/// force components (LF, RF, LH, RH; x, y, z each), least squares on the net wrench about
/// the centre of mass plus a small regularization, per foot a 4-edge friction pyramid
/// (mu f_z -+ f_x >= 0, mu f_z -+ f_y >= 0) and f_z >= f_min (20 rows), and 24 bounds.
struct WbcSpec {
  double mass = 30.0;       // kg
  double mu = 0.6;
  double f_min = 10.0;      // N
  double f_max = 400.0;     // N, on every component
  double regularization = 1e-4;
};

inline Problem wbc_force_distribution(const WbcSpec& spec, const Eigen::Matrix<double, 6, 1>& wrench,
                                      const Eigen::Matrix<double, 3, 4>& feet) {
  Problem p({12, 0, 20});
  Eigen::Matrix<double, 6, 12> g_map = Eigen::Matrix<double, 6, 12>::Zero();
  for (int f = 0; f < 4; ++f) {
    g_map.block<3, 3>(0, 3 * f).setIdentity();
    const Eigen::Vector3d r = feet.col(f);
    Eigen::Matrix3d skew;
    skew << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
    g_map.block<3, 3>(3, 3 * f) = skew;
  }
  Eigen::Matrix<double, 6, 6> weight = Eigen::Matrix<double, 6, 6>::Identity();
  weight.diagonal().tail<3>().setConstant(10.0);
  p.H = g_map.transpose() * weight * g_map +
        spec.regularization * Eigen::Matrix<double, 12, 12>::Identity();
  p.g = -g_map.transpose() * weight * wrench;
  for (int f = 0; f < 4; ++f) {
    const int r = 5 * f;
    const int c = 3 * f;
    p.A_in.row(r + 0).segment<3>(c) << -1.0, 0.0, spec.mu;
    p.A_in.row(r + 1).segment<3>(c) << 1.0, 0.0, spec.mu;
    p.A_in.row(r + 2).segment<3>(c) << 0.0, -1.0, spec.mu;
    p.A_in.row(r + 3).segment<3>(c) << 0.0, 1.0, spec.mu;
    p.A_in.row(r + 4).segment<3>(c) << 0.0, 0.0, 1.0;
    for (int k = 0; k < 4; ++k) p.lb_in[r + k] = 0.0;
    p.lb_in[r + 4] = spec.f_min;
  }
  p.lb.setConstant(-spec.f_max);
  p.ub.setConstant(spec.f_max);
  return p;
}

/// ANYmal-like stance: feet 0.35 m fore/aft, 0.2 m left/right, 0.5 m below the CoM.
inline Eigen::Matrix<double, 3, 4> standing_feet() {
  Eigen::Matrix<double, 3, 4> feet;
  feet << 0.35, 0.35, -0.35, -0.35,  //
      0.2, -0.2, 0.2, -0.2,          //
      -0.5, -0.5, -0.5, -0.5;
  return feet;
}

}  // namespace legd::qp::testing

namespace legd::qp {
inline std::ostream& operator<<(std::ostream& os, Status s) { return os << to_string(s); }
}  // namespace legd::qp
