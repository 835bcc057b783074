#include "legd/locomotion/static_walk.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "legd/locomotion/geometry.hpp"

namespace legd::locomotion {
namespace {

constexpr double kGravity = 9.81;

Eigen::Vector2d xy(const Vec3& v) noexcept { return v.head<2>(); }

void check(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("static walk: ") + what);
}

}  // namespace

StaticWalk::StaticWalk(const WalkSettings& settings) : s_(settings) {
  check(s_.min_period > 0.0 && s_.period >= s_.min_period, "need 0 < min_period <= period");
  check(s_.stride > 0.0 && s_.stride_lateral > 0.0, "stride and stride_lateral must be > 0");
  check(s_.four_feet_fraction > 0.0 && s_.four_feet_fraction < 1.0, "four_feet_fraction must be in (0, 1)");
  check(s_.zmp_lead >= 0.0 && s_.zmp_delay >= 0.0 && s_.zmp_lead + s_.zmp_delay < 1.0,
        "zmp_lead and zmp_delay must be >= 0 with a sum below 1");
  check(s_.step_height >= 0.0 && s_.torso_height > 0.0 && s_.com_height > 0.0, "heights must be positive");
  check(s_.vx_forward > 0.0 && s_.vx_backward > 0.0 && s_.vy > 0.0 && s_.yaw_rate > 0.0,
        "envelope limits must be > 0");
  check(s_.touchdown_after >= 0.0 && s_.touchdown_after <= 1.0, "touchdown_after must be in [0, 1]");
  check(s_.approach_height >= 0.0 && s_.approach_speed >= 0.0, "approach_height and approach_speed must be >= 0");
  check(s_.reach_speed > 0.0 && s_.land_time > 0.0 && s_.contact_loss_ticks > 0, "reach_speed, land_time, "
        "contact_loss_ticks must be > 0");
  std::array<bool, kFeet> seen{};
  for (int leg : s_.order) {
    check(leg >= 0 && leg < kFeet && !seen[static_cast<std::size_t>(leg)], "order must name each foot once");
    seen[static_cast<std::size_t>(leg)] = true;
  }
  preview_.configure(s_.com_height, s_.preview, kGravity);
  check(preview_.steps() <= static_cast<int>(ref_.size()), "preview horizon / dt must be <= 1024 steps");
  omega_ = std::sqrt(kGravity / s_.com_height);
}

// ---- command, timing and footholds ---------------------------------------------------

GaitCommand StaticWalk::clamp(const GaitCommand& in) noexcept {
  GaitCommand c = in;
  if (!std::isfinite(c.v_x) || !std::isfinite(c.v_y) || !std::isfinite(c.yaw_rate)) c.v_x = c.v_y = c.yaw_rate = 0.0;
  if (!std::isfinite(c.height_offset)) c.height_offset = 0.0;
  // The daemon's and legd-ctl's rule (legd/controller/envelope.hpp), so all three agree.
  const double n = controller::clamp_to_envelope(envelope(), c.v_x, c.v_y, c.yaw_rate);
  const double scale = n > 1.0 ? 1.0 / n : 1.0;
  if (scale < 1.0 && scale_ >= 1.0) ++counters_.clamped_commands;
  scale_ = scale;
  return c;
}

double StaticWalk::period_for(const GaitCommand& cmd) const noexcept {
  // The fastest foot: |v + w x r_i| over the nominal feet (heading frame).
  // The fastest foot, |v + w x r_i| over the nominal feet (heading frame), measured in
  // strides per second against the ellipse (stride, stride_lateral).
  double rate = 0.0;
  for (int leg = 0; leg < kFeet; ++leg) {
    const Vec3 r = nominal(leg);
    rate = std::max(rate, std::hypot((cmd.v_x - cmd.yaw_rate * r.y()) / s_.stride,
                                     (cmd.v_y + cmd.yaw_rate * r.x()) / s_.stride_lateral));
  }
  if (rate < 1e-9) return s_.period;
  return std::clamp(1.0 / rate, s_.min_period, s_.period);
}

