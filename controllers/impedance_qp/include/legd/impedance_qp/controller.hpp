#pragma once
// The whole-body controller of Xin et al. 2020 on one ANYmal-class model: per tick
//   terms (M, h, Jacobians)  ->  projection (P, Mc; eq. 3-9)
//   -> torso 6-D and swing-foot 3-D impedance in motion space (eq. 15-18)
//   -> tau_m = P (Jb' Fb + sum Js' Fs) (eq. 25) with optional compensation (eq. 26, 29)
//   -> QP (eq. 37, or 38-39) -> joint torques.
// The contact point of a foot is the lowest point of its foot sphere along the contact
// normal, a point of the shank body recomputed every tick (docs/controller.md).
//
// Construction (from a Model) allocates; every per-tick call is real-time safe.

#include "legd/controller/plugin_api.h"
#include "legd/dynamics/data.hpp"
#include "legd/dynamics/model.hpp"
#include "legd/dynamics/whole_body.hpp"
#include "legd/impedance_qp/contact_qp.hpp"
#include "legd/locomotion/static_walk.hpp"
#include "legd/impedance_qp/projection.hpp"
#include "legd/impedance_qp/types.hpp"

#include <array>
#include <memory>
#include <string>

namespace legd::impedance_qp {

struct ControllerSettings {
  Vec6 torso_stiffness = (Vec6() << 1000, 800, 1000, 200, 200, 200).finished();  ///< Table 3 [N/m, Nm/rad]
  Vec6 torso_damping = (Vec6() << 250, 250, 250, 10, 10, 10).finished();        ///< Table 3 [N s/m, Nm s/rad]
  Vec3 swing_stiffness = Vec3::Constant(250.0);  ///< Table 3 [N/m]
  Vec3 swing_damping = Vec3::Constant(20.0);     ///< Table 3 [N s/m]
  double lambda_damping = 1e-4;   ///< relative damping of the robust inverse for Lambda_c
  ContactQpSettings qp;
  bool swing_null_space = false;  ///< eq. (38)-(39) instead of (37)
  bool compensation = false;      ///< eq. (29) on
  double estimate_time_constant = 0.05;  ///< [s] low-pass of F_hat = K_d e
  double compensation_ramp = 0.5;        ///< [s] blend-in of the latched F_hat
  /// [s] walking: when compensation switches on, F_hat is averaged over this window (one
  /// gait cycle, so the gait's own periodic torso error averages out) and the mean latched;
  /// 0: the instantaneous F_hat of the switch-on tick (docs/controller.md).
  double latch_window = 2.8;
  double latch_window_stand = 0.1;       ///< [s] the same while standing (Targets::walking false)
  /// Re-latches after the first: each waits relatch_delay after the ramp, averages the whole
  /// estimate (compensation + residual K_d e) over a new window at the compensated
  /// operating point, and ramps from the old latched value to the new one. 0: eq. (29) as
  /// printed (one latch).
  int relatch = 0;
  double relatch_delay = 1.0;  ///< [s] settling of the impedance after a ramp, before a re-latch window
  double foot_radius = 0.031;            ///< [m] foot sphere radius
  double foot_sphere_offset = 0.02325;   ///< [m] sphere centre above the foot frame (its z)
  std::array<std::string, kFeet> foot_frames{"LF_FOOT", "RF_FOOT", "LH_FOOT", "RH_FOOT"};
  std::string base_frame = "base";
  /// The torso task's x and y rows track the centre of mass (J_com) instead of the base
  /// origin; z and the orientation stay the base's. The gait plans the COM, and a swing
  /// leg moves the COM against the base: tracking the COM directly keeps the ZMP where the
  /// gait planned it (docs/controller.md, "Static walk").
  bool com_task = true;
};

/// Desired motion of one tick (world frame).
struct Targets {
  StanceMask stance = kAllStance;
  Vec3 p_WB = Vec3::Zero(), v_WB = Vec3::Zero(), a_WB = Vec3::Zero();  ///< base origin
  Mat3 R_WB = Mat3::Identity();
  Vec3 w_WB = Vec3::Zero(), dw_WB = Vec3::Zero();  ///< angular velocity / acceleration, world
  std::array<Vec3, kFeet> foot{}, foot_vel{}, foot_acc{};  ///< swing-foot contact points
  bool walking = false;  ///< the gait is walking (any phase but stand): selects the latch window
  std::array<double, kFeet> load{1.0, 1.0, 1.0, 1.0};  ///< stance feet's load factors (ContactQp::set_loads)
};

/// The tasks for the gait's targets. com_task: x, y are the gait's COM target itself (the
/// controller's torso task tracks the COM there); otherwise the base origin is placed so that
/// the COM lands on it, with com_offset = p_COM - p_WB of this tick taken as constant. z is
/// the gait's base height; the torso is level with the gait's heading; walking unless the
/// gait's phase is stand.
Targets make_targets(const locomotion::GaitTargets& g, const Vec3& com_offset, bool com_task) noexcept;

class WholeBodyController;

/// What the walk measures of the robot at the controller's current state (set_state): the
/// feet and their velocities from the kinematics, the COM and the velocity the rigid base
/// gives it (v_WB + w x (p_COM - p_WB): the legs' own motion left out, so a swinging leg does
/// not read as a push), and the host's measured contacts (nullptr or measured_valid 0: none).
locomotion::GaitMeasurement gait_measurement(const WholeBodyController& c, const legd_contact_state* contact) noexcept;

/// The walk's command from the host's (plugin ABI): mode WALK walks, any other stands.
locomotion::GaitCommand gait_command(const legd_command& command) noexcept;

class WholeBodyController {
 public:
  /// Throws std::invalid_argument if the model is not a 4 x 3-joint floating-base robot
  /// with the named frames. Not real-time safe.
  WholeBodyController(dynamics::Model model, const ControllerSettings& settings);

