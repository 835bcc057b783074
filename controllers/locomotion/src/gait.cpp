#include "legd/locomotion/gait.hpp"

#include <algorithm>
#include <cmath>

namespace legd::locomotion {
namespace {

// Quintic time scaling sigma(s), zero velocity and acceleration at s = 0 and 1.
void quintic(double s, double& p, double& dp, double& ddp) noexcept {
  const double s2 = s * s, s3 = s2 * s;
  p = s3 * (10.0 - 15.0 * s + 6.0 * s2);
  dp = 30.0 * s2 * (1.0 - 2.0 * s + s2);
  ddp = 60.0 * s * (1.0 - 3.0 * s + 2.0 * s2);
}

double cross2(const Vec3& a, const Vec3& b) noexcept { return a.x() * b.y() - a.y() * b.x(); }

Vec3 rotate_z(double yaw, const Vec3& v) noexcept {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y(), v.z()};
}

// Closest point to c (xy) of the segment [a, b].
Vec3 closest_on_segment(const Vec3& a, const Vec3& b, const Vec3& c) noexcept {
  const Vec3 ab(b.x() - a.x(), b.y() - a.y(), 0.0);
  const double l2 = ab.squaredNorm();
  const double s = l2 > 0.0 ? std::clamp((c - a).head<2>().dot(ab.head<2>()) / l2, 0.0, 1.0) : 0.0;
  return Vec3(a.x() + s * ab.x(), a.y() + s * ab.y(), 0.0);
}

// The point of the triangle (a, b, c) inset by `margin` (the triangle shrunk about its
// incentre so that every edge moves inward by margin) closest to p, in xy. If the inradius
// is smaller than the margin, the incentre.
Vec3 project_on_inset_triangle(const Vec3& a, const Vec3& b, const Vec3& c, double margin,
                               const Vec3& p) noexcept {
  const double la = std::hypot(b.x() - c.x(), b.y() - c.y());
  const double lb = std::hypot(c.x() - a.x(), c.y() - a.y());
  const double lc = std::hypot(a.x() - b.x(), a.y() - b.y());
  const double perimeter = la + lb + lc;
  const double area = 0.5 * std::abs(cross2(b - a, c - a));
  if (perimeter < 1e-9) return Vec3(a.x(), a.y(), 0.0);
  Vec3 I = (la * a + lb * b + lc * c) / perimeter;
  I.z() = 0.0;
  const double r = 2.0 * area / perimeter;
  if (r <= margin) return I;
  const double k = (r - margin) / r;
  const Vec3 A = I + k * (Vec3(a.x(), a.y(), 0.0) - I);
  const Vec3 B = I + k * (Vec3(b.x(), b.y(), 0.0) - I);
  const Vec3 C = I + k * (Vec3(c.x(), c.y(), 0.0) - I);
  const Vec3 q(p.x(), p.y(), 0.0);
  const double s0 = cross2(B - A, q - A), s1 = cross2(C - B, q - B), s2 = cross2(A - C, q - C);
  if ((s0 >= 0 && s1 >= 0 && s2 >= 0) || (s0 <= 0 && s1 <= 0 && s2 <= 0)) return q;
  Vec3 best = closest_on_segment(A, B, q);
  for (const Vec3& cand : {closest_on_segment(B, C, q), closest_on_segment(C, A, q)})
    if ((cand - q).squaredNorm() < (best - q).squaredNorm()) best = cand;
  return best;
}

}  // namespace

void SwingTrajectory::evaluate(double t, Vec3& p, Vec3& v, Vec3& a) const noexcept {
  const double T = duration > 1e-6 ? duration : 1e-6;
  const double s = std::clamp(t / T, 0.0, 1.0);
  double sg, dsg, ddsg;
  quintic(s, sg, dsg, ddsg);
  const Vec3 d = p1 - p0;
  p = p0 + sg * d;
  v = (dsg / T) * d;
  a = (ddsg / (T * T)) * d;
  // Apex bump b(s) = 64 s^3 (1 - s)^3: b(1/2) = 1, b and b' vanish at both ends.
  const double u = 1.0 - s;
  const double b = 64.0 * s * s * s * u * u * u;
  const double db = 192.0 * s * s * u * u * (1.0 - 2.0 * s);
  const double ddb = 384.0 * s * u * ((1.0 - 2.0 * s) * (1.0 - 2.0 * s) - s * u);
  p.z() += height * b;
  v.z() += height * db / T;
  a.z() += height * ddb / (T * T);
}