Vec3 StaticWalk::nominal(int leg) const noexcept {
  const double sx = (leg == 0 || leg == 1) ? 1.0 : -1.0;  // LF, RF front
  const double sy = (leg == 0 || leg == 2) ? 1.0 : -1.0;  // LF, LH left
  return Vec3(sx * s_.foot_offset[0], sy * s_.foot_offset[1], 0.0);
}

Vec3 StaticWalk::c_ref_ahead(double dt) const noexcept {
  if (!walking_ || square_up_ > 0) return c_ref_;
  // Integral of R(yaw + w tau) v over [0, dt]: (R(yaw + w dt) - R(yaw)) J^-1 v / w,
  // J = [0 -1; 1 0] (d/dpsi R = R J), J^-1 v = (v_y, -v_x).
  const double w = cmd_.yaw_rate;
  const Vec3 v(cmd_.v_x, cmd_.v_y, 0.0);
  if (std::abs(w) < 1e-6) return c_ref_ + rotate_z(yaw_, v) * dt;
  const Vec3 jv(cmd_.v_y, -cmd_.v_x, 0.0);
  return c_ref_ + (rotate_z(yaw_ + w * dt, jv) - rotate_z(yaw_, jv)) / w;
}

Vec3 StaticWalk::foothold(int leg, double dt) const noexcept {
  const std::size_t l = static_cast<std::size_t>(leg);
  if (square_up_ > 0) {
    // Square-up: each leg onto its nominal foot about the centroid at the walk start.
    Vec3 p = c_ref_ + rotate_z(yaw_, nominal(leg));
    p.z() = feet_[l].z();
    return p;
  }
  const double yaw = yaw_ + (walking_ ? cmd_.yaw_rate * dt : 0.0);
  Vec3 p = c_ref_ahead(dt) + rotate_z(yaw, nominal(leg));
  p.z() = feet_[l].z();
  return p;
}

Eigen::Vector2d StaticWalk::zmp_point(const std::array<Vec3, kFeet>& feet, int leg, double dt) const noexcept {
  // The point of the inset triangle closest to where the reference centroid is in the
  // middle of the swing (it moves at the command, unlike the feet's centroid, which jumps
  // by a quarter step at every touch-down).
  Vec3 c = s_.zmp_about_reference ? c_ref_ahead(dt) : centroid(feet);
  return xy(inset_point(feet, leg, s_.zmp_margin, c));
}

double StaticWalk::stance_deviation() const noexcept {
  Vec3 c = centroid(feet_);
  double worst = 0.0;
  for (int leg = 0; leg < kFeet; ++leg) {
    const Vec3 d = feet_[static_cast<std::size_t>(leg)] - c - rotate_z(yaw_, nominal(leg));
    worst = std::max(worst, std::hypot(d.x(), d.y()));
  }
  return worst;
}

bool StaticWalk::all_down() const noexcept {
  for (LegState s : leg_)
    if (s != LegState::kStance) return false;
  return true;
}

// ---- the ZMP reference and the COM plan ------------------------------------------------

Eigen::Vector2d StaticWalk::reference_at(double t) const noexcept {
  if (nramps_ == 0) return zmp_from_;
  Eigen::Vector2d r = ramps_[0].a;
  for (int i = 0; i < nramps_; ++i) {
    const Ramp& p = ramps_[static_cast<std::size_t>(i)];
    if (t < p.t0) break;
    if (t >= p.t1 || p.t1 - p.t0 < 1e-9) {
      r = p.b;
    } else {
      const double s = (t - p.t0) / (p.t1 - p.t0);
      r = p.a + s * (p.b - p.a);
      break;
    }
  }
  return r;
}

