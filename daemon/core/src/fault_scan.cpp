// scan_faults (fault_scan.hpp).
#include "legd/daemon/fault_scan.hpp"

#include <limits>

namespace legd::daemon {

FaultScan scan_faults(std::span<const std::uint32_t> reply_age_ticks,
                      std::span<const std::uint16_t> status, std::uint32_t consecutive_overruns,
                      const FaultScanLimits& limits) noexcept {
  FaultScan s;
  for (std::size_t i = 0; i < reply_age_ticks.size(); ++i) {
    const bool stale = reply_age_ticks[i] > limits.max_reply_age_ticks;
    const std::uint16_t bits = i < status.size() ? status[i] & limits.fault_status_bits : 0;
    if (stale) s.faults |= mask(Fault::kDriveStale);
    if (bits != 0) s.faults |= mask(Fault::kDriveFault);
    if ((stale || bits != 0) && s.joint < 0) {
      s.joint = static_cast<std::int16_t>(i);
      const std::uint32_t age = reply_age_ticks[i];
      s.detail =
          stale ? static_cast<std::int32_t>(
                      age > static_cast<std::uint32_t>(std::numeric_limits<std::int32_t>::max())
                          ? std::numeric_limits<std::int32_t>::max()
                          : age)
                : static_cast<std::int32_t>(bits);
    }
  }
  if (limits.overrun_limit > 0 && consecutive_overruns >= limits.overrun_limit) {
    s.faults |= mask(Fault::kOverruns);
  }
  return s;
}

}  // namespace legd::daemon
