// BusHealthMonitor: the declared policy per bus condition (docs/daemon.md, "Faults"),
// tick by tick, with samples as the transport's counters would give them.
#include "legd/daemon/bus_health.hpp"

#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "legd/daemon/fault_scan.hpp"
#include "legd/testing/alloc_counter.hpp"

namespace legd::daemon {
namespace {

struct Tick {
  FaultMask faults = 0;
  std::array<FaultInfo, kFaultCount> details{};
  std::vector<BusWarning> warnings;
  std::vector<std::int16_t> recovered;
};

Tick step(BusHealthMonitor& m, std::uint64_t tick, const std::vector<BusSample>& s) {
  Tick t;
  std::span<const std::int16_t> rec;
  for (const auto& w : m.update(tick, s, t.faults, t.details, rec)) t.warnings.push_back(w);
  t.recovered.assign(rec.begin(), rec.end());
  return t;
}

TEST(BusHealth, ErrorWarningIsReportedOnChangeOnly) {
  BusHealthMonitor m(2, {});
  std::vector<BusSample> s(2);
  EXPECT_TRUE(step(m, 1, s).warnings.empty());
  s[1].controller_state = 1;
  auto t = step(m, 2, s);
  ASSERT_EQ(t.warnings.size(), 1u);
  EXPECT_EQ(t.warnings[0].bus, 1);
  EXPECT_EQ(t.warnings[0].kind, kBusWarnErrorWarning);
  EXPECT_EQ(t.faults, 0u);
  for (std::uint64_t k = 3; k < 100; ++k) EXPECT_TRUE(step(m, k, s).warnings.empty()) << k;
}

TEST(BusHealth, BusOffIsAFaultAtOnceAndItsClearingIsReported) {
  BusHealthMonitor m(4, {});
  std::vector<BusSample> s(4);
  (void)step(m, 1, s);
  s[2].controller_state = 3;
  auto t = step(m, 2, s);
  EXPECT_EQ(t.faults, mask(Fault::kBusOff));
  EXPECT_EQ(t.details[fault_bit(Fault::kBusOff)].detail, 2);
  EXPECT_TRUE(t.recovered.empty());
  s[2].controller_state = 0;
  t = step(m, 3, s);
  EXPECT_EQ(t.faults, 0u);
  ASSERT_EQ(t.recovered.size(), 1u);
  EXPECT_EQ(t.recovered[0], 2);
}

TEST(BusHealth, SendFailuresAreWarnedOncePerIntervalAndKInARowAreAFault) {
  BusHealthPolicy p;
  p.tx_full_ticks = 3;
  p.warn_interval_ticks = 10;
  BusHealthMonitor m(1, p);
  std::vector<BusSample> s(1);
  (void)step(m, 1, s);
  int warnings = 0;
  std::uint32_t counted = 0;
  for (std::uint64_t k = 2; k <= 21; ++k) {
    s[0].tx_failures += 2;  // SYNC and the commands, every tick
    const auto t = step(m, k, s);
    for (const auto& w : t.warnings) {
      ++warnings;
      counted += w.count;
    }
    EXPECT_EQ((t.faults & mask(Fault::kBusTxFull)) != 0, k >= 4) << k;
  }
  EXPECT_EQ(warnings, 2);      // ticks 2 and 12
  EXPECT_EQ(counted, 2u + 20u);  // every failure counted, none lost between reports
  const auto t = step(m, 22, s);  // a tick whose sends went through
  EXPECT_EQ(t.faults, 0u);
  EXPECT_EQ(t.recovered.size(), 1u);
}

TEST(BusHealth, ErrorPassiveMustLastToBeAFault) {
  BusHealthPolicy p;
  p.error_passive_ticks = 5;
  BusHealthMonitor m(1, p);
  std::vector<BusSample> s(1);
  s[0].controller_state = 2;
  for (std::uint64_t k = 10; k < 15; ++k) EXPECT_EQ(step(m, k, s).faults, 0u) << k;
  EXPECT_EQ(step(m, 15, s).faults, mask(Fault::kBusErrorPassive));
  s[0].controller_state = 1;  // back to warning: not passive any more
  EXPECT_EQ(step(m, 16, s).faults, 0u);
}

TEST(BusHealth, ReceiveLossesAreReportedWithTheirCount) {
  BusHealthMonitor m(1, {});
  std::vector<BusSample> s(1);
  (void)step(m, 1, s);
  s[0].rx_lost = 44;
  const auto t = step(m, 2, s);
  ASSERT_EQ(t.warnings.size(), 1u);
  EXPECT_EQ(t.warnings[0].kind, kBusWarnRxOverflow);
  EXPECT_EQ(t.warnings[0].count, 44u);
  EXPECT_EQ(t.faults, 0u);
}

TEST(BusHealth, UpdateAllocatesNothing) {
  BusHealthMonitor m(4, {});
  std::array<BusSample, 4> s{};
  std::size_t allocations = 0;
  for (std::uint64_t k = 1; k < 2000; ++k) {
    s[k % 4].controller_state = static_cast<std::uint8_t>((k / 7) % 4);
    s[(k + 1) % 4].tx_failures += k % 3;
    s[(k + 2) % 4].rx_lost += k % 5;
    FaultMask f = 0;
    std::array<FaultInfo, kFaultCount> d{};
    std::span<const std::int16_t> rec;
    testing::AllocationCounter c;
    (void)m.update(k, s, f, d, rec);
    allocations += c.allocations();
  }
  EXPECT_EQ(allocations, 0u);
}

}  // namespace
}  // namespace legd::daemon