void StaticWalk::build_reference(double t0) noexcept {
  nramps_ = 0;
  auto add = [this](double a_t, double b_t, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    if (nramps_ < kMaxRamps) ramps_[static_cast<std::size_t>(nramps_++)] = Ramp{a_t, b_t, a, b};
  };
  const double horizon_end = t0 + preview_.steps() * preview_.dt();
  const double ff_now = s_.four_feet_fraction * slot_time(period_);
  std::array<Vec3, kFeet> F = feet_;
  if (!walking_) {
    // Standing (or coming to a stand): to the centroid of the four feet.
    add(zmp_from_t_, zmp_from_t_ + ff_now, zmp_from_, xy(centroid(F)));
  } else {
    // The swings over the horizon: the current slot's, then the coming ones at the current
    // command (its period), each with its support triangle (predicted footholds).
    int n = 0;
    const int l = slot_.leg;
    const std::size_t li = static_cast<std::size_t>(l);
    const double sw_now = slot_.touch - slot_.lift;
    // Holding: the plan expects the lift-off hold_dwell ahead, so that it brings the COM
    // onto the triangle instead of already leaning toward the slot after it.
    const double lift_now = lifted_ ? slot_.lift : (hold_ ? std::max(slot_.lift, last_t_ + s_.hold_dwell) : slot_.lift);
    Swing& first = swings_[0];
    first.leg = l;
    first.start = slot_.start;
    first.lift = lift_now;
    first.touch = lift_now + sw_now;
    if (lifted_ && leg_[li] != LegState::kStance) {
      // A swing that lasts longer than planned (landing, reaching down): the support stays
      // its triangle until the foot is down.
      const double left = swing_[li].duration() - (last_t_ - swing_t0_[li]);
      first.touch = std::max(first.touch, last_t_ + std::max(left, 0.0) + s_.touchdown_margin);
    }
    first.feet = F;
    first.fixed = lifted_;
    first.z = lifted_ ? zmp_to_ : zmp_point(F, l, lift_now + 0.5 * sw_now - last_t_);
    F[li] = lifted_ ? swing_[li].target() : foothold(l, first.touch - last_t_ + 0.5 * (period_ - sw_now));
    n = 1;
    if (cmd_.walk) {
      const double T = period_for(cmd_);
      const double ff = s_.four_feet_fraction * slot_time(T);
      const double sw = slot_time(T) - ff;
      double t_prev = first.touch;
      for (int j = 1; t_prev < horizon_end && n < kMaxSwings; ++j) {
        const int leg = s_.order[static_cast<std::size_t>((slot_index_ + j) % 4)];
        Swing& w = swings_[static_cast<std::size_t>(n++)];
        w.leg = leg;
        w.start = t_prev;
        w.lift = t_prev + ff;
        w.touch = w.lift + sw;
        w.feet = F;
        w.fixed = false;
        w.z = zmp_point(F, leg, w.lift + 0.5 * sw - last_t_);
        F[static_cast<std::size_t>(leg)] = foothold(leg, w.touch - last_t_ + 0.5 * (T - sw));
        t_prev = w.touch;
      }
    }
    // Smooth the points: each moves (inside its inset triangle) toward the mean of its
    // neighbours, so the ZMP travels little between swings whose triangles overlap.
    const Eigen::Vector2d z_end = xy(centroid(F));
    for (int pass = 0; pass < s_.zmp_smoothing; ++pass) {
      for (int j = 0; j < n; ++j) {
        Swing& w = swings_[static_cast<std::size_t>(j)];
        if (w.fixed || (j == 0 && !lifted_ && hold_)) continue;
        const Eigen::Vector2d prev = j > 0 ? swings_[static_cast<std::size_t>(j - 1)].z : zmp_from_;
        const Eigen::Vector2d next = j + 1 < n ? swings_[static_cast<std::size_t>(j + 1)].z : (cmd_.walk ? w.z : z_end);
        const Eigen::Vector2d mid = 0.5 * (prev + next);
        w.z = xy(inset_point(w.feet, w.leg, s_.zmp_margin, Vec3(mid.x(), mid.y(), 0.0)));
      }
    }
    // Ramps: in each four-feet phase from the previous point to the next, then constant
    // over the swing.
    Eigen::Vector2d z_prev = zmp_from_;
    double from_t = zmp_from_t_;
    for (int j = 0; j < n; ++j) {
      const Swing& w = swings_[static_cast<std::size_t>(j)];
      const double ff = w.lift - w.start;
      if (!(j == 0 && lifted_)) {
        const double depart = std::max(from_t, w.start + s_.zmp_delay * ff);
        const double arrive = std::max(w.lift - s_.zmp_lead * ff, depart + 1e-3);
        add(depart, arrive, z_prev, w.z);
      }
      add(w.lift, w.touch, w.z, w.z);
      z_prev = w.z;
      from_t = w.touch;
    }
    if (!cmd_.walk) add(from_t, from_t + ff_now, z_prev, z_end);
  }
  // Sample the ramps at t0 + (k + 1) dt.
  const double dt = preview_.dt();
  int i = 0;
  Eigen::Vector2d r = nramps_ > 0 ? ramps_[0].a : zmp_from_;
  for (int k = 0; k < preview_.steps(); ++k) {
    const double t = t0 + (k + 1) * dt;
    while (i < nramps_ && t >= ramps_[static_cast<std::size_t>(i)].t1) {
      r = ramps_[static_cast<std::size_t>(i)].b;
      ++i;
    }
    if (i < nramps_ && t >= ramps_[static_cast<std::size_t>(i)].t0) {
      const Ramp& p = ramps_[static_cast<std::size_t>(i)];
      r = p.a + ((t - p.t0) / std::max(p.t1 - p.t0, 1e-9)) * (p.b - p.a);
    }
    ref_[static_cast<std::size_t>(k)] = r;
  }
}

