#pragma once
// Forward kinematics. Real-time safe: no allocation, no exceptions.
// Preconditions (debug-asserted): q.size() == nq, v.size() == nv, base quaternion unit.

#include <Eigen/Core>

#include "legd/dynamics/data.hpp"
#include "legd/dynamics/model.hpp"

namespace legd::dynamics {

/// Poses of all bodies and frames (data.R_WB, p_WB, R_WF, p_WF) and the motion subspace
/// data.S (6 x nv, world axes at the world origin).
void forward_kinematics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q);

/// As above plus body twists data.v, velocity products data.c and the drift
/// accelerations data.a_drift (generalized acceleration zero, no gravity).
void forward_kinematics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                        const Eigen::Ref<const Eigen::VectorXd>& v);

/// Body inertias about the world origin (data.I_W). Needs forward_kinematics(q).
void compute_world_inertias(const Model& model, Data& data);

/// Twist of frame F (needs forward_kinematics(q, v)): [d/dt p_WF; w_WF] world-aligned, or
/// the same expressed in F's axes for kLocal.
Vector6d frame_velocity(const Model& model, const Data& data, int frame, ReferenceFrame rf);

}  // namespace legd::dynamics
