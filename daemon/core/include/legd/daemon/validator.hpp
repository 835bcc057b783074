#pragma once
// OutputValidator: the daemon's check of a controller plugin's output before anything of
// it is sent to the drives.
//
// Checks, per joint in joint order, stopping at the first failure:
//   joint count   out.joint_count == the configured count
//   mode          joint_mode is LEGD_JOINT_MODE_TORQUE or _IMPEDANCE
//   finite        tau (and, in impedance mode, q_des, dq_des, kp, kd) finite
//   gains         impedance kp, kd >= 0
//   torque limit  |tau| <= torque_limit[joint]
//   rate limit    |tau - tau_prev| <= rate_limit[joint] (per tick), where tau_prev is the
//                 torque of the last output that passed, or what reset() set (with the
//                 measured q, dq given, tau of an impedance-mode joint is the torque it
//                 will apply: tau + kp (q_des - q) + kd (dq_des - dq))
//
// Rejected, never clipped: an output that fails any check is not sent at all (the
// daemon goes to DAMPING). Clipping one joint of a whole-body solution would send a
// torque set that no controller computed, with the balance of forces broken in ways
// nobody checked; a plugin that produces such outputs is faulty and the robot is safer
// damped. The result names the check and the joint, as one integer code for telemetry.
//
// In impedance mode only the feed-forward torque is limited here; the drive adds
// kp (q_des - q) + kd (dq_des - dq) and enforces its own torque limit.
//
// Real-time safe: check, validate, reset, the accessors and check_name (a string
// literal). Not real-time safe: the constructor and make_validator_limits (they throw).

#include <array>
#include <cstdint>
#include <span>

#include "legd/controller/plugin_api.h"

namespace legd::config {
struct Config;
}

namespace legd::daemon {

enum class Check : std::uint8_t {
  kOk = 0,
  kJointCount = 1,  ///< joint_count wrong (joint = the count received, clamped to 255)
  kUnknownMode = 2,
  kNotFinite = 3,  ///< NaN or infinity
  kNegativeGain = 4,
  kTorqueLimit = 5,
  kRateLimit = 6,
};

struct ValidationResult {
  Check check = Check::kOk;
  std::uint32_t joint = 0;  ///< the first joint that failed (kJointCount: the count received)
  double value = 0.0;       ///< the offending value (tau, |dtau|, ...; the count for kJointCount)
  double limit = 0.0;       ///< the limit it broke (0 where there is none)
  [[nodiscard]] bool ok() const noexcept { return check == Check::kOk; }
  /// check * 256 + joint: one integer for event_t.code's detail / telemetry; 0 when ok.
  [[nodiscard]] std::int32_t code() const noexcept {
    return ok() ? 0
                : static_cast<std::int32_t>(check) * 256 + static_cast<std::int32_t>(joint & 0xFF);
  }
};

/// "joint count", "mode", "not finite", "negative gain", "torque limit", "rate limit".
[[nodiscard]] const char* check_name(Check c) noexcept;

struct ValidatorLimits {
  std::uint32_t joint_count = 0;
  std::array<double, LEGD_MAX_JOINTS> torque_limit{};  ///< [Nm] > 0
  std::array<double, LEGD_MAX_JOINTS> rate_limit{};    ///< [Nm per tick] > 0
};

/// Limits from legd.yaml: drives.limits[i].torque and drives.torque_rate_limit [Nm/s]
/// times the period. Not real-time safe (throws std::invalid_argument if empty or too many joints).
ValidatorLimits make_validator_limits(const config::Config& config);

class OutputValidator {
 public:
  /// Throws std::invalid_argument for a count of 0 or above LEGD_MAX_JOINTS, or a limit
  /// that is not finite and > 0. tau_prev starts at zero. Not real-time safe.
  explicit OutputValidator(const ValidatorLimits& limits);

  /// The checks, against the current tau_prev; changes nothing. Real-time safe.
  [[nodiscard]] ValidationResult check(const legd_controller_output& out) const noexcept;
  /// check(); when it passes, its tau becomes tau_prev. Counts failures. Real-time safe.
  ValidationResult validate(const legd_controller_output& out) noexcept;
  /// The same with the measured joint positions and velocities (joint order): the rate
  /// limit then applies to the torque the drive will apply, which for a joint in
  /// impedance mode is tau + kp (q_des - q) + kd (dq_des - dq), not the feed-forward
  /// alone; that torque becomes tau_prev. (A joint-impedance output that holds a posture
  /// with zero feed-forward is continuous with the torque the joint carries; its
  /// feed-forward is not.) Real-time safe.
  [[nodiscard]] ValidationResult check(const legd_controller_output& out, std::span<const double> q,
                                       std::span<const double> dq) const noexcept;
  ValidationResult validate(const legd_controller_output& out, std::span<const double> q,
                            std::span<const double> dq) noexcept;
  /// Sets tau_prev [Nm] (joint_count entries; missing ones 0, non-finite ones 0), e.g. to
  /// the measured joint torques when CONTROL starts, so that the rate limit is relative
  /// to what the joints apply now. Real-time safe.
  void reset(std::span<const double> tau_prev) noexcept;

  [[nodiscard]] std::span<const double> tau_prev() const noexcept {
    return {tau_prev_.data(), limits_.joint_count};
  }
  [[nodiscard]] const ValidatorLimits& limits() const noexcept { return limits_; }
  [[nodiscard]] std::uint64_t rejected() const noexcept { return rejected_; }

 private:
  [[nodiscard]] double applied_torque(const legd_controller_output& out, std::uint32_t i,
                                      std::span<const double> q, std::span<const double> dq) const noexcept;
  ValidatorLimits limits_;
  std::array<double, LEGD_MAX_JOINTS> tau_prev_{};
  std::uint64_t rejected_ = 0;
};

}  // namespace legd::daemon