void StaticWalk::advance_plan(double t) noexcept {
  const double dt = preview_.dt();
  int guard = 0;
  while (t >= plan_t_ + dt - 1e-9 && guard < 400) {
    x_ = ZmpPreview::advance(x_, u_, dt);
    plan_t_ += dt;
    build_reference(plan_t_);
    u_ = preview_.control(x_, ref_.data());
    ++guard;
  }
  if (guard >= 400) plan_t_ = t;  // a jump in time: the plan restarts from here
}

// ---- the schedule --------------------------------------------------------------------

void StaticWalk::reset(double t, const std::array<Vec3, kFeet>& feet, const Vec3& com, double yaw) noexcept {
  feet_ = feet;
  leg_.fill(LegState::kStance);
  touch_t_.fill(t);
  no_contact_.fill(0);
  contact_run_.fill(0);
  walking_ = hold_ = hold_loaded_ = lifted_ = false;
  slot_index_ = 0;
  stepped_ = 0;
  square_up_ = 0;
  start_deviation_ = 0.0;
  yaw_ = yaw;
  last_t_ = t;
  c_ref_ = centroid(feet_);
  c_ref_.z() = 0.0;
  x_.setZero();
  x_.row(0) = xy(com).transpose();
  u_.setZero();
  plan_t_ = t;
  zmp_from_ = xy(com);
  zmp_from_t_ = t;
  period_ = s_.period;
  z_target_ = com.z();
  cmd_ = GaitCommand{};
  scale_ = 1.0;
  out_ = GaitTargets{};
  build_reference(t);
  u_ = preview_.control(x_, ref_.data());
  out_.com = com;
  out_.yaw = yaw;
  out_.foot = feet;
  out_.period = period_;
}

void StaticWalk::start_slot(double t, int leg, double four_feet) noexcept {
  slot_.leg = leg;
  slot_.start = t;
  slot_.lift = t + four_feet;
  slot_.touch = slot_.lift + (1.0 - s_.four_feet_fraction) * slot_time(period_);
  lifted_ = false;
  hold_ = hold_loaded_ = false;
  zmp_from_ = reference_at(t);
  zmp_from_t_ = t;
}

void StaticWalk::lift_off(double t, const GaitMeasurement& m) noexcept {
  const int l = slot_.leg;
  const std::size_t li = static_cast<std::size_t>(l);
  const double sw = (1.0 - s_.four_feet_fraction) * slot_time(period_);
  slot_.lift = t;
  slot_.touch = t + sw;
  zmp_to_ = zmp_point(feet_, l, 0.5 * sw);
  const Vec3 p0 = m.feet_valid ? m.feet[li] : feet_[li];
  foothold_nominal_ = foothold(l, sw + 0.5 * (period_ - sw));
  // The swing aims touchdown_depth below the expected ground, so that it meets the ground
  // by the end of the swing even with some tracking error; the contact ends it there.
  Vec3 aim = foothold_nominal_;
  if (m.contact_valid) aim.z() -= s_.touchdown_depth;
  swing_[li].start(p0, aim, s_.step_height, sw, s_.approach_height + foothold_nominal_.z() - aim.z(), s_.approach_speed);
  swing_t0_[li] = t;
  leg_[li] = LegState::kSwing;
  contact_run_[li] = 0;
  lifted_ = true;
  hold_ = hold_loaded_ = false;
  ++counters_.swings;
  if (square_up_ == 0) stepped_ = std::min(stepped_ + 1, 4);
}

