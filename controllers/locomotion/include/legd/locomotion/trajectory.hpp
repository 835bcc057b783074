#pragma once
// Smooth point-to-point motions of the planner. Real-time safe.
//
// ToRest: a quintic from a state (position, velocity, acceleration) to a point at rest
// (zero velocity and acceleration) in time T; from rest it is the minimum-jerk
// 10 s^3 - 15 s^4 + 6 s^5. Used to re-plan a motion from wherever it is, continuously (C2).
//
// SwingTrajectory: a swing foot from its lift-off point to a foothold: horizontally a
// ToRest segment (re-targeted from the current state when the foothold moves), vertically
// the quintic from the lift-off height to the foothold height plus an apex bump
// 64 s^3 (1 - s)^3 step_height, or, once landing is asked for early, a ToRest segment down
// to the ground. With an approach (approach_height > 0), the swing ends with the foot coming
// straight down from approach_height above its foothold at approach_speed: the horizontal
// motion ends when that descent begins, and the quintic (with the bump) runs to its top,
// arriving there at -approach_speed. So the foot meets the ground moving down slowly and
// not sideways (an impact with horizontal speed slides on a slippery floor). Position, velocity and acceleration are
// continuous throughout, except at the end of an approach (the descent stops; a contact
// or a reach-down follows).

#include "legd/locomotion/types.hpp"

namespace legd::locomotion {

/// Quintic from (p0, v0, a0) at t = 0 to (p1, 0, 0) at t = T, then holding p1.
template <int N>
struct ToRest {
  using V = Eigen::Matrix<double, N, 1>;
  V p0 = V::Zero(), v0 = V::Zero(), a0 = V::Zero(), p1 = V::Zero();
  /// Velocity at p1 (0 for a motion to rest); after T the motion continues at it. restart
  /// sets it to 0.
  V v1 = V::Zero();
  double T = 0.0;  ///< [s]

  /// Restarts from the state (p, v, a) toward `to`, arriving at rest after `duration`.
  void restart(const V& p, const V& v, const V& a, const V& to, double duration) noexcept {
    p0 = p;
    v0 = v;
    a0 = a;
    p1 = to;
    v1.setZero();
    T = duration;
  }

  void evaluate(double t, V& p, V& v, V& a) const noexcept {
    if (T <= 1e-9 || t >= T) {
      p = p1 + v1 * (T > 1e-9 ? t - T : 0.0);
      v = v1;
      a.setZero();
      return;
    }
    // p(u) = p0 + v0 u + a0 u^2 / 2 + s^3 (k3 + s k4 + s^2 k5), s = u / T, with
    // e1 = p1 - p0 - v0 T - a0 T^2 / 2, e2 = (v1 - v0 - a0 T) T, e3 = -a0 T^2:
    // k3 = 10 e1 - 4 e2 + e3 / 2, k4 = -15 e1 + 7 e2 - e3, k5 = 6 e1 - 3 e2 + e3 / 2.
    const double u = t > 0.0 ? t : 0.0, s = u / T;
    const V e1 = p1 - p0 - v0 * T - 0.5 * T * T * a0;
    const V e2 = (v1 - v0 - a0 * T) * T;
    const V e3 = -a0 * T * T;
    const V k3 = 10.0 * e1 - 4.0 * e2 + 0.5 * e3;
    const V k4 = -15.0 * e1 + 7.0 * e2 - e3;
    const V k5 = 6.0 * e1 - 3.0 * e2 + 0.5 * e3;
    const double s2 = s * s, s3 = s2 * s;
    p = p0 + v0 * u + 0.5 * a0 * u * u + s3 * (k3 + s * (k4 + s * k5));
    v = v0 + a0 * u + (s2 / T) * (3.0 * k3 + s * (4.0 * k4 + 5.0 * s * k5));
    a = a0 + (s / (T * T)) * (6.0 * k3 + s * (12.0 * k4 + 20.0 * s * k5));
  }
};

class SwingTrajectory {
 public:
  /// Lift-off from p0 toward p1 in `duration` seconds with apex `height` above the line,
  /// ending with a vertical descent from `approach_height` above p1 at `approach_speed`
  /// [m/s] (it takes approach_height / approach_speed, at most a quarter of the swing; 0: none).
  void start(const Vec3& p0, const Vec3& p1, double height, double duration, double approach_height = 0.0,
             double approach_speed = 0.0) noexcept;
  /// Moves the foothold to p1 (xy) from time t since lift-off on: the horizontal part
  /// re-planned from its state at t to arrive at rest at the swing's end. The vertical
  /// profile keeps its shape (a different ground height: land()).
  void retarget(double t, const Vec3& p1) noexcept;
  /// From time t on, go down to `ground` (z) at the horizontal point p_xy, arriving at
  /// rest after `duration`: an early touch-down (a push) or a late one (no ground found).
  void land(double t, const Vec3& p_xy, double ground, double duration) noexcept;
  /// Position, velocity, acceleration at time t since lift-off.
  void evaluate(double t, Vec3& p, Vec3& v, Vec3& a) const noexcept;

  double duration() const noexcept { return duration_; }  ///< [s] planned, or until the landing ends
  /// [s] the planned horizontal motion (the swing less its approach)
  double horizontal_duration() const noexcept { return planned_ - approach_; }
  const Vec3& target() const noexcept { return target_; }  ///< foothold
  const Vec3& lift_off() const noexcept { return p0_; }
  bool landing() const noexcept { return landing_; }

 private:
  Vec3 p0_ = Vec3::Zero(), target_ = Vec3::Zero();
  double height_ = 0.0, duration_ = 0.0, planned_ = 0.0;
  double approach_ = 0.0, approach_speed_ = 0.0;  // [s], [m/s]
  double xy_from_ = 0.0;  // [s] start of the current horizontal segment
  ToRest<2> xy_;
  bool landing_ = false;
  double land_from_ = 0.0;  // [s] start of the landing (vertical) segment
  ToRest<1> z_;
};

}  // namespace legd::locomotion
