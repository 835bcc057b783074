#pragma once
// Types shared by the locomotion planner and the controllers that follow it: feet in the
// order LF, RF, LH, RH and stance masks over them. Eigen only.

#include <Eigen/Core>

namespace legd::locomotion {

inline constexpr int kFeet = 4;  ///< LF, RF, LH, RH

using Vec3 = Eigen::Vector3d;

/// Foot order LF, RF, LH, RH; a stance mask has bit f set when foot f is in contact.
using StanceMask = unsigned;
inline constexpr StanceMask kAllStance = 0xFu;
inline constexpr bool in_stance(StanceMask m, int foot) { return ((m >> foot) & 1u) != 0; }

}  // namespace legd::locomotion
