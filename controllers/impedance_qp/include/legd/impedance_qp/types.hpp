#pragma once
// Fixed sizes and Eigen types of the impedance_qp controller. The controller is written for
// a quadruped with three joints per leg and a floating base (ANYmal: nv = 18, 12 joints,
// 4 point feet); configure checks that the model matches. Every matrix is fixed-size or
// dynamic with a fixed maximum size, so nothing allocates after construction.
//
// Generalized coordinates follow docs/dynamics.md: v = [v_B (base frame), w_B (base frame),
// joint rates LF, RF, LH, RH x HAA, HFE, KFE]; B = [0_{6x12}; 1_12] selects the joints.

#include <Eigen/Core>

#include "legd/locomotion/types.hpp"

namespace legd::impedance_qp {

inline constexpr int kNv = 18;        ///< generalized velocities
inline constexpr int kNj = 12;        ///< actuated joints
using locomotion::kFeet;              ///< LF, RF, LH, RH
inline constexpr int kMaxK = 12;      ///< constraint rows: 3 per stance foot
inline constexpr int kRowsPerFoot = 5;  ///< QP rows per foot: unilateral + 4 pyramid edges

using Vec3 = Eigen::Vector3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Vec12 = Eigen::Matrix<double, kNj, 1>;
using Vec18 = Eigen::Matrix<double, kNv, 1>;
using Mat3 = Eigen::Matrix3d;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Mat12 = Eigen::Matrix<double, kNj, kNj>;
using Mat18 = Eigen::Matrix<double, kNv, kNv>;
using Mat3x18 = Eigen::Matrix<double, 3, kNv>;
using Mat6x18 = Eigen::Matrix<double, 6, kNv>;

/// k x 18 with k <= 12 (stacked stance-foot Jacobians), and friends: dynamic rows, fixed
/// maximum, no heap.
using MatK18 = Eigen::Matrix<double, Eigen::Dynamic, kNv, Eigen::ColMajor, kMaxK, kNv>;
using MatK12 = Eigen::Matrix<double, Eigen::Dynamic, kNj, Eigen::ColMajor, kMaxK, kNj>;
using MatKK = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxK, kMaxK>;
using VecK = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxK, 1>;

/// Stance masks over the feet LF, RF, LH, RH (legd/locomotion/types.hpp).
using locomotion::in_stance;
using locomotion::kAllStance;
using locomotion::StanceMask;

}  // namespace legd::impedance_qp