void StaticWalk::touch_down(double t, int leg, const GaitMeasurement& m) noexcept {
  const std::size_t l = static_cast<std::size_t>(leg);
  Vec3 p, v, a;
  swing_[l].evaluate(t - swing_t0_[l], p, v, a);
  feet_[l] = m.feet_valid ? m.feet[l] : p;
  leg_[l] = LegState::kStance;
  touch_t_[l] = t;
  no_contact_[l] = 0;
  contact_run_[l] = 0;
}

void StaticWalk::enter_stand(double t) noexcept {
  walking_ = false;
  hold_ = hold_loaded_ = false;
  lifted_ = false;
  if (square_up_ > 0) stepped_ = 0;  // a stop while squaring up: decided again at the resume
  square_up_ = 0;
  zmp_from_ = reference_at(t);
  zmp_from_t_ = t;
}

const GaitTargets& StaticWalk::update(double t, const GaitCommand& cmd_in, const GaitMeasurement& m) noexcept {
  const double dt = std::max(0.0, t - last_t_);
  last_t_ = t;
  cmd_ = clamp(cmd_in);
  if (walking_ && square_up_ > 0) cmd_.v_x = cmd_.v_y = cmd_.yaw_rate = 0.0;

  // References: the integral of the command (heading: exactly, so that it does not drift;
  // the centroid: kept within max_lead of the feet).
  if (walking_) {
    c_ref_ += rotate_z(yaw_, Vec3(cmd_.v_x, cmd_.v_y, 0.0)) * dt;
    yaw_ += cmd_.yaw_rate * dt;
    Vec3 c = centroid(feet_);
    c.z() = 0.0;
    const Vec3 lead = c_ref_ - c;
    if (lead.norm() > s_.max_lead) c_ref_ = c + lead * (s_.max_lead / lead.norm());
  }

  const bool closed = m.com_valid;
  const Eigen::Vector2d c_plan = x_.row(0).transpose(), v_plan = x_.row(1).transpose();
  const Eigen::Vector2d xi_meas = closed ? Eigen::Vector2d(xy(m.com) + xy(m.com_vel) / omega_) : Eigen::Vector2d::Zero();
  const Eigen::Vector2d xi_plan = c_plan + v_plan / omega_;

  // A stance foot that has lost contact is re-placed where it is; any swing lands now.
  if (m.contact_valid) {
    for (int f = 0; f < kFeet; ++f) {
      const std::size_t i = static_cast<std::size_t>(f);
      if (leg_[i] != LegState::kStance) continue;
      // The slot's leg in its unloading ramp is meant to go light: it lifts at its time.
      const bool unloading = may_unload(f) && t >= slot_.lift - s_.unload_time;
      // Lost: no measured contact for contact_loss_ticks *and* the foot has moved off its
      // foothold by loss_distance (a lightly loaded foot that stays put reads no contact on
      // a force-threshold detector without being lost).
      const bool moved = !m.feet_valid || (m.feet[i] - feet_[i]).norm() > s_.loss_distance;
      no_contact_[i] = (!m.contact[i] && !unloading && moved && t - touch_t_[i] > 0.1) ? no_contact_[i] + 1 : 0;
      if (no_contact_[i] < s_.contact_loss_ticks) continue;
      ++counters_.contact_losses;
      const Vec3 p = m.feet[i];
      swing_[i].start(p, p, 0.0, 1e-3);
      swing_[i].land(0.0, p, feet_[i].z() - s_.reach_depth, s_.reach_depth / s_.reach_speed);
      swing_t0_[i] = t;
      leg_[i] = LegState::kReplace;
      contact_run_[i] = 0;
      for (int g = 0; g < kFeet; ++g) {
        const std::size_t j = static_cast<std::size_t>(g);
        if (leg_[j] == LegState::kSwing) {
          const double tau = t - swing_t0_[j];
          swing_[j].land(tau, swing_[j].target(), swing_[j].target().z(), s_.land_time);
          leg_[j] = LegState::kLanding;
          ++counters_.emergency_landings;
        }
      }
    }
  }

  // Swing: re-target with the capture-point error, land early if the support is being left.
  if (walking_ && lifted_) {
    const std::size_t l = static_cast<std::size_t>(slot_.leg);
    const double tau = t - swing_t0_[l];
    if (leg_[l] == LegState::kSwing && closed) {
      // Beyond a deadband (the swing's own reaction on the body), the capture-point error
      // moves the foothold, within max_correction.
      const Eigen::Vector2d err = xi_meas - xi_plan;
      const double excess = std::max(0.0, err.norm() - s_.capture_deadband);
      Eigen::Vector2d d = err.norm() > 1e-9 ? Eigen::Vector2d(s_.capture_gain * excess * err / err.norm())
                                            : Eigen::Vector2d::Zero();
      if (d.norm() > s_.max_correction) d *= s_.max_correction / d.norm();
      const double s = tau / std::max(slot_.touch - slot_.lift, 1e-3);
      // (retarget_until: of the swing's horizontal motion, which an approach ends early)
      if (tau < s_.retarget_until * swing_[l].horizontal_duration()) swing_[l].retarget(tau, foothold_nominal_ + Vec3(d.x(), d.y(), 0.0));
      const StanceMask tri = kAllStance & ~(1u << slot_.leg);
      // The plan's own capture point may lie outside the triangle (fast walking: the next
      // foot catches it); the robot's may lag it by emergency_margin at most.
      const double m_meas = support_margin(m.feet, tri, Vec3(xi_meas.x(), xi_meas.y(), 0.0));
      const double m_plan = support_margin(feet_, tri, Vec3(xi_plan.x(), xi_plan.y(), 0.0));
      if (m_meas < m_plan - s_.emergency_margin) {
        Vec3 p, v, a;
        swing_[l].evaluate(tau, p, v, a);
        const Vec3 to = swing_[l].target();
        // Land between here and the foothold, whichever the remaining time allows.
        const Vec3 land_at = s >= 0.5 ? to : Vec3(0.5 * (p.x() + to.x()), 0.5 * (p.y() + to.y()), to.z());
        swing_[l].land(tau, land_at, to.z(), s_.land_time);
        leg_[l] = LegState::kLanding;
        ++counters_.emergency_landings;
      }
    }
  }

  // Feet off the ground: touch-down from the measured contact, reach down when late.
  for (int f = 0; f < kFeet; ++f) {
    const std::size_t i = static_cast<std::size_t>(f);
    if (leg_[i] == LegState::kStance) continue;
    const double tau = t - swing_t0_[i];
    // A contact counts near the ground only (a fast swing can read as force on a
    // quasi-static detector): within touchdown_height of the expected ground.
    const bool near = !m.feet_valid || m.feet[i].z() < feet_[i].z() + s_.touchdown_height;
    bool blocked = false;
    if (m.feet_valid && m.contact_valid) {
      Vec3 p, v, a;
      swing_[i].evaluate(tau, p, v, a);
      blocked = m.feet[i].z() - p.z() > s_.blocked_gap && m.feet_vel[i].z() > -0.05 && v.z() <= 0.0;
    }
    // ... and once the foot has come to rest (a foot still moving when it joins the stance
    // set asks the contact constraints for what the torque limits cannot give), except in
    // an emergency landing: its foot meets the ground fast, bounces or is dragged, and the
    // support it is to restore matters more.
    const bool still = !m.feet_valid || leg_[i] == LegState::kLanding || m.feet_vel[i].norm() < s_.touchdown_speed;
    contact_run_[i] = (m.contact_valid && (m.contact[i] || blocked) && near && still) ? contact_run_[i] + 1 : 0;
    const double planned = f == slot_.leg && lifted_ ? std::max(slot_.touch - slot_.lift, 1e-3) : 1.0;
    const bool may_touch = leg_[i] != LegState::kSwing || tau / planned >= s_.touchdown_after;
    if (may_touch && contact_run_[i] >= 2) {
      if (leg_[i] == LegState::kSwing && tau < planned) ++counters_.early_touchdowns;
      touch_down(t, f, m);
    } else if (tau >= swing_[i].duration()) {
      if (!m.contact_valid || leg_[i] == LegState::kReach || leg_[i] == LegState::kReplace) {
        touch_down(t, f, m);  // open loop, or reached as far as allowed
      } else {
        const Vec3 to = swing_[i].target();
        swing_[i].land(tau, to, to.z() - s_.reach_depth, s_.reach_depth / s_.reach_speed);
        leg_[i] = LegState::kReach;
        ++counters_.reaches;
      }
    }
  }

  // The schedule.
  if (!walking_) {
    if (cmd_.walk && all_down()) {
      walking_ = true;
      c_ref_ = centroid(feet_);
      c_ref_.z() = 0.0;
      // A stance this walk stepped a whole cycle onto (a resume) walks on at once; any
      // other is compared with the nominal stance first.
      start_deviation_ = stepped_ >= 4 ? 0.0 : stance_deviation();
      square_up_ = start_deviation_ > s_.square_up_threshold ? 4 : 0;
      if (square_up_ > 0) {
        stepped_ = 0;
        ++counters_.square_ups;
      }
      period_ = square_up_ > 0 ? s_.period : period_for(cmd_);
      const double ff = s_.four_feet_fraction * slot_time(period_);
      start_slot(t, s_.order[static_cast<std::size_t>(slot_index_)], std::max(ff, s_.start_time));
    }
  } else if (!lifted_) {
    if (!cmd_.walk) {
      enter_stand(t);  // the slot's leg stays down
    } else if (t >= slot_.lift || hold_loaded_) {
      // Held, the criteria are checked on every tick and the leg stays loaded while they
      // fail; once they pass, its unloading ramp runs (unload_time) to the lift-off, where
      // they are checked again.
      const StanceMask tri = kAllStance & ~(1u << slot_.leg);
      // The plan's ZMP must be on the triangle (it is not if the stance came out otherwise
      // than predicted: then the plan moves it there while the leg waits).
      bool ok = all_down();
      if (ok) {
        const Vec3 zmp = Vec3(x_(0, 0) - preview_.zmp_factor() * x_(2, 0), x_(0, 1) - preview_.zmp_factor() * x_(2, 1), 0.0);
        ok = support_margin(feet_, tri, zmp) >= s_.lift_zmp_margin;
      }
      if (ok && closed) {
        // The static criterion (min_margin, capture_margin), relaxed to the plan's own margins
        // less plan_tolerance where the plan itself has less (fast walking: the COM lags the
        // ZMP, which the plan keeps in the triangle).
        const Vec3 xi_m(xi_meas.x(), xi_meas.y(), 0.0), xi_p(xi_plan.x(), xi_plan.y(), 0.0);
        const Vec3 c_p(c_plan.x(), c_plan.y(), 0.0);
        ok = support_margin(m.feet, tri, m.com) >=
                 std::min(s_.min_margin, support_margin(feet_, tri, c_p) - s_.plan_tolerance) &&
             support_margin(m.feet, tri, xi_m) >=
                 std::min(s_.capture_margin, support_margin(feet_, tri, xi_p) - s_.plan_tolerance);
        // A torso sagging far below its target carries more than the controller expects (an
        // unknown load): three legs would carry it less well than four (the torque limits of
        // bent knees), so the leg waits, e.g. for the model-error compensation.
        if (z_target_ - m.base_z > s_.max_sag) {
          if (ok) ++counters_.sag_holds;
          ok = false;
        }
      }
      if (ok && !hold_loaded_) {
        lift_off(t, m);
      } else {
        if (!ok && !hold_) ++counters_.holds;
        hold_ = true;
        hold_loaded_ = !ok;
        slot_.lift = t + s_.unload_time;  // failing: kept ahead; passing: the ramp starts
        slot_.touch = slot_.lift + (1.0 - s_.four_feet_fraction) * slot_time(period_);
      }
    }
  } else if (leg_[static_cast<std::size_t>(slot_.leg)] == LegState::kStance) {
    // The slot's leg is down: the next slot, or a stand.
    slot_index_ = (slot_index_ + 1) % 4;
    if (square_up_ > 0 && --square_up_ == 0) {
      c_ref_ = centroid(feet_);  // square: the walk at the command starts from here
      c_ref_.z() = 0.0;
      stepped_ = 4;  // a stance this walk stepped a whole cycle onto: a resume walks on at once
    }
    if (cmd_.walk && all_down()) {
      period_ = square_up_ > 0 ? s_.period : period_for(cmd_);
      start_slot(t, s_.order[static_cast<std::size_t>(slot_index_)],
                 s_.four_feet_fraction * slot_time(period_));
    } else {
      enter_stand(t);
    }
  }

  // The COM plan to this tick, kept within plan_follow of the measured COM.
  advance_plan(t);
  if (closed) {
    const Eigen::Vector2d d = xy(m.com) - x_.row(0).transpose();
    if (d.norm() > s_.plan_follow) x_.row(0) += (d * (1.0 - s_.plan_follow / d.norm())).transpose();
  }
  const ComState now = ZmpPreview::advance(x_, u_, t - plan_t_);

  GaitTargets& o = out_;
  o.com.head<2>() = now.row(0).transpose();
  o.com_vel.head<2>() = now.row(1).transpose();
  o.com_acc.head<2>() = now.row(2).transpose();
  o.zmp = Vec3(now(0, 0) - preview_.zmp_factor() * now(2, 0), now(0, 1) - preview_.zmp_factor() * now(2, 1), 0.0);

  // Base height: rate-limited (0.1 m/s) toward the mean stance-foot height + nominal + offset.
  double ground = 0.0;
  int n = 0;
  for (int f = 0; f < kFeet; ++f)
    if (leg_[static_cast<std::size_t>(f)] == LegState::kStance) {
      ground += feet_[static_cast<std::size_t>(f)].z();
      ++n;
    }
  if (n > 0) ground /= n;
  else ground = centroid(feet_).z();
  const double z_goal = ground + s_.torso_height + cmd_.height_offset;
  const double step = 0.1 * dt;
  const double z_new = z_target_ + std::clamp(z_goal - z_target_, -step, step);
  o.com.z() = z_new;
  o.com_vel.z() = dt > 0.0 ? (z_new - z_target_) / dt : 0.0;
  o.com_acc.z() = 0.0;
  z_target_ = z_new;

  o.stance = 0;
  for (int f = 0; f < kFeet; ++f) {
    const std::size_t i = static_cast<std::size_t>(f);
    o.leg[i] = leg_[i];
    if (leg_[i] == LegState::kStance) {
      o.stance |= 1u << f;
      o.foot[i] = feet_[i];
      o.foot_vel[i].setZero();
      o.foot_acc[i].setZero();
    } else {
      swing_[i].evaluate(t - swing_t0_[i], o.foot[i], o.foot_vel[i], o.foot_acc[i]);
    }
  }
  // Load factors: smooth ramps (minimum jerk) before the lift-off and after a touch-down.
  auto smooth = [](double s) {
    s = std::clamp(s, 0.0, 1.0);
    return s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
  };
  for (int f = 0; f < kFeet; ++f) {
    const std::size_t i = static_cast<std::size_t>(f);
    double load = leg_[i] == LegState::kStance ? smooth((t - touch_t_[i]) / std::max(s_.load_time, 1e-3)) : 0.0;
    if (may_unload(f) && leg_[i] == LegState::kStance) {
      const double T = std::min(s_.unload_time, 0.8 * (slot_.lift - slot_.start));
      if (T > 1e-3) load = std::min(load, 1.0 - smooth((t - (slot_.lift - T)) / T));
    }
    o.load[i] = load;
  }
  o.swing_leg = walking_ && lifted_ && leg_[static_cast<std::size_t>(slot_.leg)] != LegState::kStance ? slot_.leg : -1;
  o.phase = !walking_ ? GaitPhase::kStand
            : hold_   ? GaitPhase::kHold
            : o.swing_leg >= 0 ? GaitPhase::kSwing
                               : GaitPhase::kShift;
  o.yaw = yaw_;
  o.yaw_rate = walking_ ? cmd_.yaw_rate : 0.0;
  o.margin = support_margin(feet_, o.stance, o.zmp);
  const Eigen::Vector2d zr = reference_at(t);
  o.zmp_ref = Vec3(zr.x(), zr.y(), 0.0);
  o.period = period_;
  return o;
}

}  // namespace legd::locomotion
