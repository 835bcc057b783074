// OutputValidator (validator.hpp).
#include "legd/daemon/validator.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "legd/config/config.hpp"

namespace legd::daemon {

const char* check_name(Check c) noexcept {
  switch (c) {
    case Check::kOk: return "ok";
    case Check::kJointCount: return "joint count";
    case Check::kUnknownMode: return "mode";
    case Check::kNotFinite: return "not finite";
    case Check::kNegativeGain: return "negative gain";
    case Check::kTorqueLimit: return "torque limit";
    case Check::kRateLimit: return "rate limit";
  }
  return "unknown check";
}

ValidatorLimits make_validator_limits(const config::Config& config) {
  const std::size_t n = config.num_joints();
  if (n == 0 || n > LEGD_MAX_JOINTS || config.drives.limits.size() != n) {
    throw std::invalid_argument("make_validator_limits: " + std::to_string(n) + " joints with " +
                                std::to_string(config.drives.limits.size()) + " limits (1.." +
                                std::to_string(LEGD_MAX_JOINTS) + ")");
  }
  if (config.loop.rate_hz <= 0)
    throw std::invalid_argument("make_validator_limits: loop.rate_hz <= 0");
  ValidatorLimits l;
  l.joint_count = static_cast<std::uint32_t>(n);
  const double per_tick =
      config.drives.torque_rate_limit / static_cast<double>(config.loop.rate_hz);
  for (std::size_t i = 0; i < n; ++i) {
    l.torque_limit[i] = config.drives.limits[i].torque;
    l.rate_limit[i] = per_tick;
  }
  return l;
}

OutputValidator::OutputValidator(const ValidatorLimits& limits) : limits_(limits) {
  if (limits.joint_count == 0 || limits.joint_count > LEGD_MAX_JOINTS) {
    throw std::invalid_argument("OutputValidator: joint_count " +
                                std::to_string(limits.joint_count) + " outside 1.." +
                                std::to_string(LEGD_MAX_JOINTS));
  }
  for (std::uint32_t i = 0; i < limits.joint_count; ++i) {
    if (!std::isfinite(limits.torque_limit[i]) || !(limits.torque_limit[i] > 0.0) ||
        !std::isfinite(limits.rate_limit[i]) || !(limits.rate_limit[i] > 0.0)) {
      throw std::invalid_argument("OutputValidator: limits of joint " + std::to_string(i) +
                                  " must be finite and > 0");
    }
  }
}

double OutputValidator::applied_torque(const legd_controller_output& out, std::uint32_t i,
                                       std::span<const double> q,
                                       std::span<const double> dq) const noexcept {
  if (out.joint_mode[i] != LEGD_JOINT_MODE_IMPEDANCE || i >= q.size() || i >= dq.size()) {
    return out.tau[i];
  }
  return out.tau[i] + out.kp[i] * (out.q_des[i] - q[i]) + out.kd[i] * (out.dq_des[i] - dq[i]);
}

ValidationResult OutputValidator::check(const legd_controller_output& out) const noexcept {
  return check(out, {}, {});
}

ValidationResult OutputValidator::check(const legd_controller_output& out, std::span<const double> q,
                                        std::span<const double> dq) const noexcept {
  const std::uint32_t n = limits_.joint_count;
  if (out.joint_count != n) {
    return {Check::kJointCount, out.joint_count > 255 ? 255U : out.joint_count,
            static_cast<double>(out.joint_count), static_cast<double>(n)};
  }
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint8_t mode = out.joint_mode[i];
    if (mode != LEGD_JOINT_MODE_TORQUE && mode != LEGD_JOINT_MODE_IMPEDANCE) {
      return {Check::kUnknownMode, i, static_cast<double>(mode), 0.0};
    }
    const double tau = out.tau[i];
    if (!std::isfinite(tau)) return {Check::kNotFinite, i, tau, 0.0};
    if (mode == LEGD_JOINT_MODE_IMPEDANCE) {
      for (const double v : {out.q_des[i], out.dq_des[i], out.kp[i], out.kd[i]}) {
        if (!std::isfinite(v)) return {Check::kNotFinite, i, v, 0.0};
      }
      if (out.kp[i] < 0.0) return {Check::kNegativeGain, i, out.kp[i], 0.0};
      if (out.kd[i] < 0.0) return {Check::kNegativeGain, i, out.kd[i], 0.0};
    }
    // The limit itself passes, and so does a solver's rounding at it (1e-9 relative): a
    // QP that bounds |tau| by the limit returns it to its primal tolerance.
    if (std::fabs(tau) > limits_.torque_limit[i] * (1.0 + 1e-9)) {
      return {Check::kTorqueLimit, i, tau, limits_.torque_limit[i]};
    }
    const double applied = applied_torque(out, i, q, dq);
    if (!std::isfinite(applied)) return {Check::kNotFinite, i, applied, 0.0};
    const double step = std::fabs(applied - tau_prev_[i]);
    if (step > limits_.rate_limit[i]) return {Check::kRateLimit, i, step, limits_.rate_limit[i]};
  }
  return {};
}

ValidationResult OutputValidator::validate(const legd_controller_output& out) noexcept {
  return validate(out, {}, {});
}

ValidationResult OutputValidator::validate(const legd_controller_output& out, std::span<const double> q,
                                           std::span<const double> dq) noexcept {
  const ValidationResult r = check(out, q, dq);
  if (r.ok()) {
    for (std::uint32_t i = 0; i < limits_.joint_count; ++i) tau_prev_[i] = applied_torque(out, i, q, dq);
  } else {
    ++rejected_;
  }
  return r;
}

void OutputValidator::reset(std::span<const double> tau_prev) noexcept {
  std::array<double, LEGD_MAX_JOINTS> next{};  // tau_prev may alias tau_prev_
  for (std::uint32_t i = 0; i < limits_.joint_count && i < tau_prev.size(); ++i) {
    next[i] = std::isfinite(tau_prev[i]) ? tau_prev[i] : 0.0;
  }
  tau_prev_ = next;
}

}  // namespace legd::daemon
