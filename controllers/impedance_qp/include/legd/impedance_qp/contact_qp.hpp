#pragma once
// The single QP of the paper, section 4, eq. (30)-(39), over the 12 joint torques.
//
//   minimize    1/2 |P B tau - tau_m|^2 + epsilon/2 |tau|^2                     eq. (37)
//   subject to  n . lambda_i >= f_min                     (unilateral, eq. 30, with a margin)
//               |t_j . lambda_i| <= mu n . lambda_i, j=1,2 (4-edge friction pyramid, eq. 31)
//               -tau_max <= tau <= tau_max                 (eq. 32)
//   with lambda = A tau + rho from ProjectedDynamics (eq. 35), for every stance foot i.
//
// tau_m is the motion-space torque P (Jb' Fb + sum Js' Fs) (eq. 25 before the (P B)^+): the
// QP's unconstrained minimiser is then ((PB)'PB + epsilon)^-1 (PB)' tau_m, i.e. eq. (25)'s
// (P B)^+ tau_m up to the regularisation. epsilon > 0 is ours: (P B)' P B = B' P B has a null
// space (the internal contact forces), so the Hessian of (37) alone is only PSD and the
// Goldfarb-Idnani method needs it positive definite. epsilon picks the least-torque
// distribution of the internal forces and shrinks the tracked part by s^2/(s^2 + epsilon).
//
// Internal forces (ours): the null space of B'P B is exactly the set of joint torques that
// change the contact forces but not the motion. Least torque (epsilon alone) is a poor
// choice there: it pushes the feet apart, and on a real (or soft, simulated) contact a
// sustained tangential force makes the stance feet creep until the legs stretch. So the
// cost also has w/2 |T (A N tau + lambda_r)|^2, T the tangents of every stance foot, N the
// projector onto the null space of B'P B and lambda_r the forces of the tracking solution:
// it only moves tau inside that null space (no tracking is traded), toward the least
// tangential contact forces.
//
// Swing null-space variant (eq. 38-39), when swing Jacobians are given: the cost becomes
// 1/2 |N_s (P B tau - tau_m)|^2 + epsilon/2 |tau|^2, N_s = I - Js^+ Js, and the command is
// tau = tau* + tau_s with tau_s = (P B)^+ (I - N_s) tau_m (the swing part mapped to joint
// torques through eq. 24; the paper's (I - N_s) tau_m has base entries that no joint can
// produce). The constraints are imposed on the final tau = tau* + tau_s, not on tau*
// (otherwise the added swing torques could break the friction cone).
//
// Failure (ours): when the solver does not return kOptimal, the same cost is minimised under
// ever looser constraints (no friction rows and unilateral >= 0; then the torque bounds
// alone, always feasible); result().status keeps the full problem's status.
//
// Constraint numbering (telemetry active-set bits): rows 5 f + r for foot f (LF, RF, LH,
// RH) and r = 0 unilateral, 1/2 pyramid -/+ t1, 3/4 pyramid -/+ t2; bits 20 + j the torque
// bound of joint j (either side). Rows of swing feet are switched off (-inf, +inf).
//
// Construction allocates; solve is real-time safe.

#include "legd/impedance_qp/projection.hpp"
#include "legd/impedance_qp/types.hpp"
#include "legd/qp/problem.hpp"
#include "legd/qp/solver.hpp"

#include <array>
#include <cstdint>

