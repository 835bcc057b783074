#pragma once
// BusHealthMonitor: each CAN bus's health, per tick, into fault levels and warnings: the
// declared policy of docs/daemon.md ("Faults"):
//
//   condition (per bus)                      reaction
//   bus-off (error frame CAN_ERR_BUSOFF)     fault kBusOff at once: DAMPING, the bus named
//   error-passive for error_passive_ticks    warning at its onset, then fault kBusErrorPassive
//   error-warning                            warning (on change)
//   commands not sent (ENOBUFS, EAGAIN,      counted every tick; tx_full_ticks ticks in a row:
//   other send errors)                       fault kBusTxFull; fewer: a warning
//   receive overflow (SO_RXQ_OVFL, the       warning (rate-limited) with the count; the replies
//   controller's own overflow)               lost are the stale-drive fault's business
//
// A fault level clears when its condition does (error-active again, a send that goes
// through); the robot stays in DAMPING until the operator asks otherwise, and a
// kBusRecovered event says the bus is back. Warnings of one kind on one bus come at most
// once per warn_interval_ticks, each with the count since the last one.
//
// Pure (no dependency on the drivers: the daemon gives a BusSample per bus). Real-time
// safe: update() and the accessors (no allocation, lock, log, throw or system call).
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "legd/daemon/events.hpp"

namespace legd::daemon {

struct BusHealthPolicy {
  std::uint32_t error_passive_ticks = 40;   ///< 100 ms at 400 Hz
  std::uint32_t tx_full_ticks = 3;          ///< k ticks in a row with commands not sent
  std::uint32_t warn_interval_ticks = 400;  ///< one warning per bus and kind per second
};

/// One bus's state this tick (the transport's counters, cumulative since open).
struct BusSample {
  std::uint8_t controller_state = 0;  ///< 0 error-active, 1 warning, 2 passive, 3 bus-off
  std::uint64_t tx_failures = 0;      ///< send() calls cut short (ENOBUFS + EAGAIN + errors)
  std::uint64_t rx_lost = 0;          ///< frames lost on receive (socket + controller)
};

struct BusWarning {
  std::int16_t bus = 0;
  std::uint8_t kind = 0;     ///< kBusWarn* (events.hpp)
  std::uint32_t count = 0;   ///< occurrences since the last warning of this kind
};

class BusHealthMonitor {
 public:
  static constexpr std::size_t kMaxBuses = 8;
  /// Not real-time safe: throws std::invalid_argument for more than kMaxBuses buses.
  BusHealthMonitor(std::size_t buses, const BusHealthPolicy& policy);

  /// One tick: ORs kBusOff / kBusErrorPassive / kBusTxFull levels into `faults` and their
  /// details (joint -1, detail = the first bus concerned) into `details`. Returns the
  /// warnings of this tick and, through `recovered`, the buses whose fault cleared.
  std::span<const BusWarning> update(std::uint64_t tick, std::span<const BusSample> samples,
                                     FaultMask& faults, std::array<FaultInfo, kFaultCount>& details,
                                     std::span<const std::int16_t>& recovered) noexcept;

  [[nodiscard]] const BusHealthPolicy& policy() const noexcept { return policy_; }
  /// Ticks in a row with commands not sent on `bus` (telemetry).
  [[nodiscard]] std::uint32_t tx_fail_run(std::size_t bus) const noexcept { return buses_[bus].tx_run; }

 private:
  struct PerBus {
    BusSample last{};
    bool seen = false;
    std::uint64_t passive_since = 0;
    bool passive = false;
    std::uint32_t tx_run = 0;
    bool faulted = false;
    std::array<std::uint64_t, 8> last_warned{};  // tick of the last warning, by kind
    std::array<std::uint32_t, 8> pending{};      // occurrences not reported yet, by kind
  };
  void warn(std::size_t bus, std::uint8_t kind, std::uint32_t n, std::uint64_t tick) noexcept;

  BusHealthPolicy policy_;
  std::size_t count_;
  std::array<PerBus, kMaxBuses> buses_{};
  std::array<BusWarning, 4 * kMaxBuses> warnings_{};
  std::size_t n_warnings_ = 0;
  std::array<std::int16_t, kMaxBuses> recovered_{};
};

}  // namespace legd::daemon