double support_margin(const std::array<Vec3, kFeet>& feet, StanceMask stance, const Vec3& c) noexcept {
  // Cyclic order around the body: LF, LH, RH, RF (counter-clockwise seen from above).
  constexpr std::array<int, 4> ring{0, 2, 3, 1};
  std::array<Vec3, 4> poly{};
  int n = 0;
  for (int f : ring)
    if (in_stance(stance, f)) poly[static_cast<std::size_t>(n++)] = feet[static_cast<std::size_t>(f)];
  if (n < 3) return -1e9;
  double area = 0.0;
  for (int i = 0; i < n; ++i) area += cross2(poly[static_cast<std::size_t>(i)], poly[static_cast<std::size_t>((i + 1) % n)]);
  const double sign = area >= 0.0 ? 1.0 : -1.0;
  double margin = 1e9;
  for (int i = 0; i < n; ++i) {
    const Vec3& p = poly[static_cast<std::size_t>(i)];
    const Vec3& q = poly[static_cast<std::size_t>((i + 1) % n)];
    const Vec3 e = q - p;
    const double len = std::hypot(e.x(), e.y());
    if (len < 1e-9) continue;
    margin = std::min(margin, sign * cross2(e, c - p) / len);
  }
  return margin;
}

Vec3 CrawlGait::centroid(StanceMask m) const noexcept {
  Vec3 c = Vec3::Zero();
  int n = 0;
  for (int f = 0; f < kFeet; ++f)
    if (in_stance(m, f)) {
      c += feet_[static_cast<std::size_t>(f)];
      ++n;
    }
  return n > 0 ? Vec3(c / n) : c;
}

Vec3 CrawlGait::centroid_of(const std::array<Vec3, kFeet>& feet) noexcept {
  Vec3 c = (feet[0] + feet[1] + feet[2] + feet[3]) / 4.0;
  c.z() = 0.0;
  return c;
}

Vec3 CrawlGait::inset_target(const std::array<Vec3, kFeet>& feet, int leg, const Vec3& p) const noexcept {
  std::array<Vec3, 3> v{};
  int n = 0;
  for (int f = 0; f < kFeet; ++f)
    if (f != leg) v[static_cast<std::size_t>(n++)] = feet[static_cast<std::size_t>(f)];
  return project_on_inset_triangle(v[0], v[1], v[2], std::max(s_.shift_margin, s_.min_margin), p);
}

void CrawlGait::evaluate_com(double t, GaitTargets& o) const noexcept {
  // Quintic over [shift_start_, shift_start_ + shift_duration_] from com_from_ with velocity
  // com_v0_ and acceleration com_a0_ to com_to_ at rest (zero velocity and acceleration),
  // then hold (xy; z is set separately). With p(tau) = p0 + v0 tau + a0 tau^2 / 2 + c3 tau^3
  // + c4 tau^4 + c5 tau^5 and s = tau / T the end conditions give, for e1 = p1 - p0 - v0 T -
  // a0 T^2 / 2, e2 = -(v0 + a0 T) T, e3 = -a0 T^2: c3 T^3 = 10 e1 - 4 e2 + e3 / 2,
  // c4 T^4 = -15 e1 + 7 e2 - e3, c5 T^5 = 6 e1 - 3 e2 + e3 / 2 (from rest: the
  // 10 s^3 - 15 s^4 + 6 s^5 of quintic()).
  const double z = o.com.z(), vz = o.com_vel.z(), az = o.com_acc.z();
  const double T = shift_duration_;
  const double tau = t - shift_start_;
  if (T <= 1e-6 || tau >= T) {
    o.com = com_to_;
    o.com_vel.setZero();
    o.com_acc.setZero();
  } else {
    const double u = std::max(tau, 0.0), s = u / T;
    const Vec3 e1 = com_to_ - com_from_ - com_v0_ * T - 0.5 * T * T * com_a0_;
    const Vec3 e2 = -(com_v0_ + com_a0_ * T) * T;
    const Vec3 e3 = -com_a0_ * T * T;
    const Vec3 k3 = 10.0 * e1 - 4.0 * e2 + 0.5 * e3;   // c3 T^3
    const Vec3 k4 = -15.0 * e1 + 7.0 * e2 - e3;        // c4 T^4
    const Vec3 k5 = 6.0 * e1 - 3.0 * e2 + 0.5 * e3;    // c5 T^5
    const double s2 = s * s, s3 = s2 * s;
    o.com = com_from_ + com_v0_ * u + 0.5 * com_a0_ * u * u + s3 * (k3 + s * (k4 + s * k5));
    o.com_vel = com_v0_ + com_a0_ * u + (s2 / T) * (3.0 * k3 + s * (4.0 * k4 + 5.0 * s * k5));
    o.com_acc = com_a0_ + (s / (T * T)) * (6.0 * k3 + s * (12.0 * k4 + 20.0 * s * k5));
  }
  o.com.z() = z;
  o.com_vel.z() = vz;
  o.com_acc.z() = az;
}

