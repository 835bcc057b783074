#pragma once
// MuJoCo 2.2.2 loading the same URDF as legd::dynamics, and the map between the two
// velocity conventions (docs/dynamics.md):
//   ours:   v  = [v_B (base frame), w_B (base frame), joints in our order]
//   MuJoCo: vm = [d/dt p_WB (world), w_B (base frame), joints in MuJoCo's order]
//   vm = T(q) v with T = blockdiag(R_WB, 1_3, P), so M = T' Mm T, J = Jm T, tau = T' taum,
//   and h = T' (hm + Mm Tdot v) with Tdot v = [R_WB (w_B x v_B); 0; 0].
//
// A floating base: MuJoCo's URDF importer welds the root link to the world unless the root
// is the child of a "floating" joint from a link named "world" (which becomes MuJoCo's world
// body). So the URDF text is loaded with such a link and joint inserted after <robot>,
// written to a temporary file and loaded with mj_loadXML directly, which keeps every
// number at full double precision (mj_saveLastXML would round to 6 digits).

#include <mujoco/mujoco.h>
#include <unistd.h>

#include <Eigen/Core>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "legd/dynamics/model.hpp"

namespace legd::dynamics::test {

using RowMatrixXd = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Position just after the opening <robot ...> tag, skipping XML comments; npos if none.
inline std::size_t after_robot_tag(const std::string& xml) {
  std::size_t pos = 0;
  while (true) {
    const std::size_t tag = xml.find("<robot", pos);
    const std::size_t comment = xml.find("<!--", pos);
    if (tag == std::string::npos) return std::string::npos;
    if (comment != std::string::npos && comment < tag) {
      const std::size_t end = xml.find("-->", comment + 4);
      if (end == std::string::npos) return std::string::npos;
      pos = end + 3;
      continue;
    }
    const std::size_t close = xml.find('>', tag);
    return close == std::string::npos ? close : close + 1;
  }
}

// Loads a URDF into MuJoCo. With `free_root` non-empty that root link is made floating:
// MuJoCo 2.2.2's URDF importer frees the root only as the child of a floating joint from a
// link named "world", so one (called kFreeJointName) is inserted into the text, which is
// loaded from a temporary file at full precision. Throws std::runtime_error.
inline constexpr const char* kFreeJointName = "legd_test_free";

inline mjModel* load_urdf_into_mujoco(const std::string& urdf_path, const std::string& free_root) {
  std::ifstream in(urdf_path);
  if (!in) throw std::runtime_error("cannot read " + urdf_path);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string xml = ss.str();
  if (!free_root.empty()) {
    const std::size_t at = after_robot_tag(xml);
    if (at == std::string::npos) throw std::runtime_error("no <robot> element in " + urdf_path);
    xml.insert(at, std::string("\n  <link name=\"world\"/>\n  <joint name=\"") + kFreeJointName +
                       "\" type=\"floating\"><parent link=\"world\"/><child link=\"" +
                       free_root + "\"/></joint>\n");
  }
  static int counter = 0;
  const auto tmp = std::filesystem::temp_directory_path() /
                   ("legd_mj_" + std::to_string(::getpid()) + "_" + std::to_string(++counter) +
                    ".urdf");
  { std::ofstream out(tmp); out << xml; }
  char err[1000] = "";
  mjModel* m = mj_loadXML(tmp.c_str(), nullptr, err, sizeof(err));
  std::filesystem::remove(tmp);
  if (m == nullptr) throw std::runtime_error(std::string("MuJoCo could not load: ") + err);
  return m;
}

class MujocoReference {
 public:
  MujocoReference(const Model& model, const std::string& urdf_path) : model_(model) {
    m_ = load_urdf_into_mujoco(urdf_path, model.floating_base ? model.body_names[0] : "");
    // Dynamics only: no contacts, constraints or passive forces.
    m_->opt.disableflags |= mjDSBL_CONSTRAINT | mjDSBL_CONTACT | mjDSBL_PASSIVE;
    m_->opt.enableflags |= mjENBL_ENERGY;
    for (int i = 0; i < 3; ++i) m_->opt.gravity[i] = model.gravity[i];
    d_ = mj_makeData(m_);
    if (m_->nv != model.nv || m_->nq != model.nq) throw std::runtime_error("MuJoCo nq/nv differ from ours");
    mj_dof_.assign(static_cast<std::size_t>(model.nv), -1);
    mj_qpos_.assign(static_cast<std::size_t>(model.nq), -1);
    for (int i = 0; i < model.nbodies; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      int jid;
      if (model.joint_type[ui] == JointType::kFree) {
        jid = mj_name2id(m_, mjOBJ_JOINT, kFreeJointName);
      } else {
        jid = mj_name2id(m_, mjOBJ_JOINT, model.joint_names[ui].c_str());
      }
      if (jid < 0) throw std::runtime_error("MuJoCo has no joint " + model.joint_names[ui]);
      const int n = model.joint_type[ui] == JointType::kFree ? 6 : 1;
      const int nqj = model.joint_type[ui] == JointType::kFree ? 7 : 1;
      for (int j = 0; j < n; ++j) mj_dof_[static_cast<std::size_t>(model.v_index[ui] + j)] = m_->jnt_dofadr[jid] + j;
      for (int j = 0; j < nqj; ++j) mj_qpos_[static_cast<std::size_t>(model.q_index[ui] + j)] = m_->jnt_qposadr[jid] + j;
    }
  }
  ~MujocoReference() {
    mj_deleteData(d_);
    mj_deleteModel(m_);
  }
  MujocoReference(const MujocoReference&) = delete;
  MujocoReference& operator=(const MujocoReference&) = delete;

