#pragma once
// The HQP baseline of Xin et al. 2020, section 5.1: a whole-body controller after De Lasa
// et al. 2010 with the dimension reduction of Herzog et al. 2016 (the joint torques are
// eliminated through the equations of motion; docs/hqp.md). Decision variables
//   x = [qdd (18: base twist rate in base axes, 12 joint accelerations); lambda (3 per stance foot)]
// and strict priorities, one QP per level, null-space projectors between them:
//   1. dynamic consistency and contacts (hard):  M_b qdd + h_b = Jc_b' lambda  (the 6 base rows
//      of M qdd + h = B tau + Jc' lambda, which hold no torque),  Jc qdd + Jcdot qdot = 0,
//      friction pyramid and unilateral rows on lambda,  |M_j qdd + h_j - Jc_j' lambda| <= tau_max
//   2. torso:       J_b qdd + Jdot_b qdot = a_d - K_d e - D_d edot        (Table 2 gains, 1/s^2 and 1/s)
//   3. swing feet:  J_s qdd + Jdot_s qdot = a_s - K_s e_s - D_s edot_s    (only with a foot in swing)
//   4. least torque: tau = M_j qdd + h_j - Jc_j' lambda -> 0, with the tangential contact
//      forces sqrt(w) T lambda -> 0 in the same level (ours, `hqp.tangential_weight`: least
//      torque alone pushes the feet against each other, and MuJoCo's soft contacts creep
//      under such internal forces; docs/hqp.md)
// Three QPs with four feet down, four with a swing leg (Table 1). The command is the
// torque of the last level's x. The gains map errors to accelerations, not forces, so the
// disturbance estimate K_d e (section 5.1.2, reported as for impedance_qp) is mis-scaled by
// the robot's inertia: the paper's 1.6 N for a 30 N push.
//
// The dynamics terms, the contact points (the lowest point of each foot sphere along the
// contact normal) and the task targets are impedance_qp's (WholeBodyController::set_state,
// Targets, friction_rows): both controllers see the same quantities. Construction
// allocates; every per-tick call is real-time safe.

#include <array>

#include "legd/dynamics/model.hpp"
#include "legd/hqp/hierarchy.hpp"
#include "legd/impedance_qp/controller.hpp"
#include "legd/impedance_qp/types.hpp"

namespace legd::hqp {

using impedance_qp::kFeet;
using impedance_qp::kNj;
using impedance_qp::kNv;
using impedance_qp::Mat3;
using impedance_qp::StanceMask;
using impedance_qp::Targets;
using impedance_qp::Vec12;
using impedance_qp::Vec18;
using impedance_qp::Vec3;
using impedance_qp::Vec6;
using Vec19 = Eigen::Matrix<double, 19, 1>;

struct HqpSettings {
  Vec6 torso_stiffness = (Vec6() << 40, 40, 40, 60, 60, 60).finished();  ///< Table 2 [1/s^2]
  Vec6 torso_damping = (Vec6() << 9, 9, 9, 7, 7, 7).finished();         ///< Table 2 [1/s]
  Vec3 swing_stiffness = Vec3::Constant(400.0);  ///< ours (not in the paper) [1/s^2]
  Vec3 swing_damping = Vec3::Constant(40.0);     ///< ours [1/s]
  double mu = 0.6;                    ///< friction coefficient of the pyramid
  Vec3 normal = Vec3::UnitZ();        ///< contact normal (world, unit)
  double min_normal_force = 5.0;      ///< [N] (impedance_qp: 10; docs/hqp.md)
  bool inscribed_pyramid = false;     ///< edges at mu / sqrt(2)
  Vec12 torque_limit = Vec12::Constant(40.0);  ///< [Nm]
  double regularization = 1e-9;       ///< relative eps of the task QPs (hierarchy.hpp)
  /// w of the last level: |tau|^2 + w |T lambda|^2 [Nm^2/N^2] (0: least torque alone).
  double tangential_weight = 1.0;
  double estimate_time_constant = 0.05;  ///< [s] low-pass of the estimate K_d e
  double foot_radius = 0.031;          ///< [m]
  double foot_sphere_offset = 0.02325; ///< [m] sphere centre above the foot frame
};

/// Levels of the hierarchy (report indices).
enum Level : int { kConstraints = 0, kTorso = 1 };

class HqpController {
 public:
  /// Throws std::invalid_argument if the model is not a 4 x 3-joint floating-base robot
  /// with the foot frames {LEG}_FOOT. Not real-time safe.
  HqpController(dynamics::Model model, const HqpSettings& settings);

  HqpSettings& settings() noexcept { return s_; }
  const HqpSettings& settings() const noexcept { return s_; }

