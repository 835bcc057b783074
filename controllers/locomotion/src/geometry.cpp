#include "legd/locomotion/geometry.hpp"

#include <algorithm>
#include <cmath>

namespace legd::locomotion {
namespace {

// Closest point to c (xy) of the segment [a, b].
Vec3 closest_on_segment(const Vec3& a, const Vec3& b, const Vec3& c) noexcept {
  const Vec3 ab(b.x() - a.x(), b.y() - a.y(), 0.0);
  const double l2 = ab.squaredNorm();
  const double s = l2 > 0.0 ? std::clamp((c - a).head<2>().dot(ab.head<2>()) / l2, 0.0, 1.0) : 0.0;
  return Vec3(a.x() + s * ab.x(), a.y() + s * ab.y(), 0.0);
}

}  // namespace

Vec3 rotate_z(double yaw, const Vec3& v) noexcept {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y(), v.z()};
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

Vec3 project_on_inset_triangle(const Vec3& a, const Vec3& b, const Vec3& c, double margin, const Vec3& p) noexcept {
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

Vec3 inset_point(const std::array<Vec3, kFeet>& feet, int leg, double margin, const Vec3& p) noexcept {
  std::array<Vec3, 3> v{};
  int n = 0;
  for (int f = 0; f < kFeet; ++f)
    if (f != leg) v[static_cast<std::size_t>(n++)] = feet[static_cast<std::size_t>(f)];
  return project_on_inset_triangle(v[0], v[1], v[2], margin, p);
}

Vec3 centroid(const std::array<Vec3, kFeet>& feet, StanceMask stance) noexcept {
  Vec3 c = Vec3::Zero();
  int n = 0;
  for (int f = 0; f < kFeet; ++f)
    if (in_stance(stance, f)) {
      c += feet[static_cast<std::size_t>(f)];
      ++n;
    }
  return n > 0 ? Vec3(c / n) : c;
}

}  // namespace legd::locomotion
