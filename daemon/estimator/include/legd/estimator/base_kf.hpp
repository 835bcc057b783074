#pragma once
// The linear Kalman filter of the base and the feet (docs/estimator.md, "Filter"):
//
//   x = [p_WB, v_WB, p_WF1, ..., p_WF4]  (18, world frame)
//   predict:  p += v dt + a dt^2 / 2,  v += a dt,  feet constant;  P = F P F' + Q(dt)
//   measure:  scalar rows h' x = y with h having one +1 and at most one -1 entry
//             (p_WFi,k - p_WB,k;  v_WB,k;  p_WFi,z), applied one at a time.
//
// Sequential scalar updates equal the batch update for a diagonal measurement noise, need
// no matrix inverse and take any number of measurements without allocation. Each uses the
// Joseph form, P = (I - k h') P (I - k h')' + r k k', written out in O(n^2) for the sparse
// h. Real-time safe: fixed-size Eigen, no allocation, no exceptions.

#include <array>

#include "legd/estimator/types.hpp"

namespace legd::estimator {

class BaseKalmanFilter {
 public:
  static constexpr int kP = 0;   ///< index of p_WB in the state
  static constexpr int kV = 3;   ///< of v_WB
  static constexpr int kFeet = 6;  ///< of p_WF of foot 0; foot i at kFeet + 3 i
  static constexpr int foot(std::size_t i) { return kFeet + 3 * static_cast<int>(i); }

  /// Sets the state and a diagonal covariance (variances per state entry).
  void initialize(const StateVector& x, const StateVector& variances);

  /// Propagates by dt with the world acceleration a_W (gravity removed).
  /// q_base_position: [m^2/s] position random-walk density^2; q_accel: [m^2/s^3]
  /// acceleration noise density^2; q_feet: [m^2/s] per foot.
  void predict(const Eigen::Vector3d& a_W, double dt, double q_accel, double q_base_position,
               const std::array<double, kNumLegs>& q_feet);

  /// One scalar measurement y = x[plus] - x[minus] (minus < 0: none) with variance r > 0.
  /// Returns false (and changes nothing) if the innovation variance is not positive.
  bool update(int plus, int minus, double y, double r);

  /// Symmetrises P and keeps every variance <= max_variance by scaling its row and column
  /// (a congruence, so P stays positive semi-definite).
  void condition(double max_variance);

  const StateVector& x() const { return x_; }
  const StateMatrix& P() const { return P_; }
  StateVector& x() { return x_; }
  StateMatrix& P() { return P_; }

 private:
  StateVector x_ = StateVector::Zero();
  StateMatrix P_ = StateMatrix::Identity();
};

}  // namespace legd::estimator
