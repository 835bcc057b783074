#include "legd/locomotion/trajectory.hpp"

#include <algorithm>

namespace legd::locomotion {
namespace {

// Minimum-jerk time scaling sigma(s) and its derivatives in s.
void quintic(double s, double& p, double& dp, double& ddp) noexcept {
  const double s2 = s * s, s3 = s2 * s;
  p = s3 * (10.0 - 15.0 * s + 6.0 * s2);
  dp = 30.0 * s2 * (1.0 - 2.0 * s + s2);
  ddp = 60.0 * s * (1.0 - 3.0 * s + 2.0 * s2);
}

}  // namespace

void SwingTrajectory::start(const Vec3& p0, const Vec3& p1, double height, double duration, double approach_height,
                            double approach_speed) noexcept {
  p0_ = p0;
  target_ = p1;
  height_ = height;
  duration_ = planned_ = std::max(duration, 1e-3);
  // The descent's time, at most a quarter of the swing (then faster, to cover approach_height).
  approach_ = approach_speed > 0.0 && approach_height > 0.0 ? std::min(approach_height / approach_speed, 0.25 * planned_) : 0.0;
  approach_speed_ = approach_ > 0.0 ? approach_height / approach_ : 0.0;
  xy_from_ = 0.0;
  xy_.restart(p0.head<2>(), Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), p1.head<2>(), planned_ - approach_);
  landing_ = false;
}

void SwingTrajectory::retarget(double t, const Vec3& p1) noexcept {
  if (landing_) return;
  Vec3 p, v, a;
  evaluate(t, p, v, a);
  target_.head<2>() = p1.head<2>();
  const double remaining = planned_ - approach_ - t;
  if (remaining <= 1e-3) return;
  xy_.restart(p.head<2>(), v.head<2>(), a.head<2>(), p1.head<2>(), remaining);
  xy_from_ = t;
}

void SwingTrajectory::land(double t, const Vec3& p_xy, double ground, double duration) noexcept {
  Vec3 p, v, a;
  evaluate(t, p, v, a);
  const double T = std::max(duration, 1e-3);
  xy_.restart(p.head<2>(), v.head<2>(), a.head<2>(), p_xy.head<2>(), T);
  xy_from_ = t;
  z_.restart(p.tail<1>(), v.tail<1>(), a.tail<1>(), Eigen::Matrix<double, 1, 1>(ground), T);
  land_from_ = t;
  landing_ = true;
  target_ = Vec3(p_xy.x(), p_xy.y(), ground);
  duration_ = t + T;
}

void SwingTrajectory::evaluate(double t, Vec3& p, Vec3& v, Vec3& a) const noexcept {
  Eigen::Vector2d pxy, vxy, axy;
  xy_.evaluate(t - xy_from_, pxy, vxy, axy);
  p.head<2>() = pxy;
  v.head<2>() = vxy;
  a.head<2>() = axy;
  if (landing_ && t >= land_from_) {
    Eigen::Matrix<double, 1, 1> z, vz, az;
    z_.evaluate(t - land_from_, z, vz, az);
    p.z() = z[0];
    v.z() = vz[0];
    a.z() = az[0];
    return;
  }
  // Vertical: lift-off height to foothold height (minimum jerk) plus the apex bump
  // b(s) = 64 s^3 (1 - s)^3 (b(1/2) = 1; b and b', b'' vanish at both ends).
  const double T = planned_ - approach_;
  if (approach_ > 0.0 && t >= T) {
    // The approach: straight down onto the foothold at approach_speed, then at rest.
    const double left = std::max(planned_ - t, 0.0);
    p.z() = target_.z() + approach_speed_ * left;
    v.z() = left > 0.0 ? -approach_speed_ : 0.0;
    a.z() = 0.0;
    return;
  }
  const double s = std::clamp(t / T, 0.0, 1.0);
  const double u = 1.0 - s;
  const double b = 64.0 * s * s * s * u * u * u;
  const double db = 192.0 * s * s * u * u * (1.0 - 2.0 * s);
  const double ddb = 384.0 * s * u * ((1.0 - 2.0 * s) * (1.0 - 2.0 * s) - s * u);
  double z0, vz0, az0;
  if (approach_ > 0.0) {
    // To the top of the approach, arriving at -approach_speed (a quintic with that end
    // velocity and zero end acceleration).
    ToRest<1> q;
    q.restart(p0_.tail<1>(), Eigen::Matrix<double, 1, 1>::Zero(), Eigen::Matrix<double, 1, 1>::Zero(),
              Eigen::Matrix<double, 1, 1>(target_.z() + approach_speed_ * approach_), T);
    q.v1[0] = -approach_speed_;
    Eigen::Matrix<double, 1, 1> zq, vq, aq;
    q.evaluate(t, zq, vq, aq);
    z0 = zq[0];
    vz0 = vq[0];
    az0 = aq[0];
  } else {
    double sg, dsg, ddsg;
    quintic(s, sg, dsg, ddsg);
    const double dz = target_.z() - p0_.z();
    z0 = p0_.z() + sg * dz;
    vz0 = dsg * dz / T;
    az0 = ddsg * dz / (T * T);
  }
  p.z() = z0 + height_ * b;
  v.z() = vz0 + height_ * db / T;
  a.z() = az0 + height_ * ddb / (T * T);
}

}  // namespace legd::locomotion
