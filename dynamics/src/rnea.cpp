// Recursive Newton-Euler in absolute coordinates (Featherstone, RBDA Table 5.1 with all
// quantities in W at O): no coordinate transforms between bodies are needed.
#include <cassert>

#include "detail.hpp"
#include "legd/dynamics/dynamics.hpp"
#include "legd/dynamics/kinematics.hpp"

namespace legd::dynamics {

namespace detail {

void rnea_passes(const Model& model, Data& data, const double* a, Eigen::Ref<Eigen::VectorXd> tau) {
  // Gravity as a fictitious base acceleration a_0 = -g (uniform field: same at every point).
  Vector6d a_grav;
  a_grav << -model.gravity, Eigen::Vector3d::Zero();
  const int nb = model.nbodies;
  for (int i = 0; i < nb; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const int p = model.parent[ui];
    const int k = model.v_index[ui];
    // eq. (5.7): a_i = a_p + S_i qddot_i + v_i x S_i qdot_i
    Vector6d acc = (p >= 0 ? data.a[static_cast<std::size_t>(p)] : a_grav) + data.c[ui];
    if (a != nullptr) {
      if (model.joint_type[ui] == JointType::kRevolute) {
        acc.noalias() += data.S.col(k) * a[k];
      } else {
        acc.noalias() += data.S.block<6, 6>(0, k) * Eigen::Map<const Vector6d>(a + k);
      }
    }
    data.a[ui] = acc;
    // eq. (5.9): f_i = I_i a_i + v_i x* I_i v_i
    const SpatialInertia& I = data.I_W[ui];
    data.f[ui] = I * acc + cross_force(data.v[ui], I * data.v[ui]);
  }
  for (int i = nb - 1; i >= 0; --i) {
    const auto ui = static_cast<std::size_t>(i);
    const int k = model.v_index[ui];
    if (model.joint_type[ui] == JointType::kRevolute) {
      tau[k] = data.S.col(k).dot(data.f[ui]);
    } else {
      tau.segment<6>(k).noalias() = data.S.block<6, 6>(0, k).transpose() * data.f[ui];
    }
    const int p = model.parent[ui];
    if (p >= 0) data.f[static_cast<std::size_t>(p)] += data.f[ui];
  }
}

}  // namespace detail

const Eigen::VectorXd& rnea(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                            const Eigen::Ref<const Eigen::VectorXd>& v,
                            const Eigen::Ref<const Eigen::VectorXd>& a) {
  assert(a.size() == model.nv);
  forward_kinematics(model, data, q, v);
  compute_world_inertias(model, data);
  detail::rnea_passes(model, data, a.data(), data.tau);
  return data.tau;
}

const Eigen::VectorXd& nonlinear_effects(const Model& model, Data& data,
                                         const Eigen::Ref<const Eigen::VectorXd>& q,
                                         const Eigen::Ref<const Eigen::VectorXd>& v) {
  forward_kinematics(model, data, q, v);
  compute_world_inertias(model, data);
  detail::rnea_passes(model, data, nullptr, data.h);
  return data.h;
}

const Eigen::VectorXd& gravity_vector(const Model& model, Data& data,
                                      const Eigen::Ref<const Eigen::VectorXd>& q) {
  forward_kinematics(model, data, q);
  // With v = 0 and vdot = 0 every body accelerates at -g: f_i = I_i [-g; 0] = m_i [-g; c_i x -g].
  const Eigen::Vector3d mg = -model.gravity;
  const int nb = model.nbodies;
  for (int i = 0; i < nb; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const Eigen::Vector3d c_W = data.p_WB[ui] + data.R_WB[ui] * model.com[ui];
    data.f[ui].head<3>() = model.mass[ui] * mg;
    data.f[ui].tail<3>() = model.mass[ui] * c_W.cross(mg);
  }
  for (int i = nb - 1; i >= 0; --i) {
    const auto ui = static_cast<std::size_t>(i);
    const int k = model.v_index[ui];
    if (model.joint_type[ui] == JointType::kRevolute) {
      data.g[k] = data.S.col(k).dot(data.f[ui]);
    } else {
      data.g.segment<6>(k).noalias() = data.S.block<6, 6>(0, k).transpose() * data.f[ui];
    }
    const int p = model.parent[ui];
    if (p >= 0) data.f[static_cast<std::size_t>(p)] += data.f[ui];
  }
  return data.g;
}

}  // namespace legd::dynamics
