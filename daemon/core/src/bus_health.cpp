// BusHealthMonitor (bus_health.hpp).
#include "legd/daemon/bus_health.hpp"

#include <stdexcept>
#include <string>

#include "legd/daemon/fault_scan.hpp"

namespace legd::daemon {

BusHealthMonitor::BusHealthMonitor(std::size_t buses, const BusHealthPolicy& policy)
    : policy_(policy), count_(buses) {
  if (buses > kMaxBuses) {
    throw std::invalid_argument("BusHealthMonitor: " + std::to_string(buses) + " buses, at most " +
                                std::to_string(kMaxBuses));
  }
}

void BusHealthMonitor::warn(std::size_t bus, std::uint8_t kind, std::uint32_t n, std::uint64_t tick) noexcept {
  PerBus& b = buses_[bus];
  b.pending[kind] += n;
  const bool first = b.last_warned[kind] == 0;
  if (!first && tick - b.last_warned[kind] < policy_.warn_interval_ticks) return;
  if (n_warnings_ < warnings_.size()) {
    warnings_[n_warnings_++] = {static_cast<std::int16_t>(bus), kind, b.pending[kind]};
    b.pending[kind] = 0;
    b.last_warned[kind] = tick == 0 ? 1 : tick;
  }
}

std::span<const BusWarning> BusHealthMonitor::update(std::uint64_t tick, std::span<const BusSample> samples,
                                                     FaultMask& faults,
                                                     std::array<FaultInfo, kFaultCount>& details,
                                                     std::span<const std::int16_t>& recovered) noexcept {
  n_warnings_ = 0;
  std::size_t n_recovered = 0;
  const auto level = [&](Fault f, std::size_t bus) {
    if ((faults & mask(f)) == 0) details[fault_bit(f)] = {-1, static_cast<std::int32_t>(bus)};
    faults |= mask(f);
  };
  for (std::size_t i = 0; i < count_ && i < samples.size(); ++i) {
    PerBus& b = buses_[i];
    const BusSample& s = samples[i];
    const BusSample prev = b.seen ? b.last : s;
    b.last = s;
    b.seen = true;
    bool fault = false;
    // bus-off: at once
    if (s.controller_state == 3) {
      level(Fault::kBusOff, i);
      fault = true;
    }
    // error-passive: a warning at its onset, a fault when it lasts
    if (s.controller_state == 2) {
      if (!b.passive) {
        b.passive = true;
        b.passive_since = tick;
        warn(i, kBusWarnErrorPassive, 1, tick);
      }
      if (tick - b.passive_since >= policy_.error_passive_ticks) {
        level(Fault::kBusErrorPassive, i);
        fault = true;
      }
    } else {
      b.passive = false;
    }
    if (s.controller_state == 1 && prev.controller_state != 1) warn(i, kBusWarnErrorWarning, 1, tick);
    // commands not sent: k ticks in a row
    if (s.tx_failures > prev.tx_failures) {
      ++b.tx_run;
      warn(i, kBusWarnTxDropped, static_cast<std::uint32_t>(s.tx_failures - prev.tx_failures), tick);
    } else {
      b.tx_run = 0;
    }
    if (b.tx_run >= policy_.tx_full_ticks) {
      level(Fault::kBusTxFull, i);
      fault = true;
    }
    // receive overflow: reported
    if (s.rx_lost > prev.rx_lost) warn(i, kBusWarnRxOverflow, static_cast<std::uint32_t>(s.rx_lost - prev.rx_lost), tick);
    if (b.faulted && !fault) recovered_[n_recovered++] = static_cast<std::int16_t>(i);
    b.faulted = fault;
  }
  recovered = {recovered_.data(), n_recovered};
  return {warnings_.data(), n_warnings_};
}

}  // namespace legd::daemon
