// Articulated-body algorithm (Featherstone, RBDA Table 7.1) in absolute coordinates: the
// articulated inertias of children are added to their parent's without transforms.
#include <cassert>

#include "legd/dynamics/dynamics.hpp"
#include "legd/dynamics/kinematics.hpp"

namespace legd::dynamics {

const Eigen::VectorXd& aba(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                           const Eigen::Ref<const Eigen::VectorXd>& v,
                           const Eigen::Ref<const Eigen::VectorXd>& tau) {
  assert(tau.size() == model.nv);
  forward_kinematics(model, data, q, v);
  compute_world_inertias(model, data);
  const int nb = model.nbodies;
  for (int i = 0; i < nb; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const SpatialInertia& I = data.I_W[ui];
    data.IA[ui] = I.matrix();
    data.pA[ui] = cross_force(data.v[ui], I * data.v[ui]);  // v x* I v
  }
  // Backward pass.
  for (int i = nb - 1; i >= 0; --i) {
    const auto ui = static_cast<std::size_t>(i);
    const int k = model.v_index[ui];
    const int p = model.parent[ui];
    const Matrix6d& IA = data.IA[ui];
    if (model.joint_type[ui] == JointType::kRevolute) {
      const auto s = data.S.col(k);
      data.U.col(k).noalias() = IA * s;                  // U = IA S
      const double Dinv = 1.0 / s.dot(data.U.col(k));    // D = S' U
      data.Dinv[k] = Dinv;
      data.u[k] = tau[k] - s.dot(data.pA[ui]);          // u = tau - S' pA
      if (p >= 0) {
        const auto up = static_cast<std::size_t>(p);
        const Vector6d Ui = data.U.col(k);
        // Ia = IA - U D^-1 U';  pa = pA + Ia c + U D^-1 u
        Matrix6d Ia = IA;
        Ia.noalias() -= (Dinv * Ui) * Ui.transpose();
        data.pA[up].noalias() += Ia * data.c[ui];
        data.pA[up] += data.pA[ui] + (Dinv * data.u[k]) * Ui;
        data.IA[up] += Ia;
      }
    } else {
      // Floating root: six dofs, S = X_WB; D = S' IA S is 6x6 SPD.
      const auto S6 = data.S.block<6, 6>(0, k);
      data.U.block<6, 6>(0, k).noalias() = IA * S6;
      const Matrix6d D = S6.transpose() * data.U.block<6, 6>(0, k);
      data.root_llt.compute(D);
      data.u.segment<6>(k) = tau.segment<6>(k) - S6.transpose() * data.pA[ui];
    }
  }
  // Forward pass.
  Vector6d a_grav;
  a_grav << -model.gravity, Eigen::Vector3d::Zero();
  for (int i = 0; i < nb; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const int k = model.v_index[ui];
    const int p = model.parent[ui];
    const Vector6d a_in = (p >= 0 ? data.a[static_cast<std::size_t>(p)] : a_grav) + data.c[ui];
    if (model.joint_type[ui] == JointType::kRevolute) {
      const double qdd = data.Dinv[k] * (data.u[k] - data.U.col(k).dot(a_in));
      data.ddq[k] = qdd;
      data.a[ui] = a_in + data.S.col(k) * qdd;
    } else {
      Vector6d rhs = data.u.segment<6>(k);
      rhs.noalias() -= data.U.block<6, 6>(0, k).transpose() * a_in;
      const Vector6d qdd = data.root_llt.solve(rhs);
      data.ddq.segment<6>(k) = qdd;
      data.a[ui] = a_in;
      data.a[ui].noalias() += data.S.block<6, 6>(0, k) * qdd;
    }
  }
  return data.ddq;
}

}  // namespace legd::dynamics
