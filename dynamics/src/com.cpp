#include "legd/dynamics/com.hpp"

#include "legd/dynamics/kinematics.hpp"

namespace legd::dynamics {

const Eigen::Vector3d& center_of_mass(const Model& model, Data& data,
                                      const Eigen::Ref<const Eigen::VectorXd>& q) {
  forward_kinematics(model, data, q);
  Eigen::Vector3d h = Eigen::Vector3d::Zero();
  for (int i = 0; i < model.nbodies; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    h += model.mass[ui] * (data.p_WB[ui] + data.R_WB[ui] * model.com[ui]);
  }
  data.p_WC = h / model.total_mass;
  return data.p_WC;
}

const Matrix3Xd& com_jacobian(const Model& model, Data& data,
                              const Eigen::Ref<const Eigen::VectorXd>& q) {
  forward_kinematics(model, data, q);
  // Subtree mass m_s and first moment h_s in data.I_C (rotational part unused here).
  const int nb = model.nbodies;
  for (int i = 0; i < nb; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    data.I_C[ui].m = model.mass[ui];
    data.I_C[ui].h = model.mass[ui] * (data.p_WB[ui] + data.R_WB[ui] * model.com[ui]);
  }
  for (int i = nb - 1; i >= 0; --i) {
    const int p = model.parent[static_cast<std::size_t>(i)];
    if (p >= 0) {
      data.I_C[static_cast<std::size_t>(p)].m += data.I_C[static_cast<std::size_t>(i)].m;
      data.I_C[static_cast<std::size_t>(p)].h += data.I_C[static_cast<std::size_t>(i)].h;
    }
  }
  // dof k moves its body's subtree: M d/dt c = sum m_j (v + w x c_j) = m_s v + w x h_s.
  const double inv_m = 1.0 / model.total_mass;
  Eigen::Vector3d h_total = Eigen::Vector3d::Zero();
  for (int k = 0; k < model.nv; ++k) {
    const auto& sub = data.I_C[static_cast<std::size_t>(model.dof_body[static_cast<std::size_t>(k)])];
    const auto s = data.S.col(k);
    data.J_com.col(k) = inv_m * (sub.m * s.head<3>() + s.tail<3>().cross(sub.h));
  }
  for (int i = 0; i < nb; ++i) {
    if (model.parent[static_cast<std::size_t>(i)] < 0) h_total += data.I_C[static_cast<std::size_t>(i)].h;
  }
  data.p_WC = inv_m * h_total;
  return data.J_com;
}

double kinetic_energy(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                      const Eigen::Ref<const Eigen::VectorXd>& v) {
  forward_kinematics(model, data, q, v);
  compute_world_inertias(model, data);
  double ke = 0.0;
  for (int i = 0; i < model.nbodies; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    ke += data.v[ui].dot(data.I_W[ui] * data.v[ui]);
  }
  return 0.5 * ke;
}

double potential_energy(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q) {
  forward_kinematics(model, data, q);
  double pe = 0.0;
  for (int i = 0; i < model.nbodies; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    pe -= model.mass[ui] * model.gravity.dot(data.p_WB[ui] + data.R_WB[ui] * model.com[ui]);
  }
  return pe;
}

}  // namespace legd::dynamics
