#pragma once
// Internal passes shared by the public algorithms and the per-tick bundle (not installed).

#include <Eigen/Core>

#include "legd/dynamics/data.hpp"
#include "legd/dynamics/model.hpp"

namespace legd::dynamics::detail {

/// RNEA forward + backward passes given forward_kinematics(q, v) and world inertias.
/// a == nullptr means zero generalized acceleration. Writes tau.
void rnea_passes(const Model& model, Data& data, const double* a, Eigen::Ref<Eigen::VectorXd> tau);

/// CRBA given world inertias: composite inertias data.I_C and data.M.
void crba_passes(const Model& model, Data& data);

/// CRBA with data.I_C holding the body (not yet composite) inertias on entry.
void crba_from_body_inertias_in_IC(const Model& model, Data& data);

}  // namespace legd::dynamics::detail