  const mjModel* m() const { return m_; }
  mjData* d() const { return d_; }

  /// Sets qpos/qvel from our (q, v) and runs mj_forward. Returns T (vm = T v).
  Eigen::MatrixXd set_state(const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
    for (int i = 0; i < model_.nq; ++i) d_->qpos[mj_qpos_[static_cast<std::size_t>(i)]] = q[i];
    T_ = Eigen::MatrixXd::Zero(model_.nv, model_.nv);
    for (int k = 0; k < model_.nv; ++k) T_(mj_dof_[static_cast<std::size_t>(k)], k) = 1.0;
    Tdot_v_ = Eigen::VectorXd::Zero(model_.nv);
    if (model_.floating_base) {
      const Eigen::Matrix3d R =
          Eigen::Quaterniond(q[3], q[4], q[5], q[6]).normalized().toRotationMatrix();
      const int b = mj_dof_[0];
      T_.block<3, 3>(b, 0) = R;
      Tdot_v_.segment<3>(b) = R * v.segment<3>(3).cross(v.head<3>());
    }
    const Eigen::VectorXd vm = T_ * v;
    for (int i = 0; i < model_.nv; ++i) d_->qvel[i] = vm[i];
    for (int i = 0; i < model_.nv; ++i) d_->qfrc_applied[i] = 0.0;
    mj_forward(m_, d_);
    return T_;
  }

  /// M in our convention.
  Eigen::MatrixXd mass_matrix() const {
    RowMatrixXd Mm(model_.nv, model_.nv);
    mj_fullM(m_, Mm.data(), d_->qM);
    return T_.transpose() * Eigen::MatrixXd(Mm) * T_;
  }
  Eigen::MatrixXd mj_mass_matrix() const {
    RowMatrixXd Mm(model_.nv, model_.nv);
    mj_fullM(m_, Mm.data(), d_->qM);
    return Eigen::MatrixXd(Mm);
  }

  /// h = C v + g in our convention.
  Eigen::VectorXd nonlinear_effects() const {
    const Eigen::Map<const Eigen::VectorXd> hm(d_->qfrc_bias, model_.nv);
    return T_.transpose() * (hm + mj_mass_matrix() * Tdot_v_);
  }

  /// Our vdot from MuJoCo's forward dynamics under our generalized force tau.
  Eigen::VectorXd forward_dynamics(const Eigen::VectorXd& tau) {
    // tau = T' taum  =>  taum = T^-T tau
    const Eigen::VectorXd taum = T_.transpose().lu().solve(tau);
    for (int i = 0; i < model_.nv; ++i) d_->qfrc_applied[i] = taum[i];
    mj_forward(m_, d_);
    const Eigen::Map<const Eigen::VectorXd> am(d_->qacc, model_.nv);
    for (int i = 0; i < model_.nv; ++i) d_->qfrc_applied[i] = 0.0;
    return T_.lu().solve(am - Tdot_v_);  // vm_dot = T vdot + Tdot v
  }

  /// World-aligned 6 x nv Jacobian [lin; ang] of the origin of MuJoCo body `body`, ours.
  Eigen::MatrixXd body_jacobian(int body) const {
    RowMatrixXd jp(3, model_.nv), jr(3, model_.nv);
    mj_jac(m_, d_, jp.data(), jr.data(), d_->xpos + 3 * body, body);
    Eigen::MatrixXd J(6, model_.nv);
    J.topRows(3) = jp * T_;
    J.bottomRows(3) = jr * T_;
    return J;
  }

  /// Jdot v of the origin of `body`, world-aligned [classical linear acc; angular acc], for
  /// OUR zero acceleration (MuJoCo qacc = Tdot v), without gravity.
  Eigen::Matrix<double, 6, 1> body_drift(int body) {
    double g[3];
    for (int i = 0; i < 3; ++i) {
      g[i] = m_->opt.gravity[i];
      m_->opt.gravity[i] = 0.0;
    }
    for (int i = 0; i < model_.nv; ++i) d_->qacc[i] = Tdot_v_[i];
    mj_rnePostConstraint(m_, d_);
    double res[6];
    mj_objectAcceleration(m_, d_, mjOBJ_XBODY, body, res, 0);
    for (int i = 0; i < 3; ++i) m_->opt.gravity[i] = g[i];
    Eigen::Matrix<double, 6, 1> out;
    out << res[3], res[4], res[5], res[0], res[1], res[2];
    return out;
  }

  /// Twist of the origin of `body` in its own axes [linear; angular] (mj_objectVelocity,
  /// local), which is convention-free: the same physical velocity as ours.
  Eigen::Matrix<double, 6, 1> body_velocity_local(int body) const {
    double res[6];
    mj_objectVelocity(m_, d_, mjOBJ_XBODY, body, res, 1);
    Eigen::Matrix<double, 6, 1> out;
    out << res[3], res[4], res[5], res[0], res[1], res[2];
    return out;
  }

  int body_id(const std::string& name) const { return mj_name2id(m_, mjOBJ_BODY, name.c_str()); }

 private:
  const Model& model_;
  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  std::vector<int> mj_dof_, mj_qpos_;
  Eigen::MatrixXd T_;
  Eigen::VectorXd Tdot_v_;
};

}  // namespace legd::dynamics::test
