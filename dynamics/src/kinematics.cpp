// Forward kinematics in absolute (world) coordinates: one forward pass over the parent array.
#include "legd/dynamics/kinematics.hpp"

#include <Eigen/Geometry>
#include <cassert>
#include <cmath>

namespace legd::dynamics {

namespace {

// R(q) of a unit quaternion stored (w, x, y, z).
inline Eigen::Matrix3d quat_to_R(double w, double x, double y, double z) {
  return Eigen::Quaterniond(w, x, y, z).toRotationMatrix();
}

}  // namespace

void forward_kinematics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q) {
  assert(q.size() == model.nq);
  assert(static_cast<int>(data.R_WB.size()) == model.nbodies && data.S.cols() == model.nv);
  for (int i = 0; i < model.nbodies; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const int p = model.parent[ui];
    const int k = model.v_index[ui];
    const int iq = model.q_index[ui];
    Eigen::Matrix3d& R = data.R_WB[ui];
    Eigen::Vector3d& pos = data.p_WB[ui];
    if (model.joint_type[ui] == JointType::kRevolute) {
      // R_PB = R_PJ Rot(axis, q) = R_PJ + sin(q) R_PJ[a] + (1 - cos q) R_PJ[a]^2 (Rodrigues).
      const double s = std::sin(q[iq]), cq = std::cos(q[iq]);
      const Eigen::Matrix3d R_PB = model.R_PJ[ui] + s * model.K1[ui] + (1.0 - cq) * model.K2[ui];
      if (p >= 0) {
        const auto up = static_cast<std::size_t>(p);
        R.noalias() = data.R_WB[up] * R_PB;
        pos.noalias() = data.p_WB[up] + data.R_WB[up] * model.p_PJ[ui];
      } else {
        R = R_PB;
        pos = model.p_PJ[ui];
      }
      // S = [p x a; a]: rotation about the axis a through the body origin p, seen at O.
      const Eigen::Vector3d a_W = R * model.axis[ui];
      data.S.col(k).head<3>() = pos.cross(a_W);
      data.S.col(k).tail<3>() = a_W;
    } else {
      // Free joint of the root: q = [p_WB, quat(w,x,y,z)]; S = X_WB (twist in B -> W at O).
      R = quat_to_R(q[iq + 3], q[iq + 4], q[iq + 5], q[iq + 6]);
      pos = q.segment<3>(iq);
      data.S.block<6, 6>(0, k) = motion_transform(R, pos);
    }
  }
  const auto nf = model.frames.size();
  for (std::size_t f = 0; f < nf; ++f) {
    const Frame& fr = model.frames[f];
    if (fr.body < 0) {
      data.R_WF[f] = fr.R_BF;
      data.p_WF[f] = fr.p_BF;
    } else {
      const auto b = static_cast<std::size_t>(fr.body);
      data.R_WF[f].noalias() = data.R_WB[b] * fr.R_BF;
      data.p_WF[f].noalias() = data.p_WB[b] + data.R_WB[b] * fr.p_BF;
    }
  }
}

void forward_kinematics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                        const Eigen::Ref<const Eigen::VectorXd>& v) {
  assert(v.size() == model.nv);
  forward_kinematics(model, data, q);
  for (int i = 0; i < model.nbodies; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const int p = model.parent[ui];
    const int k = model.v_index[ui];
    if (model.joint_type[ui] == JointType::kRevolute) {
      const Vector6d vJ = data.S.col(k) * v[k];
      if (p >= 0) {
        const auto up = static_cast<std::size_t>(p);
        data.v[ui] = data.v[up] + vJ;
        data.c[ui] = cross_motion(data.v[ui], vJ);  // Sdot qdot = v x S qdot
        data.a_drift[ui] = data.a_drift[up] + data.c[ui];
      } else {
        data.v[ui] = vJ;
        data.c[ui].setZero();  // v x v = 0
        data.a_drift[ui].setZero();
      }
    } else {
      data.v[ui].noalias() = data.S.block<6, 6>(0, k) * v.segment<6>(k);
      data.c[ui].setZero();  // d/dt (X_WB) v_B = v x v = 0
      data.a_drift[ui].setZero();
    }
  }
}

void compute_world_inertias(const Model& model, Data& data) {
  for (int i = 0; i < model.nbodies; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    data.I_W[ui] = SpatialInertia::from_body(model.mass[ui], model.com[ui], model.I_com[ui],
                                             data.R_WB[ui], data.p_WB[ui]);
  }
}

Vector6d frame_velocity(const Model& model, const Data& data, int frame, ReferenceFrame rf) {
  const Frame& fr = model.frames[static_cast<std::size_t>(frame)];
  Vector6d out = Vector6d::Zero();
  if (fr.body < 0) return out;
  const Vector6d& vb = data.v[static_cast<std::size_t>(fr.body)];
  const Eigen::Vector3d& p = data.p_WF[static_cast<std::size_t>(frame)];
  out.head<3>() = vb.head<3>() + vb.tail<3>().cross(p);
  out.tail<3>() = vb.tail<3>();
  if (rf == ReferenceFrame::kLocal) {
    const Eigen::Matrix3d& R = data.R_WF[static_cast<std::size_t>(frame)];
    out.head<3>() = R.transpose() * out.head<3>().eval();
    out.tail<3>() = R.transpose() * out.tail<3>().eval();
  }
  return out;
}

}  // namespace legd::dynamics
