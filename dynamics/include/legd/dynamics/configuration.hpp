#pragma once
// Configuration-space operations on the manifold R^3 x SO(3) x R^n (floating base) or R^n.
// Real-time safe except neutral(), which returns a new vector.
//
// integrate follows the base twist as a constant *body* twist for the time dt, i.e. the
// exponential map of SE(3): X_WB(dt) = X_WB exp(dt [v_B; w_B]). Joint angles add v dt. This
// is exact for motions with constant v in the convention of model.hpp (zero acceleration),
// which makes it the right curve for finite-difference checks of Jacobians and drift terms.

#include <Eigen/Core>

#include "legd/dynamics/model.hpp"

namespace legd::dynamics {

/// q_out = q (+) v dt. q_out may alias q. The quaternion of q_out is normalised.
void integrate(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
               const Eigen::Ref<const Eigen::VectorXd>& v, double dt,
               Eigen::Ref<Eigen::VectorXd> q_out);

/// v_out such that integrate(q0, v_out, 1) == q1 (the SE(3) logarithm for the base; the
/// rotation part is the short way round, angle in [0, pi]).
void difference(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q0,
                const Eigen::Ref<const Eigen::VectorXd>& q1, Eigen::Ref<Eigen::VectorXd> v_out);

/// Rescales the base quaternion of q to unit length (no-op for a fixed base).
void normalize(const Model& model, Eigen::Ref<Eigen::VectorXd> q);

/// The neutral configuration: base at the origin with identity orientation, joints at 0.
/// Not real-time safe (allocates).
Eigen::VectorXd neutral(const Model& model);

}  // namespace legd::dynamics
