// SE(3) exponential and logarithm for the floating base (closed forms, Taylor series near 0).
#include "legd/dynamics/configuration.hpp"

#include <Eigen/Geometry>
#include <cassert>
#include <cmath>

#include "legd/dynamics/spatial.hpp"

namespace legd::dynamics {

namespace {

// V(w) = 1 + (1 - cos t)/t^2 [w] + (t - sin t)/t^3 [w]^2, t = |w|: maps body linear
// velocity to displacement under a constant twist (left Jacobian of SO(3)).
Eigen::Matrix3d se3_V(const Eigen::Vector3d& w) {
  const double t2 = w.squaredNorm();
  double a, b;
  if (t2 < 1e-6) {
    a = 0.5 - t2 / 24.0 + t2 * t2 / 720.0;
    b = 1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0;
  } else {
    const double t = std::sqrt(t2);
    a = (1.0 - std::cos(t)) / t2;
    b = (t - std::sin(t)) / (t2 * t);
  }
  const Eigen::Matrix3d W = skew(w);
  return Eigen::Matrix3d::Identity() + a * W + b * W * W;
}

// V(w)^-1 = 1 - 1/2 [w] + (1/t^2)(1 - t sin t / (2 (1 - cos t))) [w]^2.
Eigen::Matrix3d se3_V_inv(const Eigen::Vector3d& w) {
  const double t2 = w.squaredNorm();
  double c;
  if (t2 < 1e-6) {
    c = 1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0;
  } else {
    const double t = std::sqrt(t2);
    c = (1.0 - t * std::sin(t) / (2.0 * (1.0 - std::cos(t)))) / t2;
  }
  const Eigen::Matrix3d W = skew(w);
  return Eigen::Matrix3d::Identity() - 0.5 * W + c * W * W;
}

Eigen::Quaterniond quat_exp(const Eigen::Vector3d& w) {
  const double t2 = w.squaredNorm();
  double s, cw;
  if (t2 < 1e-6) {
    s = 0.5 - t2 / 48.0 + t2 * t2 / 3840.0;  // sin(t/2)/t
    cw = 1.0 - t2 / 8.0 + t2 * t2 / 384.0;   // cos(t/2)
  } else {
    const double t = std::sqrt(t2);
    s = std::sin(0.5 * t) / t;
    cw = std::cos(0.5 * t);
  }
  return Eigen::Quaterniond(cw, s * w.x(), s * w.y(), s * w.z());
}

Eigen::Vector3d quat_log(Eigen::Quaterniond q) {
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // the short way round
  const Eigen::Vector3d u = q.vec();
  const double s = u.norm();
  double k;  // angle / s
  if (s < 1e-6) {
    const double w = q.w();
    k = 2.0 / w * (1.0 - s * s / (3.0 * w * w));
  } else {
    k = 2.0 * std::atan2(s, q.w()) / s;
  }
  return k * u;
}

}  // namespace

void integrate(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
               const Eigen::Ref<const Eigen::VectorXd>& v, double dt,
               Eigen::Ref<Eigen::VectorXd> q_out) {
  assert(q.size() == model.nq && v.size() == model.nv && q_out.size() == model.nq);
  for (int i = 0; i < model.nbodies; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const int iq = model.q_index[ui];
    const int iv = model.v_index[ui];
    if (model.joint_type[ui] == JointType::kRevolute) {
      q_out[iq] = q[iq] + v[iv] * dt;
    } else {
      const Eigen::Quaterniond quat(q[iq + 3], q[iq + 4], q[iq + 5], q[iq + 6]);
      const Eigen::Vector3d nu = dt * v.segment<3>(iv);
      const Eigen::Vector3d w = dt * v.segment<3>(iv + 3);
      // X(dt) = X exp(xi): p += R V(w) nu, R = R exp([w])
      const Eigen::Vector3d p = q.segment<3>(iq) + quat.toRotationMatrix() * (se3_V(w) * nu);
      const Eigen::Quaterniond qn = (quat * quat_exp(w)).normalized();
      q_out.segment<3>(iq) = p;
      q_out[iq + 3] = qn.w();
      q_out[iq + 4] = qn.x();
      q_out[iq + 5] = qn.y();
      q_out[iq + 6] = qn.z();
    }
  }
}

void difference(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q0,
                const Eigen::Ref<const Eigen::VectorXd>& q1, Eigen::Ref<Eigen::VectorXd> v_out) {
  assert(q0.size() == model.nq && q1.size() == model.nq && v_out.size() == model.nv);
  for (int i = 0; i < model.nbodies; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const int iq = model.q_index[ui];
    const int iv = model.v_index[ui];
    if (model.joint_type[ui] == JointType::kRevolute) {
      v_out[iv] = q1[iq] - q0[iq];
    } else {
      const Eigen::Quaterniond a(q0[iq + 3], q0[iq + 4], q0[iq + 5], q0[iq + 6]);
      const Eigen::Quaterniond b(q1[iq + 3], q1[iq + 4], q1[iq + 5], q1[iq + 6]);
      const Eigen::Vector3d w = quat_log(a.conjugate() * b);
      const Eigen::Vector3d dp = a.toRotationMatrix().transpose() * (q1.segment<3>(iq) - q0.segment<3>(iq));
      v_out.segment<3>(iv) = se3_V_inv(w) * dp;
      v_out.segment<3>(iv + 3) = w;
    }
  }
}

void normalize(const Model& model, Eigen::Ref<Eigen::VectorXd> q) {
  for (int i = 0; i < model.nbodies; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    if (model.joint_type[ui] == JointType::kFree) {
      const int iq = model.q_index[ui];
      q.segment<4>(iq + 3).normalize();
    }
  }
}

Eigen::VectorXd neutral(const Model& model) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nq);
  for (int i = 0; i < model.nbodies; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    if (model.joint_type[ui] == JointType::kFree) q[model.q_index[ui] + 3] = 1.0;
  }
  return q;
}

}  // namespace legd::dynamics
