// Jacobians from the world-frame motion subspace: column k of a frame's Jacobian is S_k seen
// at the frame's origin, for the dofs on the path from the frame's body to the root.
#include "legd/dynamics/jacobians.hpp"

#include <cassert>

namespace legd::dynamics {

namespace {

inline int last_dof(const Model& model, int body) {
  const auto b = static_cast<std::size_t>(body);
  return model.v_index[b] + model.joint_nv[b] - 1;
}

// Calls fn(k) for every dof k that moves `body`: its own last dof and that dof's ancestors.
template <typename Fn>
inline void for_each_supporting_dof(const Model& model, int body, Fn&& fn) {
  const int kb = last_dof(model, body);
  fn(kb);
  const int* path = model.dof_path.data();
  const int end = model.dof_path_offset[static_cast<std::size_t>(kb) + 1];
  for (int e = model.dof_path_offset[static_cast<std::size_t>(kb)]; e < end; ++e) fn(path[e]);
}

// World-aligned 6 x nv Jacobian of a point p_W rigidly attached to `body`.
void jacobian_at(const Model& model, const Data& data, int body, const Eigen::Vector3d& p_W,
                 const Eigen::Matrix3d* R_local, Eigen::Ref<Matrix6Xd> J) {
  assert(J.cols() == model.nv);
  J.setZero();
  if (body < 0) return;
  const auto fill = [&](int k) {
    const auto s = data.S.col(k);
    const Eigen::Vector3d w = s.tail<3>();
    const Eigen::Vector3d lin = s.head<3>() + w.cross(p_W);  // v_P = v_O + w x p
    if (R_local != nullptr) {
      J.col(k).head<3>().noalias() = R_local->transpose() * lin;
      J.col(k).tail<3>().noalias() = R_local->transpose() * w;
    } else {
      J.col(k).head<3>() = lin;
      J.col(k).tail<3>() = w;
    }
  };
  for_each_supporting_dof(model, body, fill);
}

// d/dt (J v) at the point p_W of `body` with R the frame orientation (null: world-aligned).
Vector6d drift_at(const Data& data, int body, const Eigen::Vector3d& p_W,
                  const Eigen::Matrix3d* R_local) {
  Vector6d out = Vector6d::Zero();
  if (body < 0) return out;
  const Vector6d& vb = data.v[static_cast<std::size_t>(body)];
  const Vector6d& ab = data.a_drift[static_cast<std::size_t>(body)];
  const Eigen::Vector3d w = vb.tail<3>(), alpha = ab.tail<3>();
  const Eigen::Vector3d v_P = vb.head<3>() + w.cross(p_W);
  // classical acceleration of the body point at p: a_O + alpha x p + w x v_P
  const Eigen::Vector3d a_P = ab.head<3>() + alpha.cross(p_W) + w.cross(v_P);
  if (R_local != nullptr) {
    // d/dt (R' x) = R' (xdot - w x x)
    out.head<3>().noalias() = R_local->transpose() * (a_P - w.cross(v_P));
    out.tail<3>().noalias() = R_local->transpose() * alpha;
  } else {
    out.head<3>() = a_P;
    out.tail<3>() = alpha;
  }
  return out;
}

}  // namespace

void frame_jacobian(const Model& model, const Data& data, int frame, ReferenceFrame rf,
                    Eigen::Ref<Matrix6Xd> J) {
  const auto f = static_cast<std::size_t>(frame);
  jacobian_at(model, data, model.frames[f].body, data.p_WF[f],
              rf == ReferenceFrame::kLocal ? &data.R_WF[f] : nullptr, J);
}

void body_jacobian(const Model& model, const Data& data, int body, ReferenceFrame rf,
                   Eigen::Ref<Matrix6Xd> J) {
  const auto b = static_cast<std::size_t>(body);
  jacobian_at(model, data, body, data.p_WB[b],
              rf == ReferenceFrame::kLocal ? &data.R_WB[b] : nullptr, J);
}

void point_jacobian(const Model& model, const Data& data, int body, const Eigen::Vector3d& p_BP,
                    Eigen::Ref<Matrix3Xd> J) {
  assert(J.cols() == model.nv);
  J.setZero();
  if (body < 0) return;
  const auto b = static_cast<std::size_t>(body);
  const Eigen::Vector3d p_W = data.p_WB[b] + data.R_WB[b] * p_BP;
  for_each_supporting_dof(model, body, [&](int k) {
    const auto s = data.S.col(k);
    J.col(k) = s.head<3>() + s.tail<3>().cross(p_W);
  });
}

Vector6d frame_drift(const Model& model, const Data& data, int frame, ReferenceFrame rf) {
  const auto f = static_cast<std::size_t>(frame);
  return drift_at(data, model.frames[f].body, data.p_WF[f],
                  rf == ReferenceFrame::kLocal ? &data.R_WF[f] : nullptr);
}

Eigen::Vector3d point_drift(const Model& /*model*/, const Data& data, int body,
                            const Eigen::Vector3d& p_BP) {
  if (body < 0) return Eigen::Vector3d::Zero();
  const auto b = static_cast<std::size_t>(body);
  const Eigen::Vector3d p_W = data.p_WB[b] + data.R_WB[b] * p_BP;
  return drift_at(data, body, p_W, nullptr).head<3>();
}

}  // namespace legd::dynamics
