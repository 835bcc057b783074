#include "legd/dynamics/whole_body.hpp"

#include <stdexcept>
#include <string>
#include <utility>

#include "detail.hpp"
#include "legd/dynamics/jacobians.hpp"
#include "legd/dynamics/kinematics.hpp"

namespace legd::dynamics {

WholeBodyTerms::WholeBodyTerms(const Model& model, std::vector<int> contacts, int base)
    : contact_frames(std::move(contacts)), base_frame(base) {
  const int nf = static_cast<int>(model.frames.size());
  for (int f : contact_frames) {
    if (f < 0 || f >= nf) throw std::invalid_argument("WholeBodyTerms: bad contact frame id " + std::to_string(f));
  }
  if (base < 0 || base >= nf) throw std::invalid_argument("WholeBodyTerms: bad base frame id " + std::to_string(base));
  J_contact.assign(contact_frames.size(), Matrix3Xd::Zero(3, model.nv));
  drift_contact.assign(contact_frames.size(), Eigen::Vector3d::Zero());
  J_base = Matrix6Xd::Zero(6, model.nv);
}

void compute_whole_body_terms(const Model& model, Data& data,
                              const Eigen::Ref<const Eigen::VectorXd>& q,
                              const Eigen::Ref<const Eigen::VectorXd>& v, WholeBodyTerms& out) {
  forward_kinematics(model, data, q, v);  // poses, S, twists, velocity products, drift accels
  compute_world_inertias(model, data);    // shared by CRBA and RNEA
  detail::crba_passes(model, data);
  detail::rnea_passes(model, data, nullptr, data.h);
  for (std::size_t c = 0; c < out.contact_frames.size(); ++c) {
    const int f = out.contact_frames[c];
    const Frame& fr = model.frames[static_cast<std::size_t>(f)];
    point_jacobian(model, data, fr.body, fr.p_BF, out.J_contact[c]);
    out.drift_contact[c] = frame_drift(model, data, f, ReferenceFrame::kWorldAligned).head<3>();
  }
  frame_jacobian(model, data, out.base_frame, ReferenceFrame::kWorldAligned, out.J_base);
  out.drift_base = frame_drift(model, data, out.base_frame, ReferenceFrame::kWorldAligned);
}

}  // namespace legd::dynamics