  ControllerSettings& settings() noexcept { return s_; }
  const ControllerSettings& settings() const noexcept { return s_; }
  const dynamics::Model& model() const noexcept { return model_; }

  /// q = [p_WB, quat (w, x, y, z), 12 joints], v = [v_B, w_B (base frame), 12 rates].
  /// Computes the dynamics terms and every foot's contact point, Jacobian and drift.
  void set_state(const Eigen::Matrix<double, 19, 1>& q, const Vec18& v) noexcept;
  /// Projection and impedance: P, Mc and tau_m for the targets (needs set_state).
  /// Returns false if the contact Jacobian is rank deficient.
  bool compute_motion_torque(const Targets& targets) noexcept;
  /// The QP on the motion torque of compute_motion_torque.
  const ContactQpResult& solve_qp() noexcept;
  /// All three. Returns false if no torque could be computed (keep the previous/safe one).
  bool update(const Eigen::Matrix<double, 19, 1>& q, const Vec18& v, const Targets& targets,
              double dt) noexcept;

  /// Disturbance estimate: advances the low-pass of F_hat = K_d e (eq. 26, practical form of
  /// section 5.1.2) by dt and handles the compensation latch and ramp. Called by update.
  /// When compensation switches on, the filtered F_hat is averaged over the latch window
  /// (latch_window walking, latch_window_stand standing, chosen at the window's first tick
  /// by the last targets' `walking`), the mean is latched (eq. 29) and then ramped in over
  /// compensation_ramp; `relatch` times more, after relatch_delay, the estimate is averaged
  /// and latched again. Switching off drops it, also in the middle of a window.
  void update_estimate(double dt) noexcept;

