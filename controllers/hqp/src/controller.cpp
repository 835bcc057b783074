#include "legd/hqp/controller.hpp"

#include <algorithm>
#include <cmath>

#include "legd/impedance_qp/contact_qp.hpp"
#include "legd/impedance_qp/impedance.hpp"

namespace legd::hqp {

namespace iq = impedance_qp;

impedance_qp::ControllerSettings terms_settings(const HqpSettings& s) {
  iq::ControllerSettings t;
  t.foot_radius = s.foot_radius;
  t.foot_sphere_offset = s.foot_sphere_offset;
  t.qp.normal = s.normal;
  return t;
}

HqpController::HqpController(dynamics::Model model, const HqpSettings& settings)
    : s_(settings), terms_(std::move(model), terms_settings(settings)), h_(settings.regularization) {
  // Every shape a quadruped produces: c stance feet, n = 18 + 3c variables, 6 + 3c
  // equalities, 5c + 12 inequality rows.
  for (int c = 0; c <= kFeet; ++c) h_.reserve(kNv + 3 * c, 6 + 3 * c, 5 * c + kNj);
  for (auto& e : e_s_) e.setZero();
}

void HqpController::set_state(const Vec19& q, const Vec18& v) noexcept {
  terms_.settings().qp.normal = s_.normal;  // the contact point follows the configured normal
  terms_.set_state(q, v);
  v_ = v;
}

bool HqpController::setup(const Targets& t) noexcept {
  const iq::WholeBodyController& w = terms_;
  const iq::Mat18& M = w.M();
  const Vec18& hv = w.h();
  stance_ = t.stance;
  int c = 0;
  for (int f = 0; f < kFeet; ++f)
    if (iq::in_stance(stance_, f)) slot_foot_[static_cast<std::size_t>(c++)] = f;
  stance_count_ = c;
  const int k = 3 * c, n = kNv + k;
  if (stance_ != last_stance_) h_.reset_warm_start();  // another foot in swing: other rows
  last_stance_ = stance_;

  // Level 1, equalities: the base rows of the equations of motion (no torque in them) and
  // the contact rows. x = [qdd; lambda].
  E_.setZero(6 + k, n);
  e_.resize(6 + k);
  E_.topLeftCorner<6, kNv>() = M.topRows<6>();
  e_.head<6>() = -hv.head<6>();
  for (int s = 0; s < c; ++s) {
    const int f = slot_foot_[static_cast<std::size_t>(s)];
    const iq::Mat3x18& J = w.J_foot(f);
    E_.block<6, 3>(0, kNv + 3 * s) = -J.leftCols<6>().transpose();  // -Jc_b' lambda
    E_.block<3, kNv>(6 + 3 * s, 0) = J;                             // Jc qdd = -Jcdot qdot
    e_.segment<3>(6 + 3 * s) = -w.foot_drift(f);
  }

  // Level 1, inequalities: friction pyramid + unilateral per stance foot (eq. 30-31 of the
  // paper, the same rows as impedance_qp), then the torque rows.
  const Vec3 nrm = s_.normal.normalized();
  Vec3 t1, t2;
  iq::tangent_basis(nrm, t1, t2);
  Eigen::Matrix<double, 5, 3> Cf;
  Eigen::Matrix<double, 5, 1> lower;
  iq::friction_rows(s_.inscribed_pyramid ? s_.mu / std::sqrt(2.0) : s_.mu, nrm, t1, t2, s_.min_normal_force, Cf,
                    lower);
  const int m_in = 5 * c + kNj;
  C_.setZero(m_in, n);
  lo_.resize(m_in);
  hi_.resize(m_in);
  for (int s = 0; s < c; ++s) {
    C_.block<5, 3>(5 * s, kNv + 3 * s) = Cf;
    lo_.segment<5>(5 * s) = lower;
    hi_.segment<5>(5 * s).setConstant(qp::kInf);
  }
  // tau = M_j qdd + h_j - Jc_j' lambda: the rows [M_j, -Jc_j'] (also the last level's task).
  const int swing_rows = 3 * (kFeet - c);
  levels_ = swing_rows > 0 ? 4 : 3;
  const bool tangential = s_.tangential_weight > 0.0 && c > 0;
  MatTX& T = A_[static_cast<std::size_t>(levels_ - 1)];
  VecT& bT = b_[static_cast<std::size_t>(levels_ - 1)];
  T.setZero(kNj + (tangential ? 2 * c : 0), n);
  bT.setZero(T.rows());
  T.topLeftCorner<kNj, kNv>() = M.bottomRows<kNj>();
  for (int s = 0; s < c; ++s)
    T.block<kNj, 3>(0, kNv + 3 * s) = -w.J_foot(slot_foot_[static_cast<std::size_t>(s)]).rightCols<kNj>().transpose();
  bT.head<kNj>() = -hv.tail<kNj>();
  C_.bottomRows(kNj) = T.topRows(kNj);
  if (tangential) {  // sqrt(w) [t1'; t2'] lambda_s -> 0, same level
    const double sw = std::sqrt(s_.tangential_weight);
    for (int s = 0; s < c; ++s) {
      T.block<1, 3>(kNj + 2 * s, kNv + 3 * s) = sw * t1.transpose();
      T.block<1, 3>(kNj + 2 * s + 1, kNv + 3 * s) = sw * t2.transpose();
    }
  }
  lo_.tail<kNj>() = -s_.torque_limit - hv.tail<kNj>();
  hi_.tail<kNj>() = s_.torque_limit - hv.tail<kNj>();

  // Level 2: torso, J_b qdd + Jdot_b qdot = a_d - K_d e - D_d edot; e = x - x_d (world,
  // orientation on SO(3) as impedance_qp's), acceleration gains (Table 2).
  const Vec6 twist = w.J_base() * v_;  // [d/dt p_WB; w_WB] world
  e_b_.head<3>() = w.p_WB() - t.p_WB;
  e_b_.tail<3>() = iq::orientation_error(w.R_WB(), t.R_WB);
  edot_b_.head<3>() = twist.head<3>() - t.v_WB;
  edot_b_.tail<3>() = twist.tail<3>() - t.w_WB;
  Vec6 a_d;
  a_d << t.a_WB, t.dw_WB;
  MatTX& Ab = A_[kTorso];
  Ab.setZero(6, n);
  Ab.leftCols<kNv>() = w.J_base();
  b_[kTorso] = a_d - s_.torso_stiffness.cwiseProduct(e_b_) - s_.torso_damping.cwiseProduct(edot_b_) -
               w.base_drift();

  // Level 3: the swing feet (contact points), J_s qdd + Jdot_s qdot = a_s - K_s e_s - D_s edot_s.
  if (swing_rows > 0) {
    MatTX& As = A_[2];
    VecT& bs = b_[2];
    As.setZero(swing_rows, n);
    bs.resize(swing_rows);
    int r = 0;
    for (int f = 0; f < kFeet; ++f) {
      const std::size_t i = static_cast<std::size_t>(f);
      if (iq::in_stance(stance_, f)) continue;
      e_s_[i] = w.p_foot(f) - t.foot[i];
      const Vec3 edot = w.v_foot(f) - t.foot_vel[i];
      As.block<3, kNv>(r, 0) = w.J_foot(f);
      bs.segment<3>(r) = t.foot_acc[i] - s_.swing_stiffness.cwiseProduct(e_s_[i]) -
                         s_.swing_damping.cwiseProduct(edot) - w.foot_drift(f);
      r += 3;
    }
  }
  for (int f = 0; f < kFeet; ++f)
    if (iq::in_stance(stance_, f)) e_s_[static_cast<std::size_t>(f)].setZero();
  h_.regularization() = s_.regularization;
  return h_.begin(E_, e_, C_, lo_, hi_);
}

qp::Status HqpController::solve_level(int i) noexcept {
  const qp::Status st = i == kConstraints ? h_.solve_constraints()
                                          : h_.solve_task(i, A_[static_cast<std::size_t>(i)], b_[static_cast<std::size_t>(i)]);
  return st;
}

void HqpController::project_level(int i) noexcept {
  if (i == kConstraints) h_.project_constraints();
  else h_.project_task();
}

void HqpController::finish(double dt) noexcept {
  // tau = M_j qdd + h_j - Jc_j' lambda = T x - b_T.
  const std::size_t last = static_cast<std::size_t>(levels_ - 1);
  tau_.noalias() = A_[last].topRows<kNj>() * h_.x();
  tau_ -= b_[last].head<kNj>();
  clamped_ = h_.constraints_dropped();
  if (clamped_) tau_ = tau_.cwiseMax(-s_.torque_limit).cwiseMin(s_.torque_limit);
  failed_level_ = -1;
  status_ = qp::Status::kOptimal;
  iterations_ = 0;
  for (int i = 0; i < levels_; ++i) {
    const LevelReport& r = h_.report(i);
    iterations_ += r.iterations;
    if (failed_level_ < 0 && r.status != qp::Status::kOptimal) {
      failed_level_ = i;
      status_ = r.status;
    }
  }
  // Active set of the last level: rows 5 s + r (stance slot s) -> bit 5 f + r; torque row j -> 20 + j.
  active_bits_ = 0;
  const qp::Solver& sv = h_.solver(levels_ - 1);
  if (h_.report(levels_ - 1).status == qp::Status::kOptimal) {
    for (int a = 0; a < sv.num_active(); ++a) {
      const qp::ActiveConstraint ac = sv.active(a);
      if (ac.kind != qp::ConstraintKind::kInequality) continue;
      const int row = ac.index;
      const int bit = row < 5 * stance_count_ ? 5 * slot_foot_[static_cast<std::size_t>(row / 5)] + row % 5
                                              : 20 + (row - 5 * stance_count_);
      active_bits_ |= std::uint64_t{1} << bit;
    }
  }
  // Disturbance estimate as the paper applies it to both controllers (section 5.1.2): K_d e,
  // low-passed as impedance_qp's. With acceleration gains it is not a force.
  const Vec6 live = s_.torso_stiffness.cwiseProduct(e_b_);
  const double a = s_.estimate_time_constant > 0.0 ? std::min(1.0, dt / s_.estimate_time_constant) : 1.0;
  F_filtered_ += a * (live - F_filtered_);
}

bool HqpController::update(const Vec19& q, const Vec18& v, const Targets& targets, double dt) noexcept {
  set_state(q, v);
  if (!setup(targets)) return false;
  for (int i = 0; i < levels_; ++i) {
    solve_level(i);
    if (i + 1 < levels_) project_level(i);
  }
  finish(dt);
  return true;
}

}  // namespace legd::hqp
