// scan_faults (fault_scan.hpp).
#include "legd/daemon/fault_scan.hpp"

#include <cmath>
#include <limits>

namespace legd::daemon {
namespace {

std::int32_t clamp_i32(double v) noexcept {
  if (!(v == v)) return 0;
  if (v > 2.0e9) return 2'000'000'000;
  if (v < -2.0e9) return -2'000'000'000;
  return static_cast<std::int32_t>(std::lround(v));
}

std::int32_t age_detail(std::uint32_t age) noexcept {
  return static_cast<std::int32_t>(
      age > static_cast<std::uint32_t>(std::numeric_limits<std::int32_t>::max())
          ? std::numeric_limits<std::int32_t>::max()
          : age);
}

void set(FaultScan& s, Fault f, std::int16_t joint, std::int32_t detail) noexcept {
  const std::size_t b = fault_bit(f);
  if ((s.faults & mask(f)) == 0) s.details[b] = {joint, detail};  // the first one found
  s.faults |= mask(f);
}

}  // namespace

FaultScan scan_faults(std::span<const std::uint32_t> reply_age_ticks,
                      std::span<const std::uint16_t> status, std::uint32_t consecutive_overruns,
                      const FaultScanLimits& limits) noexcept {
  return scan_faults(reply_age_ticks, status, consecutive_overruns, FaultScanExtra{}, limits);
}

FaultScan scan_faults(std::span<const std::uint32_t> reply_age_ticks,
                      std::span<const std::uint16_t> status, std::uint32_t consecutive_overruns,
                      const FaultScanExtra& extra, const FaultScanLimits& limits) noexcept {
  FaultScan s;
  for (std::size_t i = 0; i < reply_age_ticks.size(); ++i) {
    const auto joint = static_cast<std::int16_t>(i);
    const std::uint32_t age = reply_age_ticks[i];
    const bool stale = age > limits.max_reply_age_ticks;
    const std::uint16_t bits = i < status.size() ? status[i] & limits.fault_status_bits : 0;
    if (stale) set(s, Fault::kDriveStale, joint, age_detail(age));
    if (bits != 0) set(s, Fault::kDriveFault, joint, static_cast<std::int32_t>(bits));
    if ((stale || bits != 0) && s.joint < 0) {
      s.joint = joint;
      s.detail = stale ? age_detail(age) : static_cast<std::int32_t>(bits);
    }
    // Limits, on readings that are fresh (a stale reading is the stale fault's business).
    if (limits.check_joint_limits && !stale && i < kScanMaxJoints && i < extra.q.size() &&
        i < extra.dq.size()) {
      const double q = extra.q[i];
      const double dq = extra.dq[i];
      if (std::isfinite(q) && (q < limits.position_lower[i] || q > limits.position_upper[i])) {
        set(s, Fault::kPositionLimit, joint, clamp_i32(q * 1e3));
      }
      if (std::isfinite(dq) && std::fabs(dq) > limits.velocity[i]) {
        set(s, Fault::kVelocityLimit, joint, clamp_i32(dq * 1e3));
      }
    }
  }
  if (extra.check_imu && extra.imu_age_ticks > limits.max_reply_age_ticks) {
    set(s, Fault::kImuStale, -1, age_detail(extra.imu_age_ticks));
  }
  if (limits.overrun_limit > 0 && consecutive_overruns >= limits.overrun_limit) {
    set(s, Fault::kOverruns, -1, static_cast<std::int32_t>(consecutive_overruns));
  }
  return s;
}

}  // namespace legd::daemon
