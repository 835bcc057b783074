// hqp: the HQP baseline of Xin et al. 2020 (section 5.1) as a legd controller plugin.
// docs/hqp.md has the formulation as implemented; hqp.yaml every key.
//
// configure: reads the YAML, loads the URDF of legd_robot_info, checks the joint order,
//            builds the controller and the gait; all allocation happens here.
// activate:  the gait starts standing on the measured feet.
// update:    state -> gait targets -> the hierarchy (3 or 4 QPs) -> joint torques + status.
#include <array>
#include <bit>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include "legd/controller/plugin.hpp"
#include "legd/controller_common/robot_state.hpp"
#include "legd/hqp/config.hpp"
#include "legd/hqp/controller.hpp"
#include "legd/hqp/gait_adapter.hpp"

namespace {

using legd::controller::make_param_desc;
using legd::controller::Status;
namespace hq = legd::hqp;

enum Param : std::uint32_t {
  kTorsoKp0 = 0,  // x, y, z, roll, pitch, yaw
  kTorsoKd0 = 6,
  kSwingKp = 12,
  kSwingKd = 13,
  kMu = 14,
  kMinNormalForce = 15,
  kStepHeight = 16,
  kGaitPeriod = 17,
  kTorsoHeight = 18,
  kEnvelope0 = 19,  // envelope.vx_forward, vx_backward, vy, yaw_rate (read-only, docs/plugin-api.md)
  kParamCount = 23,
};

class Hqp {
 public:
  void configure(std::string_view yaml_path, const legd_robot_info& info) {
    const hq::PluginConfig cfg = hq::load_config(std::string(yaml_path));
    if (info.joint_count != static_cast<std::uint32_t>(hq::kNj))
      throw std::runtime_error("hqp: needs 12 joints, the robot has " + std::to_string(info.joint_count));
    legd::dynamics::Model model = legd::controller_common::load_model_in_host_order(info, "hqp");
    hq::HqpSettings s = cfg.controller;
    for (int i = 0; i < hq::kNj; ++i) s.torque_limit[i] = std::min(s.torque_limit[i], info.torque_limit[i]);
    controller_ = std::make_unique<hq::HqpController>(std::move(model), s);
    gait_ = hq::GaitAdapter(cfg.gait);
    static constexpr const char* axes[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
    for (int i = 0; i < 6; ++i) {
      params_[kTorsoKp0 + i] = make_param_desc(std::string("torso.kp_") + axes[i], "1/s^2",
                                               "torso stiffness K_d (an acceleration gain)", 0.0, 1e4,
                                               s.torso_stiffness[i]);
      params_[kTorsoKd0 + i] = make_param_desc(std::string("torso.kd_") + axes[i], "1/s",
                                               "torso damping D_d (an acceleration gain)", 0.0, 1e3, s.torso_damping[i]);
    }
    params_[kSwingKp] = make_param_desc("swing.kp", "1/s^2", "swing-foot stiffness, all axes", 0.0, 1e4,
                                        s.swing_stiffness[0]);
    params_[kSwingKd] = make_param_desc("swing.kd", "1/s", "swing-foot damping, all axes", 0.0, 1e3, s.swing_damping[0]);
    params_[kMu] = make_param_desc("contact.mu", "", "friction coefficient of the pyramid", 0.01, 2.0, s.mu);
    params_[kMinNormalForce] = make_param_desc("contact.min_normal_force", "N", "least normal force of a stance foot",
                                               0.0, 200.0, s.min_normal_force);
    params_[kStepHeight] = make_param_desc("gait.step_height", "m", "swing apex height", 0.0, 0.25, cfg.gait.step_height);
    params_[kGaitPeriod] = make_param_desc("gait.period", "s", "crawl cycle (four swings)", 0.4, 20.0, cfg.gait.period);
    params_[kTorsoHeight] = make_param_desc("torso.height", "m", "base above the mean foot height", 0.2, 0.7,
                                            cfg.gait.torso_height);
    // The walk's declared envelope, which the daemon and legd-ctl enforce (and report).
    const auto envelope = legd::controller::envelope_param_descs(gait_.envelope());
    for (std::size_t i = 0; i < envelope.size(); ++i) params_[kEnvelope0 + i] = envelope[i];
  }

  Status activate(const legd_robot_state& st) noexcept {
    if (!controller_) return LEGD_STATUS_BAD_STATE;
    if (!read_state(st)) return LEGD_STATUS_BAD_INPUT;
    controller_->set_state(q_, v_);
    gait_.reset(time(st), controller_->terms());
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
    hq::HqpController& c = *controller_;
    c.set_state(q_, v_);
    const hq::Targets& tg = gait_.update(t, st.command, c.terms(), &st.contact);
    if (!c.setup(tg)) return LEGD_STATUS_FAILED;
    for (int i = 0; i < c.level_count(); ++i) {
      c.solve_level(i);
      if (i + 1 < c.level_count()) c.project_level(i);
    }
    c.finish(dt);
    for (int i = 0; i < hq::kNj; ++i) {
      if (!std::isfinite(c.tau()[i])) return LEGD_STATUS_INTERNAL;
      out.tau[i] = c.tau()[i];
      out.joint_mode[i] = LEGD_JOINT_MODE_TORQUE;
    }
    legd_controller_status& s = out.status;
    s.qp_cost = c.hierarchy().report(hq::kTorso).residual;  // the torso task's trade-off
    s.qp_status = static_cast<std::int32_t>(c.status());
    s.qp_iterations = static_cast<std::uint32_t>(c.iterations());
    s.active_set[0] = c.active_bits();
    s.active_set[1] = 0;
    s.active_constraint_count = static_cast<std::uint32_t>(std::popcount(c.active_bits()));
    for (int i = 0; i < 6; ++i) s.disturbance_wrench[i] = c.disturbance()[i];
    const legd::locomotion::GaitTargets& g = gait_.gait_targets();
    std::array<hq::Vec3, hq::kFeet> foot_error;
    for (int f = 0; f < hq::kFeet; ++f) foot_error[static_cast<std::size_t>(f)] = c.foot_error(f);
    legd::controller_common::write_task_errors(s, c.torso_error(), c.torso_error_rate(), c.terms().R_WB(), foot_error,
                                               g.stance);
    s.compensation_enabled = 0;
    // plugin_status: bits 0-3 gait phase, 4-7 swing leg + 1, bit 8: a level's QP failed (its
    // task skipped) or torques clamped, bits 9-11: the first failed level + 1.
    const bool failed = c.failed_level() >= 0 || c.clamped();
    s.plugin_status = static_cast<std::int32_t>(g.phase) | ((g.swing_leg + 1) << 4) | ((failed ? 1 : 0) << 8) |
                      ((c.failed_level() + 1) << 9);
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
    const hq::HqpSettings& s = controller_->settings();
    const legd::locomotion::WalkSettings& g = gait_.settings();
    if (i < kTorsoKd0) v = s.torso_stiffness[i - kTorsoKp0];
    else if (i < kSwingKp) v = s.torso_damping[i - kTorsoKd0];
    else if (i == kSwingKp) v = s.swing_stiffness[0];
    else if (i == kSwingKd) v = s.swing_damping[0];
    else if (i == kMu) v = s.mu;
    else if (i == kMinNormalForce) v = s.min_normal_force;
    else if (i == kStepHeight) v = g.step_height;
    else if (i == kGaitPeriod) v = g.period;
    else if (i == kTorsoHeight) v = g.torso_height;
    else v = i == kEnvelope0 ? g.vx_forward : i == kEnvelope0 + 1 ? g.vx_backward : i == kEnvelope0 + 2 ? g.vy : g.yaw_rate;
    return LEGD_STATUS_OK;
  }

  Status param_set(std::uint32_t i, double v) noexcept {
    if (!controller_ || i >= kParamCount) return LEGD_STATUS_INVALID_ARGUMENT;
    hq::HqpSettings& s = controller_->settings();
    legd::locomotion::WalkSettings& g = gait_.settings();
    if (i < kTorsoKd0) s.torso_stiffness[i - kTorsoKp0] = v;
    else if (i < kSwingKp) s.torso_damping[i - kTorsoKd0] = v;
    else if (i == kSwingKp) s.swing_stiffness.setConstant(v);
    else if (i == kSwingKd) s.swing_damping.setConstant(v);
    else if (i == kMu) s.mu = v;
    else if (i == kMinNormalForce) s.min_normal_force = v;
    else if (i == kStepHeight) g.step_height = v;
    else if (i == kGaitPeriod) g.period = v;
    else if (i == kTorsoHeight) g.torso_height = v;
    else return LEGD_STATUS_READ_ONLY;  // the envelope
    return LEGD_STATUS_OK;
  }

 private:
  static double time(const legd_robot_state& st) noexcept { return legd::controller_common::tick_time(st); }
  bool read_state(const legd_robot_state& st) noexcept {
    return legd::controller_common::generalized_state(st, hq::kNj, q_, v_);
  }

  std::unique_ptr<hq::HqpController> controller_;
  hq::GaitAdapter gait_;
  hq::Vec19 q_ = hq::Vec19::Zero();
  hq::Vec18 v_ = hq::Vec18::Zero();
  double last_t_ = 0.0;
  bool active_ = false;
  std::array<legd_param_desc, kParamCount> params_{};
};

}  // namespace

LEGD_DEFINE_CONTROLLER_PLUGIN(Hqp, "hqp", "0.1.0")