namespace legd::impedance_qp {

struct ContactQpSettings {
  double mu = 0.6;                    ///< friction coefficient used by the controller
  Vec3 normal = Vec3::UnitZ();        ///< contact normal (world), any non-zero length
  double min_normal_force = 10.0;     ///< [N] f_min
  bool inscribed_pyramid = false;     ///< true: edges at mu / sqrt(2) (inside the cone)
  /// [N] Friction only from the normal force beyond this: |t . lambda| <= mu (n . lambda -
  /// reserve). A foot at the least normal force (just landed, loading, or about to lift)
  /// is then asked for no tangential force, which it could not carry where the real contact
  /// force differs from the model's (the default is min_normal_force's); 0: the plain
  /// pyramid.
  double friction_reserve = 10.0;
  Vec12 torque_limit = Vec12::Constant(40.0);  ///< [Nm] per joint
  double regularization = 1e-4;       ///< epsilon (dimensionless: Nm^2 per Nm^2)
  /// w of the internal-force term (ours): w/2 |T lambda|^2 over the tangential contact
  /// forces, restricted to the null space of B'P B so that it never trades off tracking.
  /// [Nm^2 / N^2]; 0: off (then epsilon alone picks the internal forces: least torque).
  double tangential_weight = 1e-2;
  /// w_n of the unloading term (ours): w_n/2 (1 - load_f)^2 (n . lambda_f)^2 for each stance
  /// foot with a load factor below 1 (set_loads), in the same null space: a foot about to
  /// lift is unloaded by the internal forces before it leaves, one that just landed takes
  /// its share gradually, so no contact force steps at a lift-off or a touch-down.
  /// [Nm^2 / N^2]; 0: off.
  double unload_weight = 0.1;
  /// [N/m] k of the foothold hold (ours): the tangential term's target for each stance foot
  /// is +k d_t instead of 0, d_t the tangential part of the foot's slide since it joined
  /// the stance (set_foot_offsets, at most kHoldRange). A contact that creeps (soft, or
  /// slippery, under a sustained tangential force) moves against its ground force, so this
  /// internal force drives a crept foot back to its foothold; on a contact that holds it
  /// never builds up. It moves internal forces only: a slide of all feet together, or a
  /// rotation of the stance (the base estimate's errors, not a slide), asks nothing.
  /// Needs tangential_weight > 0; 0: off.
  double hold_stiffness = 0.0;
};

/// [m] Largest foothold displacement the hold acts on (beyond it the foot is lost or re-placed).
inline constexpr double kHoldRange = 0.02;

/// Orthonormal tangents (t1, t2) of a unit normal n (t1 along world x projected on the plane,
/// or world y when n is close to x); t1 x t2 = n.
void tangent_basis(const Vec3& n, Vec3& t1, Vec3& t2) noexcept;

/// The 5 rows C of one foot's unilateral + pyramid constraints, C lambda >= lower.
/// n unit normal, t1, t2 tangents; mu_edge the pyramid slope (mu, or mu / sqrt(2));
/// reserve [N]: the pyramid's apex at n . lambda = reserve (ContactQpSettings).
void friction_rows(double mu_edge, const Vec3& n, const Vec3& t1, const Vec3& t2, double f_min,
                   Eigen::Matrix<double, 5, 3>& C, Eigen::Matrix<double, 5, 1>& lower,
                   double reserve = 0.0) noexcept;

struct ContactQpResult {
  Vec12 tau = Vec12::Zero();            ///< [Nm] final joint torques
  VecK lambda;                          ///< [N] contact forces of the stance feet (stacked)
  double cost = 0.0;                    ///< 1/2 |(N_s)(P B tau - tau_m)|^2 at tau
  qp::Status status = qp::Status::kInvalidInput;
  int iterations = 0;
  std::uint64_t active_bits = 0;        ///< see the numbering above
  int active_count = 0;
  bool fallback = false;                ///< the QP failed: tau is from a relaxed problem (relaxation)
  /// 0: the QP's solution; after a failure 1: without friction rows and f_min, 2: torque
  /// bounds only, 3: the clamped unconstrained minimiser.
  int relaxation = 0;
};

class ContactQp {
 public:
  explicit ContactQp(const ContactQpSettings& settings);

  ContactQpSettings& settings() noexcept { return settings_; }
  const ContactQpSettings& settings() const noexcept { return settings_; }

  /// Builds and solves the QP. stance: which feet are stacked in pd's Jc (in foot order);
  /// tau_m: motion-space torque (18); Js: stacked swing-foot Jacobians for the null-space
  /// variant (0 rows: plain eq. 37). Real-time safe.
  const ContactQpResult& solve(const ProjectedDynamics& pd, const Mat18& M, const Vec18& h,
                               StanceMask stance, const Vec18& tau_m, const MatK18& Js) noexcept;

  /// Load factors of the feet (LF, RF, LH, RH) for the next solve: 1 fully loaded, 0 to be
  /// unloaded (unload_weight). Real-time safe.
  void set_loads(const std::array<double, kFeet>& loads) noexcept { loads_ = loads; }
  /// Displacements of the feet (LF, RF, LH, RH) from their footholds, world, for the next
  /// solve (hold_stiffness; swing feet ignored). Real-time safe.
  void set_foot_offsets(const std::array<Vec3, kFeet>& d) noexcept { offsets_ = d; }

  const ContactQpResult& result() const noexcept { return result_; }
  const qp::Problem& problem() const noexcept { return problem_; }
  /// The contact-force map of the last solve (lambda = A tau + rho).
  const MatK12& A() const noexcept { return A_; }
  const VecK& rho() const noexcept { return rho_; }

 private:
  ContactQpSettings settings_;
  qp::Problem problem_;
  qp::Solver solver_;
  ContactQpResult result_;
  MatK12 A_;
  VecK rho_;
  StanceMask last_stance_ = 0xFFu;
  std::array<double, kFeet> loads_{1.0, 1.0, 1.0, 1.0};
  std::array<Vec3, kFeet> offsets_{};
};

/// (P B)^+ x for a motion-space vector x (eq. 24): the joint torques (12) whose motion-space
/// image is closest to x, least-norm. Eigenvalues of B'PB below `tolerance` count as zero.
Vec12 motion_to_joint_torque(const Mat18& P, const Vec18& x, double tolerance = 1e-9) noexcept;

}  // namespace legd::impedance_qp
