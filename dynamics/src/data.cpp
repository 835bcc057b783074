#include "legd/dynamics/data.hpp"

namespace legd::dynamics {

Data::Data(const Model& model) {
  const auto nb = static_cast<std::size_t>(model.nbodies);
  const auto nf = model.frames.size();
  const Eigen::Index nv = model.nv;
  R_WB.assign(nb, Eigen::Matrix3d::Identity());
  p_WB.assign(nb, Eigen::Vector3d::Zero());
  R_WF.assign(nf, Eigen::Matrix3d::Identity());
  p_WF.assign(nf, Eigen::Vector3d::Zero());
  S = Matrix6Xd::Zero(6, nv);
  v.assign(nb, Vector6d::Zero());
  c.assign(nb, Vector6d::Zero());
  a_drift.assign(nb, Vector6d::Zero());
  I_W.assign(nb, SpatialInertia{});
  I_C.assign(nb, SpatialInertia{});
  a.assign(nb, Vector6d::Zero());
  f.assign(nb, Vector6d::Zero());
  tau = Eigen::VectorXd::Zero(nv);
  h = Eigen::VectorXd::Zero(nv);
  g = Eigen::VectorXd::Zero(nv);
  M = Eigen::MatrixXd::Zero(nv, nv);
  LD = Eigen::MatrixXd::Zero(nv, nv);
  ddq = Eigen::VectorXd::Zero(nv);
  IA.assign(nb, Matrix6d::Zero());
  pA.assign(nb, Vector6d::Zero());
  U = Matrix6Xd::Zero(6, nv);
  u = Eigen::VectorXd::Zero(nv);
  Dinv = Eigen::VectorXd::Zero(nv);
  J_com = Matrix3Xd::Zero(3, nv);
}

}  // namespace legd::dynamics