void CrawlGait::plan_com(double t, const Vec3& to, double duration) noexcept {
  // Start where the COM target is at t, with its velocity and acceleration: every new
  // segment joins the previous one continuously (C2), also when it is cut short.
  GaitTargets now = out_;
  evaluate_com(t, now);
  com_from_ = Vec3(now.com.x(), now.com.y(), 0.0);
  com_v0_ = Vec3(now.com_vel.x(), now.com_vel.y(), 0.0);
  com_a0_ = Vec3(now.com_acc.x(), now.com_acc.y(), 0.0);
  com_to_ = Vec3(to.x(), to.y(), 0.0);
  shift_start_ = t;
  shift_duration_ = duration;
}

Vec3 CrawlGait::nominal(int leg) const noexcept {
  const double sx = (leg == 0 || leg == 1) ? 1.0 : -1.0;  // LF, RF front
  const double sy = (leg == 0 || leg == 2) ? 1.0 : -1.0;  // LF, LH left
  return Vec3(sx * s_.foot_offset[0], sy * s_.foot_offset[1], 0.0);
}

double CrawlGait::stance_deviation() const noexcept {
  Vec3 c = centroid(kAllStance);
  c.z() = 0.0;
  double worst = 0.0;
  for (int leg = 0; leg < kFeet; ++leg) {
    const Vec3 d = feet_[static_cast<std::size_t>(leg)] - c - rotate_z(yaw_, nominal(leg));
    worst = std::max(worst, std::hypot(d.x(), d.y()));
  }
  return worst;
}

void CrawlGait::reset(double t, const std::array<Vec3, kFeet>& feet, const Vec3& com, double yaw) noexcept {
  feet_ = feet;
  walking_ = false;
  hold_ = false;
  slot_ = 0;
  stepped_ = 0;
  square_up_ = 0;
  start_deviation_ = 0.0;
  slot_start_ = t;
  last_t_ = t;
  yaw_ = yaw;
  com_from_ = Vec3(com.x(), com.y(), 0.0);
  com_v0_.setZero();
  com_a0_.setZero();
  com_to_ = centroid(kAllStance);
  com_to_.z() = 0.0;
  shift_start_ = t;
  shift_duration_ = slot_duration();
  swing_planned_ = false;
  out_ = GaitTargets{};
  out_.com = Vec3(com.x(), com.y(), com.z());  // z: the base height target starts where it is
  out_.yaw = yaw;
  for (int f = 0; f < kFeet; ++f) out_.foot[static_cast<std::size_t>(f)] = feet[static_cast<std::size_t>(f)];
}

void CrawlGait::start_slot(double t, const GaitCommand& /*cmd*/) noexcept {
  slot_start_ = t;
  const int leg = s_.order[static_cast<std::size_t>(slot_)];
  const StanceMask tri = kAllStance & ~(1u << leg);
  // Target: the point of the support triangle, inset by shift_margin, closest to the
  // centroid of the four feet (the least COM travel that leaves the margin).
  plan_com(t, inset_target(feet_, leg, centroid(kAllStance)), s_.shift_fraction * slot_duration());
  hold_ = support_margin(feet_, tri, com_to_) < s_.min_margin - 1e-9;
  swing_planned_ = false;
}

void CrawlGait::enter_stand(double t, const std::array<Vec3, kFeet>& feet) noexcept {
  // Four feet down on the measured stance; the COM target, at rest here (every COM quintic
  // of a slot ends before the point where the gait may stop), moves to the centroid.
  walking_ = false;
  hold_ = false;
  swing_planned_ = false;
  // A stop while squaring up: the check at the resume decides again.
  if (square_up_ > 0) stepped_ = 0;
  square_up_ = 0;
  feet_ = feet;
  plan_com(t, centroid(kAllStance), s_.shift_fraction * slot_duration());
}

