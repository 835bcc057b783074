#pragma once
// The tick's fault levels for SafetyMachine::begin_tick, from what the drivers report:
// per joint the age of the last accepted reply [ticks] and the drive's status bits, and
// the loop's run of consecutive overruns. Pure; no dependency on legd::drivers (the
// daemon passes spans of its RobotState's fields).
//
// Real-time safe: scan_faults (no allocation, lock, log, throw or system call).

#include <cstdint>
#include <span>

#include "legd/daemon/events.hpp"

namespace legd::daemon {

struct FaultScanLimits {
  /// A joint whose last reply is older than this is stale. 2: two SYNCs in a row went
  /// unanswered; with age 0 = "replied this tick", DAMPING comes 3 ticks (7.5 ms at
  /// 400 Hz) after the last reply, inside issue 6's 10 ms.
  std::uint32_t max_reply_age_ticks = 2;
  std::uint16_t fault_status_bits = 0;  ///< drive status bits that are faults (mask)
  std::uint32_t overrun_limit = 10;     ///< loop.overrun_limit: K consecutive overruns
};

struct FaultScan {
  FaultMask faults = 0;     ///< kDriveStale, kDriveFault, kOverruns levels
  std::int16_t joint = -1;  ///< first joint stale or faulted, -1 if none
  std::int32_t detail = 0;  ///< that joint's age (stale) or status bits (fault)
};

/// `reply_age_ticks[i]`, `status[i]` per joint (a status span shorter than the ages
/// means no status for the rest). `joint` is the first joint, in joint order, that is
/// stale or faulted; `detail` its age if stale, else its fault bits. Real-time safe.
[[nodiscard]] FaultScan scan_faults(std::span<const std::uint32_t> reply_age_ticks,
                                    std::span<const std::uint16_t> status,
                                    std::uint32_t consecutive_overruns,
                                    const FaultScanLimits& limits) noexcept;

}  // namespace legd::daemon
