#pragma once
// Frame and point Jacobians and their drift terms. Real-time safe.
//
// J maps v to the twist of a frame F: [d/dt p_WF; w_WF] (kWorldAligned) or the same in F's
// axes (kLocal). The drift term is Jdot(q, v) v, i.e. d/dt (J(q(t)) v) along a motion with
// v constant (zero generalized acceleration), so that the frame's acceleration is
// J vdot + Jdot v: its linear part is the classical acceleration d2/dt2 p_WF (world-aligned)
// or R_WF' (d2/dt2 p_WF - w x d/dt p_WF) (local). See docs/dynamics.md.
//
// Jacobians need forward_kinematics(q); drift terms need forward_kinematics(q, v).
// Output buffers must be pre-sized (6 x nv or 3 x nv); columns of dofs that do not move
// the frame are set to zero.

#include <Eigen/Core>

#include "legd/dynamics/data.hpp"
#include "legd/dynamics/model.hpp"

namespace legd::dynamics {

/// 6 x nv Jacobian of frame `frame`.
void frame_jacobian(const Model& model, const Data& data, int frame, ReferenceFrame rf,
                    Eigen::Ref<Matrix6Xd> J);

/// 3 x nv world-aligned Jacobian of the point p_BP (body coordinates) of body `body`:
/// d/dt p_WP = J v.
void point_jacobian(const Model& model, const Data& data, int body, const Eigen::Vector3d& p_BP,
                    Eigen::Ref<Matrix3Xd> J);

/// 6 x nv Jacobian of body `body`'s frame (equivalent to a frame at the body origin).
void body_jacobian(const Model& model, const Data& data, int body, ReferenceFrame rf,
                   Eigen::Ref<Matrix6Xd> J);

/// Jdot v of frame `frame` (6), same convention as frame_jacobian.
Vector6d frame_drift(const Model& model, const Data& data, int frame, ReferenceFrame rf);

/// Jdot v of the point p_BP of body `body`: its classical acceleration at vdot = 0 (3, world).
Eigen::Vector3d point_drift(const Model& model, const Data& data, int body,
                            const Eigen::Vector3d& p_BP);

}  // namespace legd::dynamics