const GaitTargets& CrawlGait::update(double t, const GaitCommand& cmd_in,
                                     const std::array<Vec3, kFeet>& feet) noexcept {
  const double dt = std::max(0.0, t - last_t_);
  last_t_ = t;
  GaitCommand cmd = cmd_in;
  const double speed = std::hypot(cmd.v_x, cmd.v_y);
  if (speed > s_.max_speed) {
    cmd.v_x *= s_.max_speed / speed;
    cmd.v_y *= s_.max_speed / speed;
  }
  cmd.yaw_rate = std::clamp(cmd.yaw_rate, -s_.max_yaw_rate, s_.max_yaw_rate);

  // Stop and go. A stop is looked at only where the plan in progress ends at rest: at a
  // lift-off (the shift's quintic has just ended) and at a touch-down (the swing and its
  // COM motion have just ended). So a stop never leaves a foot in the air; a leg that has
  // not lifted yet stays down and swings first on the resume (the order goes on where it
  // stopped). A resume starts the slot at once from the measured stance, the reference
  // centroid at its measured centroid; its COM quintic starts from the stand's where that
  // is (position, velocity, acceleration), so the targets stay continuous.
  const double shift_time = s_.shift_fraction * slot_duration();
  if (walking_) {
    if (t - slot_start_ >= slot_duration()) {
      // Touch-down of this slot's leg; the next slot starts from the measured stance.
      slot_ = (slot_ + 1) % 4;
      if (cmd.walk) {
        feet_ = feet;
        if (square_up_ > 0 && --square_up_ == 0) {
          // Square: the walk at the command starts here, its reference at this centroid.
          c_ref_ = centroid(kAllStance);
          c_ref_.z() = 0.0;
        }
        start_slot(t, cmd);
      } else {
        enter_stand(t, feet);
      }
    } else if (!cmd.walk && !swing_planned_ && t - slot_start_ >= shift_time) {
      enter_stand(t, feet);  // the slot's leg stays down (slot_ unchanged)
    }
  } else if (cmd.walk) {
    feet_ = feet;
    walking_ = true;
    c_ref_ = centroid(kAllStance);
    c_ref_.z() = 0.0;
    // A stance this gait has stepped a whole walking cycle onto (a resume after a stop)
    // is the walking pattern: walk on at once. Any other (after activation, or a stop
    // within the first cycle) is checked against the nominal stance.
    start_deviation_ = stepped_ >= 4 ? 0.0 : stance_deviation();
    square_up_ = start_deviation_ > s_.square_up_threshold ? 4 : 0;
    if (square_up_ > 0) stepped_ = 0;
    start_slot(t, cmd);
  }
  // Squaring up: the footholds, the reference and the heading ignore the command.
  if (walking_ && square_up_ > 0) {
    cmd.v_x = 0.0;
    cmd.v_y = 0.0;
    cmd.yaw_rate = 0.0;
  }

  if (walking_) {
    // Reference centroid: the integral of the commanded velocity since the walk started.
    c_ref_ += rotate_z(yaw_, Vec3(cmd.v_x, cmd.v_y, 0.0)) * dt;
    yaw_ += cmd.yaw_rate * dt;
  }
  GaitTargets& o = out_;
  o.stance = kAllStance;
  o.swing_leg = -1;
  o.yaw = yaw_;
  o.yaw_rate = walking_ ? cmd.yaw_rate : 0.0;
  for (int f = 0; f < kFeet; ++f) {
    o.foot[static_cast<std::size_t>(f)] = feet_[static_cast<std::size_t>(f)];
    o.foot_vel[static_cast<std::size_t>(f)].setZero();
    o.foot_acc[static_cast<std::size_t>(f)].setZero();
  }

  // COM: quintic from com_from_ to com_to_ over the shift, then hold.
  const double z = o.com.z();
  evaluate_com(t, o);

  // Base height: rate-limited (0.1 m/s) toward mean stance-foot height + nominal + offset.
  double ground = 0.0;
  for (int f = 0; f < kFeet; ++f) ground += feet_[static_cast<std::size_t>(f)].z();
  ground /= kFeet;
  const double z_goal = ground + s_.torso_height + cmd.height_offset;
  const double step = 0.1 * dt;
  const double z_new = z + std::clamp(z_goal - z, -step, step);
  o.com.z() = z_new;
  o.com_vel.z() = dt > 0.0 ? (z_new - z) / dt : 0.0;
  o.com_acc.z() = 0.0;

  if (!walking_) {
    o.phase = GaitPhase::kStand;
    o.margin = support_margin(feet_, kAllStance, o.com);
    return o;
  }
  const int leg = s_.order[static_cast<std::size_t>(slot_)];
  const double local = t - slot_start_;
  if (hold_ || local < shift_time) {
    o.phase = hold_ ? GaitPhase::kHold : GaitPhase::kShift;
    o.margin = support_margin(feet_, kAllStance, o.com);
    return o;
  }
  if (!swing_planned_) {
    // Lift-off: foothold c + v_W L + R(yaw + yaw_rate L) r_leg, L = 5/8 period.
    const double L = 0.625 * s_.period;
    const Vec3 v_W = rotate_z(yaw_, Vec3(cmd.v_x, cmd.v_y, 0.0));
    const Vec3 r = nominal(leg);
    if (square_up_ == 0) stepped_ = std::min(stepped_ + 1, 4);
    Vec3 c = centroid(kAllStance);
    c.z() = 0.0;
    Vec3 p1 = c + L * v_W + rotate_z(yaw_ + cmd.yaw_rate * L, r);
    // Reference centroid: footholds about c_ref (the integral of the commanded velocity
    // since the walk started) instead of the measured centroid c, so the feet, and the
    // torso with them, advance by the commanded displacement: no start-up lag, and landing
    // errors do not accumulate. c_ref is kept within one slot of travel of c (a robot held
    // back is not overstretched), and the lead may lengthen a step along v to at most
    // (1 + max_catch_up) v period (or the measured rule's step if that is longer).
    const double speed_W = v_W.norm();
    Vec3 lead = c_ref_ - c;
    const double max_lead = speed_W * slot_duration();
    if (square_up_ > 0) {
      // Square-up: every leg onto its nominal foot about the centroid the stance had when
      // the walk started (c_ref, not integrated meanwhile). With all four there, that is
      // their centroid again: the stance ends exactly nominal, the torso where it was.
      p1 = c_ref_ + rotate_z(yaw_, r);
    } else if (lead.norm() > max_lead) {
      lead *= max_lead / lead.norm();
      c_ref_ = c + lead;
    }
    if (s_.reference_centroid && speed_W > 1e-9 && square_up_ == 0) {
      const Vec3 u = v_W / speed_W;
      const Vec3& p0 = feet_[static_cast<std::size_t>(leg)];
      const double stride = (p1 - p0).head<2>().dot(u.head<2>());
      const double limit = std::max(stride, (1.0 + s_.max_catch_up) * speed_W * s_.period);
      const double along = lead.head<2>().dot(u.head<2>());
      const double a = stride + along > limit && along > 1e-12 ? std::max(0.0, (limit - stride) / along) : 1.0;
      p1 += a * lead;
    }
    p1.z() = feet_[static_cast<std::size_t>(leg)].z();
    swing_.p0 = feet_[static_cast<std::size_t>(leg)];
    swing_.p1 = p1;
    swing_.height = s_.step_height;
    swing_.duration = slot_duration() - shift_time;
    swing_planned_ = true;
    // Square-up: the COM holds still while a leg swings (the four-feet shifts move it):
    // from a splayed stance (feet 5 cm further out in x and 9 cm in y) the pre-shift toward
    // the next triangle loaded the far legs' HAA to their torque bound in MuJoCo.
    if (s_.swing_com_motion && square_up_ == 0) {
      // Pre-shift: while the leg swings, move the COM inside this slot's inset triangle to
      // the point closest to the next slot's COM target (computed with the planned
      // foothold), so the four-feet shift that follows only covers the rest. Both ends lie
      // in the (convex) inset triangle, so the margin never drops below shift_margin.
      std::array<Vec3, kFeet> next = feet_;
      next[static_cast<std::size_t>(leg)] = p1;
      const Vec3 next_target = inset_target(next, s_.order[static_cast<std::size_t>((slot_ + 1) % 4)],
                                            centroid_of(next));
      plan_com(t, inset_target(feet_, leg, next_target), swing_.duration);
    }
  }
  o.phase = GaitPhase::kSwing;
  o.swing_leg = leg;
  if (s_.swing_com_motion) evaluate_com(t, o);
  o.stance = kAllStance & ~(1u << leg);
  const std::size_t l = static_cast<std::size_t>(leg);
  swing_.evaluate(local - shift_time, o.foot[l], o.foot_vel[l], o.foot_acc[l]);
  o.margin = support_margin(feet_, o.stance, o.com);
  // At the end of the swing the planned foothold becomes the leg's stance position.
  if (local - shift_time >= swing_.duration - 1e-9) feet_[l] = swing_.p1;
  return o;
}

}  // namespace legd::locomotion