  // ---- one tick, in parts (bench_controllers times them) ----
  /// The dynamics terms and contact points (impedance_qp's set_state).
  void set_state(const Vec19& q, const Vec18& v) noexcept;
  /// The level-1 constraints and the tasks for the targets. False if the hierarchy cannot
  /// be set up (more stance feet than the capacity: never for a quadruped).
  bool setup(const Targets& targets) noexcept;
  /// QPs this tick: 3 with no foot in swing, 4 with one (or more) in swing.
  int level_count() const noexcept { return levels_; }
  /// QP_{i+1}: i = 0 the constraints, then torso, swing (if any), least torque.
  qp::Status solve_level(int i) noexcept;
  /// N_{i+1} after QP_{i+1} (i < level_count() - 1).
  void project_level(int i) noexcept;
  /// Torques from the final x, the disturbance estimate (advanced by dt).
  void finish(double dt) noexcept;
  /// All of it. False if setup failed (keep the safe command).
  bool update(const Vec19& q, const Vec18& v, const Targets& targets, double dt) noexcept;

  // ---- results ----
  const impedance_qp::WholeBodyController& terms() const noexcept { return terms_; }
  const Hierarchy& hierarchy() const noexcept { return h_; }
  StanceMask stance() const noexcept { return stance_; }
  int stance_count() const noexcept { return stance_count_; }
  const Vec12& tau() const noexcept { return tau_; }
  /// qdd and lambda (stance feet in foot order, 3 each) of the final x.
  Vec18 qdd() const noexcept { return h_.x().head<kNv>(); }
  VecX lambda() const noexcept { return h_.x().tail(3 * stance_count_); }
  /// First level whose QP did not return kOptimal (-1: none), its status.
  int failed_level() const noexcept { return failed_level_; }
  qp::Status status() const noexcept { return status_; }
  int iterations() const noexcept { return iterations_; }
  /// Torques were clamped (level 1 infeasible: the levels ran without inequalities).
  bool clamped() const noexcept { return clamped_; }
  /// Active set of the last level in impedance_qp's numbering: bit 5 f + r foot rows, bit
  /// 20 + j torque rows.
  std::uint64_t active_bits() const noexcept { return active_bits_; }
  const Vec6& torso_error() const noexcept { return e_b_; }       ///< x - x_d [m; rad] world
  const Vec6& torso_error_rate() const noexcept { return edot_b_; }
  const Vec3& foot_error(int f) const noexcept { return e_s_[static_cast<std::size_t>(f)]; }
  /// K_d e low-passed (world; units of the gains x the error: m/s^2, rad/s^2).
  const Vec6& disturbance() const noexcept { return F_filtered_; }
  /// The task of level i as built by setup (A x ~ b; level 0: E x = e).
  const MatTX& task_matrix(int i) const noexcept { return A_[static_cast<std::size_t>(i)]; }
  const VecT& task_target(int i) const noexcept { return b_[static_cast<std::size_t>(i)]; }
  const MatEX& constraint_equalities() const noexcept { return E_; }
  const VecE& constraint_equalities_rhs() const noexcept { return e_; }
  const MatIX& constraint_rows() const noexcept { return C_; }
  const VecI& constraint_lower() const noexcept { return lo_; }
  const VecI& constraint_upper() const noexcept { return hi_; }

 private:
  HqpSettings s_;
  impedance_qp::WholeBodyController terms_;
  Hierarchy h_;
  StanceMask stance_ = impedance_qp::kAllStance;
  StanceMask last_stance_ = 0xFFu;
  int stance_count_ = 4, levels_ = 3;
  MatEX E_;
  VecE e_;
  MatIX C_;
  VecI lo_, hi_;
  std::array<MatTX, kMaxLevels> A_{};
  std::array<VecT, kMaxLevels> b_{};
  std::array<int, kFeet> slot_foot_{};  // stance slot -> foot
  Vec18 v_ = Vec18::Zero();
  Vec12 tau_ = Vec12::Zero();
  Vec6 e_b_ = Vec6::Zero(), edot_b_ = Vec6::Zero(), F_filtered_ = Vec6::Zero();
  std::array<Vec3, kFeet> e_s_{};
  int failed_level_ = -1, iterations_ = 0;
  qp::Status status_ = qp::Status::kInvalidInput;
  bool clamped_ = false;
  std::uint64_t active_bits_ = 0;
};

/// impedance_qp settings for the terms (foot sphere, contact normal) of HQP settings.
impedance_qp::ControllerSettings terms_settings(const HqpSettings& s);

}  // namespace legd::hqp
