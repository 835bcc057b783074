// impedance_qp: the whole-body controller of Xin et al. 2020 as a legd controller plugin.
// docs/controller.md has the derivation as implemented; impedance_qp.yaml every key.
//
// configure: reads the YAML, loads the URDF of legd_robot_info, checks the joint order,
//            builds the controller and the gait; all allocation happens here.
// activate:  latches the posture: the gait starts standing on the measured feet.
// update:    state -> gait targets -> impedance tasks -> QP -> joint torques + status.
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include "legd/controller/plugin.hpp"
#include "legd/dynamics/urdf.hpp"
#include "legd/impedance_qp/config.hpp"
#include "legd/impedance_qp/controller.hpp"
#include "legd/impedance_qp/ground.hpp"
#include "legd/locomotion/static_walk.hpp"

namespace {

using legd::controller::make_param_desc;
using legd::controller::Status;
namespace iq = legd::impedance_qp;
namespace loco = legd::locomotion;

// Parameter indices.
enum Param : std::uint32_t {
  kTorsoKp0 = 0,   // 6 entries: x, y, z, roll, pitch, yaw
  kTorsoKd0 = 6,   // 6 entries
  kSwingKp = 12,
  kSwingKd = 13,
  kMu = 14,
  kMinNormalForce = 15,
  kCompensation = 16,
  kStepHeight = 17,
  kGaitPeriod = 18,
  kSwingNullSpace = 19,
  kTorsoHeight = 20,
  kEnvelope0 = 21,  // 4 read-only entries: vx_forward, vx_backward, vy, yaw_rate (docs/plugin-api.md)
  kParamCount = 25,
};

class ImpedanceQp {
 public:
  void configure(std::string_view yaml_path, const legd_robot_info& info) {
    const iq::PluginConfig cfg = iq::load_config(std::string(yaml_path));
    if (info.joint_count != static_cast<std::uint32_t>(iq::kNj))
      throw std::runtime_error("impedance_qp: needs 12 joints, the robot has " + std::to_string(info.joint_count));
    legd::dynamics::Model model = legd::dynamics::model_from_urdf_file(info.urdf_path);
    for (int i = 0; i < iq::kNj; ++i) {
      const int v = model.joint_v_index(info.joint_names[i]);
      if (v != 6 + i)
        throw std::runtime_error(std::string("impedance_qp: joint ") + info.joint_names[i] + " is at v index " +
                                 std::to_string(v) + " of " + info.urdf_path + ", expected " + std::to_string(6 + i));
    }
    iq::ControllerSettings s = cfg.controller;
    for (int i = 0; i < iq::kNj; ++i) s.qp.torque_limit[i] = std::min(s.qp.torque_limit[i], info.torque_limit[i]);
    controller_ = std::make_unique<iq::WholeBodyController>(std::move(model), s);
    gait_ = std::make_unique<loco::StaticWalk>(cfg.gait);  // throws for inconsistent settings
    ground_ = iq::GroundFrame(cfg.ground);
    static constexpr const char* axes[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
    for (int i = 0; i < 6; ++i) {
      const bool lin = i < 3;
      params_[kTorsoKp0 + i] = make_param_desc(std::string("torso.kp_") + axes[i], lin ? "N/m" : "Nm/rad",
                                               "torso stiffness K_d (eq. 18)", 0.0, 1e5, s.torso_stiffness[i]);
      params_[kTorsoKd0 + i] = make_param_desc(std::string("torso.kd_") + axes[i], lin ? "N s/m" : "Nm s/rad",
                                               "torso damping D_d (eq. 18)", 0.0, 1e4, s.torso_damping[i]);
    }
    params_[kSwingKp] = make_param_desc("swing.kp", "N/m", "swing-foot stiffness, all axes", 0.0, 1e4, s.swing_stiffness[0]);
    params_[kSwingKd] = make_param_desc("swing.kd", "N s/m", "swing-foot damping, all axes", 0.0, 1e3, s.swing_damping[0]);
    params_[kMu] = make_param_desc("contact.mu", "", "friction coefficient of the QP's pyramid", 0.01, 2.0, s.qp.mu);
    params_[kMinNormalForce] = make_param_desc("contact.min_normal_force", "N", "least normal force of a stance foot",
                                               0.0, 200.0, s.qp.min_normal_force);
    params_[kCompensation] = make_param_desc("compensation.enabled", "", "model-error compensation (eq. 29)", 0.0,
                                             1.0, s.compensation ? 1.0 : 0.0, LEGD_PARAM_BOOLEAN);
    params_[kStepHeight] = make_param_desc("gait.step_height", "m", "swing apex height", 0.0, 0.25, cfg.gait.step_height);
    params_[kGaitPeriod] = make_param_desc("gait.period", "s", "longest crawl cycle (four swings; >= gait.min_period)",
                                          0.4, 20.0, cfg.gait.period);
    params_[kSwingNullSpace] = make_param_desc("qp.swing_null_space", "", "QP of eq. (38)-(39) instead of (37)", 0.0,
                                               1.0, s.swing_null_space ? 1.0 : 0.0, LEGD_PARAM_BOOLEAN);
    params_[kTorsoHeight] = make_param_desc("torso.height", "m", "base above the mean foot height", 0.2, 0.7,
                                            cfg.gait.torso_height);
    // The gait's envelope: commands beyond it are scaled into it (the host reports the clamp).
    const auto envelope = legd::controller::envelope_param_descs(gait_->envelope());
    for (std::size_t i = 0; i < envelope.size(); ++i) params_[kEnvelope0 + i] = envelope[i];
  }

  Status activate(const legd_robot_state& st) noexcept {
    if (!controller_) return LEGD_STATUS_BAD_STATE;
    if (!read_state(st)) return LEGD_STATUS_BAD_INPUT;
    controller_->set_state(q_, v_);
    std::array<iq::Vec3, iq::kFeet> feet;
    for (int f = 0; f < iq::kFeet; ++f) feet[static_cast<std::size_t>(f)] = controller_->p_foot(f);
    const iq::Mat3& R = controller_->R_WB();
    double yaw = std::atan2(R(1, 0), R(0, 0));
    iq::Vec3 start = controller_->p_com();
    start.z() = controller_->p_WB().z();
    if (!ground_.level()) {
      // The walk runs in the ground frame (ground.hpp), its origin the mean foot of now.
      iq::Vec3 o = iq::Vec3::Zero();
      for (const iq::Vec3& p : feet) o += p / iq::kFeet;
      ground_.set_origin(o);
      blend_from_ = ground_.settings().shift_time > 0.0 ? ground_.blend_over_origin(controller_->p_com()) : 1.0;
      ground_.set_blend(blend_from_, 0.0);
      activated_t_ = time(st);
      for (iq::Vec3& p : feet) p = ground_.point_to_ground(p);
      yaw = ground_.yaw_of(R);
      start = ground_.point_to_ground(controller_->p_com());
      start.z() = ground_.point_to_ground(controller_->p_WB()).z();
    }
    gait_->reset(time(st), feet, start, yaw);
    last_t_ = time(st);
    active_ = true;
    return LEGD_STATUS_OK;
  }

  Status update(const legd_robot_state& st, legd_controller_output& out) noexcept {
    if (!controller_ || !active_) return LEGD_STATUS_BAD_STATE;
    if (!read_state(st)) return LEGD_STATUS_BAD_INPUT;
    const double t = time(st);
    const double dt = t > last_t_ ? t - last_t_ : 0.0;
    last_t_ = t;
    iq::WholeBodyController& c = *controller_;
    c.set_state(q_, v_);
    const loco::GaitMeasurement m = iq::gait_measurement(c, &st.contact);
    const bool level = ground_.level();
    if (!level) {
      // The shift blends in over shift_time after activation (minimum jerk), from where the
      // COM stood over the feet then.
      const double T = ground_.settings().shift_time;
      const double u = T > 0.0 ? std::clamp((t - activated_t_) / T, 0.0, 1.0) : 1.0;
      const double b = blend_from_ + (1.0 - blend_from_) * u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
      const double b_rate =
          T > 0.0 && u < 1.0 ? (1.0 - blend_from_) * 30.0 * u * u * (1.0 - u) * (1.0 - u) / T : 0.0;
      ground_.set_blend(b, b_rate);
    }
    const loco::GaitTargets& g =
        gait_->update(t, iq::gait_command(st.command), level ? m : ground_.to_ground(m, c.p_WB()));

    const iq::Targets tg = level ? iq::make_targets(g, c.p_com() - c.p_WB(), c.settings().com_task)
                                 : ground_.targets(g, c.p_com(), c.p_WB(), c.settings().com_task);
    if (!c.compute_motion_torque(tg)) return LEGD_STATUS_FAILED;
    c.update_estimate(dt);
    const iq::ContactQpResult& r = c.solve_qp();
    for (int i = 0; i < iq::kNj; ++i) {
      if (!std::isfinite(r.tau[i])) return LEGD_STATUS_INTERNAL;
      out.tau[i] = r.tau[i];
      out.joint_mode[i] = LEGD_JOINT_MODE_TORQUE;
    }
    legd_controller_status& s = out.status;
    s.qp_cost = r.cost;
    s.qp_status = static_cast<std::int32_t>(r.status);
    s.qp_iterations = static_cast<std::uint32_t>(r.iterations);
    s.active_set[0] = r.active_bits;
    s.active_set[1] = 0;
    s.active_constraint_count = static_cast<std::uint32_t>(r.active_count);
    const iq::Vec6 d = c.disturbance();
    const iq::Vec6& e = c.torso_error();
    const iq::Vec6& ed = c.torso_error_rate();
    const iq::Vec3 w_err_B = c.R_WB().transpose() * (-ed.tail<3>());
    for (int i = 0; i < 3; ++i) {
      s.torso_position_error[i] = -e[i];  // desired minus actual
      s.torso_orientation_error[i] = -e[3 + i];
      s.torso_velocity_error[i] = -ed[i];
      s.torso_velocity_error[3 + i] = w_err_B[i];
    }
    for (int i = 0; i < 6; ++i) s.disturbance_wrench[i] = d[i];
    for (int f = 0; f < iq::kFeet; ++f) {
      for (int i = 0; i < 3; ++i) s.swing_foot_error[f][i] = -c.foot_error(f)[i];
      s.contact[f] = iq::in_stance(g.stance, f) ? 1 : 0;
    }
    s.compensation_enabled = c.compensating() ? 1 : 0;
    // plugin_status: bits 0-3 gait phase (0 stand, 1 shift, 2 swing, 3 hold), 4-7 swing leg
    // + 1 (0: none), bit 8: QP failed and the clamped unconstrained torque was used.
    // bits 12 + 3 f .. 14 + 3 f: the state of leg f (locomotion::LegState: 0 stance, 1 swing,
    // 2 landing early, 3 reaching down, 4 re-placing after a lost contact).
    std::int32_t legs = 0;
    for (int f = 0; f < iq::kFeet; ++f) legs |= static_cast<std::int32_t>(g.leg[static_cast<std::size_t>(f)]) << (12 + 3 * f);
    s.plugin_status = static_cast<std::int32_t>(g.phase) | ((g.swing_leg + 1) << 4) | ((r.fallback ? 1 : 0) << 8) | (r.relaxation << 9) | legs;
    return LEGD_STATUS_OK;
  }

  Status deactivate() noexcept {
    active_ = false;
    return LEGD_STATUS_OK;
  }

  std::span<const legd_param_desc> params() const noexcept {
    return controller_ ? std::span<const legd_param_desc>(params_) : std::span<const legd_param_desc>();
  }

  Status param_get(std::uint32_t i, double& v) const noexcept {
    if (!controller_ || i >= kParamCount) return LEGD_STATUS_INVALID_ARGUMENT;
    const iq::ControllerSettings& s = controller_->settings();
    const loco::WalkSettings& g = gait_->settings();
    if (i < kTorsoKd0) v = s.torso_stiffness[i - kTorsoKp0];
    else if (i < kSwingKp) v = s.torso_damping[i - kTorsoKd0];
    else if (i == kSwingKp) v = s.swing_stiffness[0];
    else if (i == kSwingKd) v = s.swing_damping[0];
    else if (i == kMu) v = s.qp.mu;
    else if (i == kMinNormalForce) v = s.qp.min_normal_force;
    else if (i == kCompensation) v = s.compensation ? 1.0 : 0.0;
    else if (i == kStepHeight) v = g.step_height;
    else if (i == kGaitPeriod) v = g.period;
    else if (i == kSwingNullSpace) v = s.swing_null_space ? 1.0 : 0.0;
    else if (i == kTorsoHeight) v = g.torso_height;
    else v = params_[i].default_value;  // envelope (read-only)
    return LEGD_STATUS_OK;
  }

  Status param_set(std::uint32_t i, double v) noexcept {
    if (!controller_ || i >= kParamCount) return LEGD_STATUS_INVALID_ARGUMENT;
    iq::ControllerSettings& s = controller_->settings();
    loco::WalkSettings& g = gait_->mutable_settings();
    if (i >= kEnvelope0) return LEGD_STATUS_READ_ONLY;
    if (i == kGaitPeriod && v < g.min_period) return LEGD_STATUS_OUT_OF_RANGE;
    if (i < kTorsoKd0) s.torso_stiffness[i - kTorsoKp0] = v;
    else if (i < kSwingKp) s.torso_damping[i - kTorsoKd0] = v;
    else if (i == kSwingKp) s.swing_stiffness.setConstant(v);
    else if (i == kSwingKd) s.swing_damping.setConstant(v);
    else if (i == kMu) s.qp.mu = v;
    else if (i == kMinNormalForce) s.qp.min_normal_force = v;
    else if (i == kCompensation) s.compensation = v != 0.0;
    else if (i == kStepHeight) g.step_height = v;
    else if (i == kGaitPeriod) g.period = v;
    else if (i == kSwingNullSpace) s.swing_null_space = v != 0.0;
    else g.torso_height = v;
    return LEGD_STATUS_OK;
  }

 private:
  static double time(const legd_robot_state& st) noexcept { return static_cast<double>(st.tick) * st.period; }

  bool read_state(const legd_robot_state& st) noexcept {
    if (st.joint_count != static_cast<std::uint32_t>(iq::kNj) || st.base.valid == 0) return false;
    if (!(st.period > 0.0) || !std::isfinite(st.period)) return false;
    Eigen::Quaterniond quat(st.base.q_WB[0], st.base.q_WB[1], st.base.q_WB[2], st.base.q_WB[3]);
    const double qn = quat.norm();
    if (!std::isfinite(qn) || qn < 0.5) return false;
    quat.coeffs() /= qn;
    const iq::Mat3 R = quat.toRotationMatrix();
    const iq::Vec3 v_W(st.base.v_WB[0], st.base.v_WB[1], st.base.v_WB[2]);
    q_.head<3>() = iq::Vec3(st.base.p_WB[0], st.base.p_WB[1], st.base.p_WB[2]);
    q_.segment<4>(3) << quat.w(), quat.x(), quat.y(), quat.z();
    v_.head<3>() = R.transpose() * v_W;
    v_.segment<3>(3) = iq::Vec3(st.base.omega_B[0], st.base.omega_B[1], st.base.omega_B[2]);
    for (int i = 0; i < iq::kNj; ++i) {
      if (st.joint_valid[i] == 0) return false;
      q_[7 + i] = st.q[i];
      v_[6 + i] = st.dq[i];
    }
    return q_.allFinite() && v_.allFinite();
  }

  std::unique_ptr<iq::WholeBodyController> controller_;
  std::unique_ptr<loco::StaticWalk> gait_;
  iq::GroundFrame ground_;  // the walk's ground plane (level: not used)
  Eigen::Matrix<double, 19, 1> q_ = Eigen::Matrix<double, 19, 1>::Zero();
  iq::Vec18 v_ = iq::Vec18::Zero();
  double last_t_ = 0.0;
  double activated_t_ = 0.0;  // [s] time of the last activate (the ground shift's blend)
  double blend_from_ = 1.0;   // the ground shift's blend at activation
  bool active_ = false;
  std::array<legd_param_desc, kParamCount> params_{};
};

}  // namespace

LEGD_DEFINE_CONTROLLER_PLUGIN(ImpedanceQp, "impedance_qp", "0.1.0")
