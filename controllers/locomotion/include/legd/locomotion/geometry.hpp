#pragma once
// Planar geometry of the support polygon (xy of world points; z is ignored). Real-time safe.

#include <array>

#include "legd/locomotion/types.hpp"

namespace legd::locomotion {

/// z of a x b for the xy parts.
inline double cross2(const Vec3& a, const Vec3& b) noexcept { return a.x() * b.y() - a.y() * b.x(); }

/// v rotated by yaw about z.
Vec3 rotate_z(double yaw, const Vec3& v) noexcept;

/// Signed distance [m] of point c (xy) to the edges of the convex polygon through the
/// feet of `stance` (xy), positive inside. 3 or 4 feet (any of LF, RF, LH, RH); fewer: -1e9.
double support_margin(const std::array<Vec3, kFeet>& feet, StanceMask stance, const Vec3& c) noexcept;

/// The point of the triangle (a, b, c), inset by `margin` (shrunk about its incentre so that
/// every edge moves inward by margin), closest to p, in xy (z = 0). If the inradius is
/// smaller than the margin, the incentre.
Vec3 project_on_inset_triangle(const Vec3& a, const Vec3& b, const Vec3& c, double margin, const Vec3& p) noexcept;

/// The same for the triangle of every foot but `leg`.
Vec3 inset_point(const std::array<Vec3, kFeet>& feet, int leg, double margin, const Vec3& p) noexcept;

/// Mean of the feet of `stance` (xyz); zero if none.
Vec3 centroid(const std::array<Vec3, kFeet>& feet, StanceMask stance = kAllStance) noexcept;

}  // namespace legd::locomotion