  // ---- results of the last tick ----
  const Mat18& M() const noexcept { return M_; }
  const Vec18& h() const noexcept { return h_; }
  const ProjectedDynamics& projection() const noexcept { return pd_; }
  const MatK18& Jc() const noexcept { return Jc_; }
  const VecK& Jc_drift() const noexcept { return Jc_drift_; }
  const Mat6x18& J_base() const noexcept { return J_base_; }
  /// The torso task's Jacobian: J_base with its x, y rows the COM's when com_task.
  const Mat6x18& J_torso() const noexcept { return J_torso_; }
  const Vec6& torso_drift() const noexcept { return torso_drift_; }
  const Vec6& base_drift() const noexcept { return base_drift_; }
  const Mat3x18& J_foot(int f) const noexcept { return J_foot_[static_cast<std::size_t>(f)]; }
  const Vec3& foot_drift(int f) const noexcept { return foot_drift_[static_cast<std::size_t>(f)]; }
  const Vec3& p_foot(int f) const noexcept { return p_foot_[static_cast<std::size_t>(f)]; }
  Vec3 v_foot(int f) const noexcept { return J_foot_[static_cast<std::size_t>(f)] * v_; }
  /// Generalized velocity of the current state (base linear, angular in the base frame; joints).
  const Vec18& v() const noexcept { return v_; }
  const Vec3& p_WB() const noexcept { return p_WB_; }
  const Mat3& R_WB() const noexcept { return R_WB_; }
  const Vec3& p_com() const noexcept { return p_com_; }
  /// The torso task's position: (COM x, COM y, base z) with com_task, else the base origin.
  const Vec3& p_torso() const noexcept { return p_torso_; }
  const Vec18& tau_m() const noexcept { return tau_m_; }
  const Vec6& torso_force() const noexcept { return F_b_; }
  const Mat6& torso_lambda() const noexcept { return Lambda_b_; }
  const Vec6& torso_error() const noexcept { return e_b_; }      ///< x - x_d [m; rad] world
  const Vec6& torso_error_rate() const noexcept { return edot_b_; }
  const Vec3& foot_error(int f) const noexcept { return e_s_[static_cast<std::size_t>(f)]; }
  /// The wrench fed forward (eq. 29): the previous latched value blended into the latched one.
  Vec6 compensation_wrench() const noexcept { return F_from_ + ramp_ * (F_latched_ - F_from_); }
  /// Estimated disturbance wrench on the torso (world): compensation + residual K_d e.
  Vec6 disturbance() const noexcept { return compensation_wrench() + F_filtered_; }
  bool compensating() const noexcept { return s_.compensation; }
  /// Compensation is on and F_hat is being averaged over a latch window.
  bool latching() const noexcept { return latch_phase_ == LatchPhase::kAveraging; }
  /// The latched estimate of eq. (29) (zero before the first window ends and when off), and
  /// its blend factor in [0, 1].
  const Vec6& latched_estimate() const noexcept { return F_latched_; }
  double compensation_blend() const noexcept { return ramp_; }
  StanceMask stance() const noexcept { return stance_; }
  const ContactQpResult& qp_result() const noexcept { return qp_.result(); }
  const ContactQp& qp() const noexcept { return qp_; }

 private:
  ControllerSettings s_;
  dynamics::Model model_;
  std::unique_ptr<dynamics::Data> data_;
  std::unique_ptr<dynamics::WholeBodyTerms> terms_;
  std::array<int, kFeet> foot_body_{};
  std::array<Vec3, kFeet> sphere_B_{};  // sphere centre in the shank body frame
  Eigen::VectorXd q_dyn_, v_dyn_;
  Vec18 v_ = Vec18::Zero();
  Mat18 M_ = Mat18::Identity();
  Vec18 h_ = Vec18::Zero();
  Mat6x18 J_base_ = Mat6x18::Zero();
  Vec6 base_drift_ = Vec6::Zero();
  Mat6x18 J_torso_ = Mat6x18::Zero();
  Vec6 torso_drift_ = Vec6::Zero();
  Vec3 p_torso_ = Vec3::Zero();  // the torso task's position: (COM x, y, base z) or the base
  std::array<Mat3x18, kFeet> J_foot_{};
  std::array<Vec3, kFeet> foot_drift_{}, p_foot_{};
  std::array<Vec3, kFeet> slide_{};  // [m] stance feet's slide since touch-down (integrate_slides)
  StanceMask slide_stance_ = 0;
  void integrate_slides(double dt) noexcept;
  Vec3 p_WB_ = Vec3::Zero(), p_com_ = Vec3::Zero();
  Mat3 R_WB_ = Mat3::Identity();
  StanceMask stance_ = kAllStance;
  MatK18 Jc_, Js_;
  VecK Jc_drift_;
  ProjectedDynamics pd_;
  ContactQp qp_;
  Vec18 tau_m_ = Vec18::Zero();
  Vec6 F_b_ = Vec6::Zero(), e_b_ = Vec6::Zero(), edot_b_ = Vec6::Zero();
  Mat6 Lambda_b_ = Mat6::Identity();
  std::array<Vec3, kFeet> e_s_{};
  enum class LatchPhase { kOff, kAveraging, kRamping, kSettling, kHeld };
  void start_window() noexcept;
  Vec6 F_filtered_ = Vec6::Zero(), F_latched_ = Vec6::Zero(), F_from_ = Vec6::Zero();
  Vec6 F_sum_ = Vec6::Zero();  // time integral of the estimate over the latch window so far
  double latch_window_ = 0.0, phase_time_ = 0.0;  // [s] this window's length, time in the phase
  double ramp_ = 0.0;
  int relatches_left_ = 0;
  LatchPhase latch_phase_ = LatchPhase::kOff;
  bool walking_ = false;  // Targets::walking of the last compute_motion_torque
};

}  // namespace legd::impedance_qp
