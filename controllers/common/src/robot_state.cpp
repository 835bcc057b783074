#include "legd/controller_common/robot_state.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>
#include <string>

#include "legd/dynamics/urdf.hpp"

namespace legd::controller_common {

dynamics::Model load_model_in_host_order(const legd_robot_info& info, std::string_view who) {
  dynamics::Model model = dynamics::model_from_urdf_file(info.urdf_path);
  for (std::uint32_t i = 0; i < info.joint_count; ++i) {
    const int v = model.joint_v_index(info.joint_names[i]);
    if (v != 6 + static_cast<int>(i))
      throw std::runtime_error(std::string(who) + ": joint " + info.joint_names[i] + " is at v index " +
                               std::to_string(v) + " of " + info.urdf_path + ", expected " +
                               std::to_string(6 + i));
  }
  return model;
}

bool generalized_state(const legd_robot_state& st, int joints, Eigen::Ref<Eigen::VectorXd> q,
                       Eigen::Ref<Eigen::VectorXd> v) noexcept {
  if (joints < 0 || st.joint_count != static_cast<std::uint32_t>(joints) || st.base.valid == 0) return false;
  if (q.size() != 7 + joints || v.size() != 6 + joints) return false;
  if (!(st.period > 0.0) || !std::isfinite(st.period)) return false;
  Eigen::Quaterniond quat(st.base.q_WB[0], st.base.q_WB[1], st.base.q_WB[2], st.base.q_WB[3]);
  const double qn = quat.norm();
  if (!std::isfinite(qn) || qn < 0.5) return false;
  quat.coeffs() /= qn;
  const Eigen::Vector3d v_W(st.base.v_WB[0], st.base.v_WB[1], st.base.v_WB[2]);
  q.head<3>() = Eigen::Vector3d(st.base.p_WB[0], st.base.p_WB[1], st.base.p_WB[2]);
  q.segment<4>(3) << quat.w(), quat.x(), quat.y(), quat.z();
  v.head<3>() = quat.toRotationMatrix().transpose() * v_W;
  v.segment<3>(3) = Eigen::Vector3d(st.base.omega_B[0], st.base.omega_B[1], st.base.omega_B[2]);
  for (int i = 0; i < joints; ++i) {
    if (st.joint_valid[i] == 0) return false;
    q[7 + i] = st.q[i];
    v[6 + i] = st.dq[i];
  }
  return q.allFinite() && v.allFinite();
}

void write_task_errors(legd_controller_status& s, const Eigen::Matrix<double, 6, 1>& e,
                       const Eigen::Matrix<double, 6, 1>& edot, const Eigen::Matrix3d& R_WB,
                       const std::array<Eigen::Vector3d, 4>& foot_error, unsigned stance) noexcept {
  const Eigen::Vector3d w_err_B = R_WB.transpose() * (-edot.tail<3>());
  for (int i = 0; i < 3; ++i) {
    s.torso_position_error[i] = -e[i];
    s.torso_orientation_error[i] = -e[3 + i];
    s.torso_velocity_error[i] = -edot[i];
    s.torso_velocity_error[3 + i] = w_err_B[i];
  }
  for (int f = 0; f < 4; ++f) {
    for (int i = 0; i < 3; ++i) s.swing_foot_error[f][i] = -foot_error[static_cast<std::size_t>(f)][i];
    s.contact[f] = ((stance >> f) & 1u) != 0 ? 1 : 0;
  }
}

}  // namespace legd::controller_common
