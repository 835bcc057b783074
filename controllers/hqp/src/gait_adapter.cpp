#include "legd/hqp/gait_adapter.hpp"

#include <array>
#include <cmath>

namespace legd::hqp {

namespace {

std::array<Eigen::Vector3d, locomotion::kFeet> measured_feet(const impedance_qp::WholeBodyController& c) noexcept {
  std::array<Eigen::Vector3d, locomotion::kFeet> feet;
  for (int f = 0; f < locomotion::kFeet; ++f) feet[static_cast<std::size_t>(f)] = c.p_foot(f);
  return feet;
}

}  // namespace

void GaitAdapter::reset(double t, const impedance_qp::WholeBodyController& c) noexcept {
  const Eigen::Matrix3d& R = c.R_WB();
  Eigen::Vector3d start = c.p_com();
  start.z() = c.p_WB().z();
  gait_.reset(t, measured_feet(c), start, std::atan2(R(1, 0), R(0, 0)));
}

const impedance_qp::Targets& GaitAdapter::update(double t, const legd_command& command,
                                                 const impedance_qp::WholeBodyController& c,
                                                 const legd_contact_state* contact) noexcept {
  const locomotion::GaitTargets& g =
      gait_.update(t, impedance_qp::gait_command(command), impedance_qp::gait_measurement(c, contact));
  // The HQP's torso task is the base's (its levels are the paper's): the base is placed so
  // that the COM lands on the walk's COM target.
  targets_ = impedance_qp::make_targets(g, c.p_com() - c.p_WB(), false);
  return targets_;
}

}  // namespace legd::hqp
