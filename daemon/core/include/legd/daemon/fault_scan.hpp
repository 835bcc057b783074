#pragma once
// The tick's fault levels for SafetyMachine::begin_tick, from what the drivers report:
// per joint the age of the last accepted reply [ticks], the drive's status bits and the
// measured position and velocity; the IMU's reply age; the loop's run of consecutive
// overruns. Pure; no dependency on legd::drivers (the daemon passes spans of its
// RobotState's fields). Each fault level comes with its own joint and detail
// (FaultScan::details), so that one fault's event never carries another's.
//
// Real-time safe: scan_faults (no allocation, lock, log, throw or system call).

#include <array>
#include <cstdint>
#include <span>

#include "legd/daemon/events.hpp"

namespace legd::daemon {

inline constexpr std::size_t kScanMaxJoints = 32;

struct FaultScanLimits {
  /// A joint whose last reply is older than this is stale. 2: two SYNCs in a row went
  /// unanswered; with age 0 = "replied this tick", DAMPING comes 3 ticks (7.5 ms at
  /// 400 Hz) after the last reply, inside issue 6's 10 ms. The same limit for the IMU.
  std::uint32_t max_reply_age_ticks = 2;
  std::uint16_t fault_status_bits = 0;  ///< drive status bits that are faults (mask)
  std::uint32_t overrun_limit = 10;     ///< loop.overrun_limit: K consecutive overruns
  /// Per joint (joint order): drives.limits. A measured position outside [lower, upper]
  /// or |velocity| above `velocity` of a joint that replied in time is a fault. Only
  /// checked when `check_joint_limits`.
  bool check_joint_limits = false;
  std::array<double, kScanMaxJoints> position_lower{};
  std::array<double, kScanMaxJoints> position_upper{};
  std::array<double, kScanMaxJoints> velocity{};
};

struct FaultScan {
  FaultMask faults = 0;     ///< levels
  std::int16_t joint = -1;  ///< first joint stale or faulted, -1 if none
  std::int32_t detail = 0;  ///< that joint's age (stale) or status bits (fault)
  /// Per fault bit b, the joint and detail of that fault (docs/daemon.md, "Faults").
  std::array<FaultInfo, kFaultCount> details{};
};

/// What scan_faults reads beyond the per-joint ages and status.
struct FaultScanExtra {
  std::span<const double> q;   ///< [rad] measured, joint order (empty: not checked)
  std::span<const double> dq;  ///< [rad/s] measured
  std::uint32_t imu_age_ticks = 0;
  bool check_imu = false;      ///< the IMU's age is a fault above the limit
};

/// `reply_age_ticks[i]`, `status[i]` per joint (a status span shorter than the ages
/// means no status for the rest). `joint` is the first joint, in joint order, that is
/// stale or faulted; `detail` its age if stale, else its fault bits. Real-time safe.
[[nodiscard]] FaultScan scan_faults(std::span<const std::uint32_t> reply_age_ticks,
                                    std::span<const std::uint16_t> status,
                                    std::uint32_t consecutive_overruns,
                                    const FaultScanLimits& limits) noexcept;
/// The same, plus the IMU's age and the measured positions and velocities against the
/// limits. Real-time safe.
[[nodiscard]] FaultScan scan_faults(std::span<const std::uint32_t> reply_age_ticks,
                                    std::span<const std::uint16_t> status,
                                    std::uint32_t consecutive_overruns, const FaultScanExtra& extra,
                                    const FaultScanLimits& limits) noexcept;

/// Bit index of a fault (kDriveStale 0, kOverruns 1, ...). Real-time safe.
[[nodiscard]] constexpr std::size_t fault_bit(Fault f) noexcept {
  std::size_t b = 0;
  while (b < 31 && (static_cast<FaultMask>(f) >> b) != 1U) ++b;
  return b;
}

}  // namespace legd::daemon
