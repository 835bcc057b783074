// Composite-rigid-body algorithm (Featherstone, RBDA Table 6.2) in absolute coordinates, and
// the sparse L'DL factorisation of M along the dof-parent array (RBDA Tables 6.3-6.4).
#include "detail.hpp"
#include "legd/dynamics/dynamics.hpp"
#include "legd/dynamics/kinematics.hpp"

namespace legd::dynamics {

namespace detail {

void crba_passes(const Model& model, Data& data) {
  const int nb = model.nbodies;
  for (int i = 0; i < nb; ++i) data.I_C[static_cast<std::size_t>(i)] = data.I_W[static_cast<std::size_t>(i)];
  crba_from_body_inertias_in_IC(model, data);
}

void crba_from_body_inertias_in_IC(const Model& model, Data& data) {
  const int nb = model.nbodies;
  for (int i = nb - 1; i > 0; --i) {
    const int p = model.parent[static_cast<std::size_t>(i)];
    if (p >= 0) data.I_C[static_cast<std::size_t>(p)] += data.I_C[static_cast<std::size_t>(i)];
  }
  Eigen::MatrixXd& M = data.M;
  const Matrix6Xd& S = data.S;
  for (int i = nb - 1; i >= 0; --i) {
    const auto ui = static_cast<std::size_t>(i);
    const SpatialInertia& Ic = data.I_C[ui];
    const int k0 = model.v_index[ui];
    for (int k = k0 + model.joint_nv[ui] - 1; k >= k0; --k) {
      // F = I^c_i S_k (kept in registers as two 3-vectors); M(j, k) = S_j' F for every dof j
      // on the path to the root, walked body by body.
      const Eigen::Vector3d sv = S.col(k).head<3>(), sw = S.col(k).tail<3>();
      const Eigen::Vector3d fl = Ic.m * sv - Ic.h.cross(sw);
      const Eigen::Vector3d fa = Ic.h.cross(sv) + Ic.I * sw;
      for (int j = k0; j <= k; ++j) {  // earlier dofs of the same joint (free base)
        const double mjk = S.col(j).head<3>().dot(fl) + S.col(j).tail<3>().dot(fa);
        M(j, k) = mjk;
        M(k, j) = mjk;
      }
      for (int b = model.parent[ui]; b >= 0; b = model.parent[static_cast<std::size_t>(b)]) {
        const auto ub = static_cast<std::size_t>(b);
        const int j0 = model.v_index[ub];
        if (model.joint_type[ub] == JointType::kRevolute) {
          const double mjk = S.col(j0).head<3>().dot(fl) + S.col(j0).tail<3>().dot(fa);
          M(j0, k) = mjk;
          M(k, j0) = mjk;
        } else {
          // S = X_WB = [R, [p]R; 0, R]: X' F = [R' f; R' (n - p x f)]
          const Eigen::Matrix3d& R = data.R_WB[ub];
          const Eigen::Vector3d top = R.transpose() * fl;
          const Eigen::Vector3d bot = R.transpose() * (fa - data.p_WB[ub].cross(fl));
          for (int j = 0; j < 3; ++j) {
            M(j0 + j, k) = top[j];
            M(k, j0 + j) = top[j];
            M(j0 + 3 + j, k) = bot[j];
            M(k, j0 + 3 + j) = bot[j];
          }
        }
      }
    }
  }
}

}  // namespace detail

const Eigen::MatrixXd& crba(const Model& model, Data& data) {
  // Body inertias straight into the composite buffer (CRBA does not need I_W itself).
  for (int i = 0; i < model.nbodies; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    data.I_C[ui] = SpatialInertia::from_body(model.mass[ui], model.com[ui], model.I_com[ui],
                                             data.R_WB[ui], data.p_WB[ui]);
  }
  detail::crba_from_body_inertias_in_IC(model, data);
  return data.M;
}

const Eigen::MatrixXd& mass_matrix(const Model& model, Data& data,
                                   const Eigen::Ref<const Eigen::VectorXd>& q) {
  forward_kinematics(model, data, q);
  return crba(model, data);
}

void factorize_mass_matrix(const Model& model, Data& data) {
  // RBDA Table 6.3 (LTDL) on the upper triangle: LD(j, k) for j an ancestor of k holds
  // M(j, k) on entry and L(k, j) on exit; LD(k, k) holds D(k). Only the tree's non-zeros are
  // read or written, and the ancestors of dof i, an ancestor of k, are the rest of k's path.
  Eigen::MatrixXd& H = data.LD;
  const Eigen::MatrixXd& M = data.M;
  const int* path = model.dof_path.data();
  const int* off = model.dof_path_offset.data();
  for (int k = 0; k < model.nv; ++k) {
    H(k, k) = M(k, k);
    for (int e = off[k]; e < off[k + 1]; ++e) H(path[e], k) = M(path[e], k);
  }
  for (int k = model.nv - 1; k >= 0; --k) {
    double* __restrict col_k = &H(0, k);
    const double inv_d = 1.0 / col_k[k];
    for (int e = off[k]; e < off[k + 1]; ++e) {
      const int i = path[e];
      const double a = col_k[i] * inv_d;
      double* __restrict col_i = &H(0, i);
      for (int f = e; f < off[k + 1]; ++f) col_i[path[f]] -= a * col_k[path[f]];
      col_k[i] = a;
    }
  }
}

void solve_mass_matrix(const Model& model, const Data& data, Eigen::Ref<Eigen::VectorXd> x) {
  const Eigen::MatrixXd& H = data.LD;
  const int* path = model.dof_path.data();
  const int* off = model.dof_path_offset.data();
  const int n = model.nv;
  // L' y = b (RBDA Table 6.4, back-substitution); L(i, j) = H(j, i)
  for (int i = n - 1; i >= 0; --i) {
    const double xi = x[i];
    const double* col_i = &H(0, i);
    for (int e = off[i]; e < off[i + 1]; ++e) x[path[e]] -= col_i[path[e]] * xi;
  }
  for (int i = 0; i < n; ++i) x[i] /= H(i, i);
  // L x = z
  for (int i = 0; i < n; ++i) {
    const double* col_i = &H(0, i);
    double xi = x[i];
    for (int e = off[i]; e < off[i + 1]; ++e) xi -= col_i[path[e]] * x[path[e]];
    x[i] = xi;
  }
}

}  // namespace legd::dynamics
