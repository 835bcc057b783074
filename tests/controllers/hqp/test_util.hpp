#pragma once
// Shared by the hqp tests: random tick targets near the stance, the constraint and task
// residuals of a solution, and an independent lexicographic least-squares reference.
#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <random>
#include <vector>

#include "impedance_qp/test_util.hpp"  // the ANYmal model, the stance, random states
#include "legd/hqp/controller.hpp"

namespace legd::hqp::test {

using impedance_qp::test::anymal;
using impedance_qp::test::kMasks;
using impedance_qp::test::random_state;
using impedance_qp::test::stance_q;

/// Level at the nominal stance with the feet on z = 0.
inline Vec19 standing_q(const HqpController& c0) {
  HqpController& c = const_cast<HqpController&>(c0);
  Vec19 q = stance_q(0.5);
  c.set_state(q, Vec18::Zero());
  double z = 0.0;
  for (int f = 0; f < kFeet; ++f) z += c.terms().p_foot(f).z() / kFeet;
  q[2] -= z;
  return q;
}

/// Targets near the current pose of c (after set_state): the torso a few cm and degrees
/// away, moving; swing feet a few cm from where they are.
inline Targets random_targets(std::mt19937_64& rng, const HqpController& c, StanceMask stance, double scale = 1.0) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Targets t;
  t.stance = stance;
  t.p_WB = c.terms().p_WB() + scale * Vec3(0.03 * u(rng), 0.03 * u(rng), 0.02 * u(rng));
  t.v_WB = scale * Vec3(0.1 * u(rng), 0.1 * u(rng), 0.05 * u(rng));
  t.a_WB = scale * Vec3(0.5 * u(rng), 0.5 * u(rng), 0.5 * u(rng));
  t.R_WB = Eigen::AngleAxisd(scale * 0.05 * u(rng), Vec3(u(rng), u(rng), u(rng)).normalized()).toRotationMatrix() *
           c.terms().R_WB();
  t.w_WB = scale * Vec3(0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng));
  t.dw_WB = scale * Vec3(0.3 * u(rng), 0.3 * u(rng), 0.3 * u(rng));
  for (int f = 0; f < kFeet; ++f) {
    const std::size_t i = static_cast<std::size_t>(f);
    t.foot[i] = c.terms().p_foot(f) + scale * Vec3(0.04 * u(rng), 0.04 * u(rng), 0.04 * u(rng));
    t.foot_vel[i] = scale * Vec3(0.2 * u(rng), 0.2 * u(rng), 0.2 * u(rng));
    t.foot_acc[i] = scale * Vec3(u(rng), u(rng), u(rng));
  }
  return t;
}

/// A near-stance state: joints +-0.05 rad, base tilt 0.05 rad, small velocities.
inline void near_stance(std::mt19937_64& rng, const Vec19& q0, Vec19& q, Vec18& v) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  q = q0;
  for (int i = 0; i < 3; ++i) q[i] += 0.01 * u(rng);
  const Eigen::Quaterniond quat(Eigen::AngleAxisd(0.05 * u(rng), Vec3(u(rng), u(rng), u(rng)).normalized()));
  q.segment<4>(3) << quat.w(), quat.x(), quat.y(), quat.z();
  for (int i = 0; i < kNj; ++i) q[7 + i] += 0.05 * u(rng);
  for (int i = 0; i < kNv; ++i) v[i] = 0.1 * u(rng);
}

/// Lexicographic least squares without inequalities, computed independently of the
/// hierarchy (SVD bases in double precision): x1 = E^+ e, then level by level the
/// least-norm minimiser of |A_i x - b_i| over x_{i-1} + span(Z_{i-1}). Returns the level
/// residuals 1/2 |A_i x_i - b_i|^2 (index 0: the constraints) and the final x.
struct Lexicographic {
  std::vector<double> residual;
  Eigen::VectorXd x;
};

inline Eigen::MatrixXd null_basis(const Eigen::MatrixXd& B, double tol = 1e-10) {
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(B, Eigen::ComputeFullV);
  const Eigen::VectorXd& s = svd.singularValues();
  const double smax = s.size() > 0 ? s.maxCoeff() : 0.0;
  int rank = 0;
  for (int i = 0; i < s.size(); ++i) rank += s[i] > tol * std::max(smax, 1e-300) ? 1 : 0;
  return svd.matrixV().rightCols(B.cols() - rank);
}

inline Lexicographic lexicographic(const Eigen::MatrixXd& E, const Eigen::VectorXd& e,
                                   const std::vector<Eigen::MatrixXd>& A, const std::vector<Eigen::VectorXd>& b) {
  Lexicographic out;
  Eigen::VectorXd x = E.completeOrthogonalDecomposition().solve(e);
  Eigen::MatrixXd Z = null_basis(E);
  out.residual.push_back(0.5 * (E * x - e).squaredNorm());
  for (std::size_t i = 0; i < A.size(); ++i) {
    const Eigen::MatrixXd B = A[i] * Z;
    const Eigen::VectorXd r = b[i] - A[i] * x;
    const Eigen::VectorXd u = B.completeOrthogonalDecomposition().solve(r);
    x += Z * u;
    out.residual.push_back(0.5 * (A[i] * x - b[i]).squaredNorm());
    if (i + 1 < A.size()) Z = Z * null_basis(B);
  }
  out.x = x;
  return out;
}

}  // namespace legd::hqp::test
