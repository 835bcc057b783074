#include "legd/impedance_qp/controller.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "legd/dynamics/jacobians.hpp"
#include "legd/impedance_qp/impedance.hpp"

namespace legd::impedance_qp {

locomotion::GaitMeasurement gait_measurement(const WholeBodyController& c, const legd_contact_state* contact) noexcept {
  locomotion::GaitMeasurement m;
  m.contact_valid = contact != nullptr && contact->measured_valid != 0;
  for (int f = 0; f < kFeet; ++f) {
    const std::size_t i = static_cast<std::size_t>(f);
    m.feet[i] = c.p_foot(f);
    m.feet_vel[i] = c.v_foot(f);
    m.contact[i] = m.contact_valid && contact->measured[f] != 0;
  }
  m.feet_valid = true;
  m.com = c.p_com();
  m.base_z = c.p_WB().z();
  const Vec3 w_W = c.R_WB() * c.v().segment<3>(3);
  m.com_vel = c.R_WB() * c.v().head<3>() + w_W.cross(c.p_com() - c.p_WB());
  m.com_valid = true;
  return m;
}

locomotion::GaitCommand gait_command(const legd_command& command) noexcept {
  locomotion::GaitCommand cmd;
  cmd.walk = command.mode == LEGD_MODE_WALK;
  cmd.v_x = command.v_x;
  cmd.v_y = command.v_y;
  cmd.yaw_rate = command.yaw_rate;
  cmd.height_offset = command.height_offset;
  return cmd;
}

Targets make_targets(const locomotion::GaitTargets& g, const Vec3& com_offset, bool com_task) noexcept {
  Targets t;
  t.stance = g.stance;
  t.p_WB = com_task ? g.com : Vec3(g.com.x() - com_offset.x(), g.com.y() - com_offset.y(), g.com.z());
  t.v_WB = g.com_vel;
  t.a_WB = g.com_acc;
  t.R_WB = Eigen::AngleAxisd(g.yaw, Vec3::UnitZ()).toRotationMatrix();
  t.w_WB = Vec3(0.0, 0.0, g.yaw_rate);
  t.foot = g.foot;
  t.foot_vel = g.foot_vel;
  t.foot_acc = g.foot_acc;
  t.walking = g.phase != locomotion::GaitPhase::kStand;
  t.load = g.load;
  return t;
}

WholeBodyController::WholeBodyController(dynamics::Model model, const ControllerSettings& settings)
    : s_(settings), model_(std::move(model)), qp_(settings.qp) {
  if (!model_.floating_base || model_.nv != kNv || model_.nq != kNv + 1) {
    throw std::invalid_argument("impedance_qp: the model must have a floating base and 12 joints (nv 18), got nv " +
                                std::to_string(model_.nv));
  }
  for (int f = 0; f < kFeet; ++f) {
    const std::size_t i = static_cast<std::size_t>(f);
    const int id = model_.frame_id(s_.foot_frames[i]);  // throws with the name
    const dynamics::Frame& fr = model_.frames[static_cast<std::size_t>(id)];
    if (fr.body < 0) throw std::invalid_argument("impedance_qp: foot frame " + fr.name + " is not on a moving body");
    foot_body_[i] = fr.body;
    sphere_B_[i] = fr.p_BF + fr.R_BF * Vec3(0.0, 0.0, s_.foot_sphere_offset);
  }
  data_ = std::make_unique<dynamics::Data>(model_);
  terms_ = std::make_unique<dynamics::WholeBodyTerms>(model_, std::vector<int>{},
                                                      model_.frame_id(s_.base_frame));
  q_dyn_ = Eigen::VectorXd::Zero(model_.nq);
  v_dyn_ = Eigen::VectorXd::Zero(model_.nv);
  Jc_.resize(0, kNv);
  Js_.resize(0, kNv);
  Jc_drift_.resize(0);
  for (auto& J : J_foot_) J.setZero();
  for (auto& e : e_s_) e.setZero();
  for (auto& d : slide_) d.setZero();
}

void WholeBodyController::set_state(const Eigen::Matrix<double, 19, 1>& q, const Vec18& v) noexcept {
  q_dyn_ = q;
  v_dyn_ = v;
  v_ = v;
  dynamics::compute_whole_body_terms(model_, *data_, q_dyn_, v_dyn_, *terms_);
  M_ = data_->M;
  h_ = data_->h;
  J_base_ = terms_->J_base;
  base_drift_ = terms_->drift_base;
  R_WB_ = data_->R_WB[0];
  p_WB_ = data_->p_WB[0];
  const Vec3 n = s_.qp.normal.normalized();
  for (int f = 0; f < kFeet; ++f) {
    const std::size_t i = static_cast<std::size_t>(f);
    const std::size_t b = static_cast<std::size_t>(foot_body_[i]);
    // Contact point: lowest point of the foot sphere along -n, as a point of the shank.
    const Vec3 centre_W = data_->p_WB[b] + data_->R_WB[b] * sphere_B_[i];
    p_foot_[i] = centre_W - s_.foot_radius * n;
    const Vec3 p_BP = data_->R_WB[b].transpose() * (p_foot_[i] - data_->p_WB[b]);
    dynamics::point_jacobian(model_, *data_, foot_body_[i], p_BP, J_foot_[i]);
    foot_drift_[i] = dynamics::point_drift(model_, *data_, foot_body_[i], p_BP);
  }
  Vec3 c = Vec3::Zero();
  for (int b = 0; b < model_.nbodies; ++b) {
    const std::size_t k = static_cast<std::size_t>(b);
    c += model_.mass[k] * (data_->p_WB[k] + data_->R_WB[k] * model_.com[k]);
  }
  p_com_ = c / model_.total_mass;
  J_torso_ = J_base_;
  torso_drift_ = base_drift_;
  p_torso_ = p_WB_;
  if (s_.com_task) {
    // The first three rows of M are the linear momentum in base axes (v_B is the base
    // origin's velocity in B), so J_com = R_WB M[0:3, :] / m; and m c'' = R_WB (M v' + h)[0:3]
    // + m g, so the COM's drift (its acceleration at v' = 0) is R_WB h[0:3] / m + g.
    const double inv_m = 1.0 / model_.total_mass;
    J_torso_.topRows<2>() = (R_WB_ * M_.topRows<3>()).topRows<2>() * inv_m;
    torso_drift_.head<2>() = ((R_WB_ * h_.head<3>()) * inv_m + model_.gravity).head<2>();
    p_torso_.head<2>() = p_com_.head<2>();
  }
}

bool WholeBodyController::compute_motion_torque(const Targets& t) noexcept {
  stance_ = t.stance;
  qp_.set_loads(t.load);
  walking_ = t.walking;
  int k = 0, ks = 0;
  for (int f = 0; f < kFeet; ++f) k += in_stance(stance_, f) ? 3 : 0;
  ks = s_.swing_null_space ? 3 * kFeet - k : 0;
  Jc_.resize(k, kNv);
  Jc_drift_.resize(k);
  Js_.resize(ks, kNv);
  int r = 0, rs = 0;
  for (int f = 0; f < kFeet; ++f) {
    const std::size_t i = static_cast<std::size_t>(f);
    if (in_stance(stance_, f)) {
      Jc_.middleRows<3>(r) = J_foot_[i];
      Jc_drift_.segment<3>(r) = foot_drift_[i];
      r += 3;
    } else if (ks > 0) {
      Js_.middleRows<3>(rs) = J_foot_[i];
      rs += 3;
    }
  }
  if (!pd_.compute(M_, Jc_, Jc_drift_)) return false;
  // Shared by every task's h_c: y = Mc^-1 (P h - Pdot qdot), eq. (15).
  const Vec18 y = pd_.solve_Mc(Vec18(pd_.project(h_) - pd_.Pdot_v()));

  // Torso (eq. 18), errors e = x - x_d, orientation on SO(3).
  const Vec6 twist = J_torso_ * v_;  // [d/dt p; w_WB] world (p: see p_torso_)
  e_b_.head<3>() = p_torso_ - t.p_WB;
  e_b_.tail<3>() = orientation_error(R_WB_, t.R_WB);
  edot_b_.head<3>() = twist.head<3>() - t.v_WB;
  edot_b_.tail<3>() = twist.tail<3>() - t.w_WB;
  Vec6 xdd;
  xdd << t.a_WB, t.dw_WB;
  // Lambda_c from Jx Mc^-1 P Jx' of the projection's factors (no 18 x 18 Mc^-1 P).
  F_b_ = impedance_force<6>(pd_.task_inverse_inertia<6>(J_torso_), Vec6(J_torso_ * y - torso_drift_),
                            e_b_, edot_b_, xdd, s_.torso_stiffness, s_.torso_damping,
                            s_.lambda_damping, Lambda_b_);
  F_b_ -= compensation_wrench();  // eq. (29), sign for e = x - x_d (docs/controller.md)
  Vec18 tau = J_torso_.transpose() * F_b_;

  // Swing feet (eq. 18 with the 3 x 18 point Jacobian), summed as in eq. (25).
  for (int f = 0; f < kFeet; ++f) {
    const std::size_t i = static_cast<std::size_t>(f);
    if (in_stance(stance_, f)) {
      e_s_[i].setZero();
      continue;
    }
    e_s_[i] = p_foot_[i] - t.foot[i];
    const Vec3 edot = J_foot_[i] * v_ - t.foot_vel[i];
    Mat3 Lambda_s;
    const Vec3 F_s = impedance_force<3>(pd_.task_inverse_inertia<3>(J_foot_[i]),
                                        Vec3(J_foot_[i] * y - foot_drift_[i]), e_s_[i], edot,
                                        t.foot_acc[i], s_.swing_stiffness, s_.swing_damping,
                                        s_.lambda_damping, Lambda_s);
    tau.noalias() += J_foot_[i].transpose() * F_s;
  }
  tau_m_ = pd_.project(tau);  // motion-space torque P tau; eq. (25) = (P B)^+ of it
  return true;
}

const ContactQpResult& WholeBodyController::solve_qp() noexcept {
  qp_.settings() = s_.qp;
  return qp_.solve(pd_, M_, h_, stance_, tau_m_, Js_);
}

void WholeBodyController::integrate_slides(double dt) noexcept {
  // The slide of each stance foot since it joined the stance: the integral of its contact
  // point's velocity as a point of the shank (a rolling foot sphere has none), for the
  // QP's foothold hold. The base estimate's velocity error enters every foot alike (a
  // translation or rotation of the stance), which the hold ignores.
  for (int f = 0; f < kFeet; ++f) {
    const std::size_t i = static_cast<std::size_t>(f);
    if (in_stance(stance_, f) && in_stance(slide_stance_, f) && dt > 0.0 && dt < 0.1) slide_[i] += v_foot(f) * dt;
    else slide_[i].setZero();
  }
  slide_stance_ = stance_;
  qp_.set_foot_offsets(slide_);
}

void WholeBodyController::update_estimate(double dt) noexcept {
  integrate_slides(dt);
  // eq. (26), practical form (section 5.1.2): F_hat = K_d e (e = x - x_d), low-passed. It
  // estimates the wrench on the torso that the model does not explain (world).
  const Vec6 live = s_.torso_stiffness.cwiseProduct(e_b_);
  const double a = s_.estimate_time_constant > 0.0 ? std::min(1.0, dt / s_.estimate_time_constant) : 1.0;
  F_filtered_ += a * (live - F_filtered_);
  if (!s_.compensation) {
    F_latched_.setZero();
    F_from_.setZero();
    ramp_ = 0.0;
    latch_phase_ = LatchPhase::kOff;
    return;
  }
  if (latch_phase_ == LatchPhase::kOff) {
    // Switched on. eq. (29) holds F_hat constant from here; we take the mean of the estimate
    // over a window (one gait cycle when walking) rather than one sample, which would carry
    // the gait's own periodic torso error. Window 0: this tick's sample.
    F_latched_.setZero();
    F_from_.setZero();
    ramp_ = 0.0;
    relatches_left_ = std::max(s_.relatch, 0);
    start_window();
  } else if (latch_phase_ == LatchPhase::kSettling) {
    phase_time_ += dt;
    if (phase_time_ >= s_.relatch_delay) {
      --relatches_left_;
      start_window();
    }
  }
  if (latch_phase_ == LatchPhase::kAveraging) {
    // The whole estimate (compensation fed forward + residual): its mean is what the torso
    // needs at this operating point.
    const double w = std::clamp(latch_window_ - phase_time_, 0.0, std::max(dt, 0.0));
    F_sum_ += w * disturbance();
    phase_time_ += w;
    if (latch_window_ - phase_time_ <= 1e-9) {  // [s]; the sum of dt need not hit it exactly
      F_from_ = compensation_wrench();
      F_latched_ = phase_time_ > 0.0 ? Vec6(F_sum_ / phase_time_) : disturbance();
      ramp_ = 0.0;
      latch_phase_ = LatchPhase::kRamping;
    }
  }
  if (latch_phase_ == LatchPhase::kRamping) {
    ramp_ = s_.compensation_ramp > 0.0 ? std::min(1.0, ramp_ + dt / s_.compensation_ramp) : 1.0;
    if (ramp_ >= 1.0) {
      F_from_ = F_latched_;
      phase_time_ = 0.0;
      latch_phase_ = relatches_left_ > 0 ? LatchPhase::kSettling : LatchPhase::kHeld;
    }
  }
}

void WholeBodyController::start_window() noexcept {
  latch_window_ = walking_ ? s_.latch_window : s_.latch_window_stand;
  F_sum_.setZero();
  phase_time_ = 0.0;
  latch_phase_ = LatchPhase::kAveraging;
}

bool WholeBodyController::update(const Eigen::Matrix<double, 19, 1>& q, const Vec18& v,
                                 const Targets& targets, double dt) noexcept {
  set_state(q, v);
  if (!compute_motion_torque(targets)) return false;
  update_estimate(dt);
  solve_qp();
  return true;
}

}  // namespace legd::impedance_qp
