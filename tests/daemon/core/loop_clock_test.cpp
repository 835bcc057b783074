// PeriodicLoop: absolute deadlines on one grid, missed periods skipped (never a burst)
// and counted, overruns and their run length, the window summary. With a fake clock,
// deterministically; with the real clock, functional checks only (no timing asserted).
#include "legd/daemon/loop_clock.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <memory>

#include "test_util.hpp"

namespace legd::daemon {
namespace {

using namespace std::chrono_literals;
constexpr std::int64_t kPeriod = 2'500'000;  // 400 Hz

TEST(PeriodicLoop, OnTimeTicksFollowTheGridAndRecordLatency) {
  test::FakeClock clock;
  clock.wake_latency_ns = 55'000;
  auto loop = std::make_unique<PeriodicLoop>(clock, 2500us);
  const std::int64_t t0 = clock.now;
  loop->start();
  for (std::uint64_t k = 0; k < 100; ++k) {
    const LoopTick t = loop->wait();
    EXPECT_EQ(t.tick, k);
    EXPECT_EQ(t.deadline_ns, t0 + static_cast<std::int64_t>(k + 1) * kPeriod);
    EXPECT_EQ(t.latency_ns, 55'000);
    EXPECT_EQ(t.skipped, 0u);
    clock.advance(100'000);  // the tick's work
    EXPECT_FALSE(loop->finish_tick());
  }
  EXPECT_EQ(loop->missed_periods(), 0u);
  EXPECT_EQ(loop->overruns(), 0u);
  EXPECT_EQ(loop->stats().period.min(), kPeriod);  // absolute deadlines: no drift
  EXPECT_EQ(loop->stats().period.max(), kPeriod);
  EXPECT_EQ(loop->stats().tick_duration.max(), 100'000);
  EXPECT_EQ(clock.sleeps, 100);
}

TEST(PeriodicLoop, ALongTickSkipsTheMissedPeriodsInsteadOfBursting) {
  test::FakeClock clock;
  auto loop = std::make_unique<PeriodicLoop>(clock, 2500us);
  const std::int64_t t0 = clock.now;
  loop->start();
  for (int k = 0; k < 3; ++k) {
    loop->wait();
    loop->finish_tick();
  }
  const LoopTick before = loop->wait();  // tick 3, deadline t0 + 4 periods
  ASSERT_EQ(before.tick, 3u);
  clock.advance(3 * kPeriod + kPeriod / 2);  // 3.5 periods of work
  EXPECT_TRUE(loop->finish_tick());
  // Deadlines t0+5p, t0+6p have passed; the loop runs once, for t0+7p, at once.
  const LoopTick late = loop->wait();
  EXPECT_EQ(late.skipped, 2u);
  EXPECT_EQ(late.tick, 6u);  // advanced by the periods elapsed
  EXPECT_EQ(late.deadline_ns, t0 + 7 * kPeriod);
  EXPECT_EQ(late.latency_ns, kPeriod / 2);
  EXPECT_EQ(loop->missed_periods(), 2u);
  loop->finish_tick();
  // The next one sleeps until the next grid deadline: no burst of catch-up ticks.
  const int sleeps = clock.sleeps;
  const LoopTick next = loop->wait();
  EXPECT_EQ(next.tick, 7u);
  EXPECT_EQ(next.deadline_ns, t0 + 8 * kPeriod);
  EXPECT_EQ(next.wake_ns, t0 + 8 * kPeriod);
  EXPECT_EQ(clock.sleeps, sleeps + 1);
  EXPECT_EQ(next.skipped, 0u);
}

TEST(PeriodicLoop, ALateWakeUpOfMoreThanAPeriodAlsoSkips) {
  test::FakeClock clock;
  auto loop = std::make_unique<PeriodicLoop>(clock, 2500us);
  const std::int64_t t0 = clock.now;
  loop->start();
  clock.wake_latency_ns = kPeriod + 1000;  // the scheduler wakes us very late
  const LoopTick t = loop->wait();
  EXPECT_EQ(t.skipped, 1u);
  EXPECT_EQ(t.tick, 1u);
  EXPECT_EQ(t.deadline_ns, t0 + 2 * kPeriod);
  EXPECT_EQ(t.latency_ns, 1000);
  EXPECT_EQ((t.deadline_ns - t0) / kPeriod - 1, static_cast<std::int64_t>(t.tick));
}

TEST(PeriodicLoop, ConsecutiveOverrunsAreCountedAndResetByAnOnTimeTick) {
  test::FakeClock clock;
  auto loop = std::make_unique<PeriodicLoop>(clock, 2500us);
  loop->start();
  for (std::uint32_t k = 1; k <= 5; ++k) {
    loop->wait();
    clock.advance(kPeriod + 1);  // just past the next deadline
    EXPECT_TRUE(loop->finish_tick());
    EXPECT_EQ(loop->consecutive_overruns(), k);
  }
  loop->wait();
  clock.advance(kPeriod / 10);
  EXPECT_FALSE(loop->finish_tick());
  EXPECT_EQ(loop->consecutive_overruns(), 0u);
  EXPECT_EQ(loop->overruns(), 5u);
  // A tick that wakes late and works briefly can still run into the next period.
  clock.wake_latency_ns = kPeriod - 1000;
  loop->wait();
  clock.advance(2000);
  EXPECT_TRUE(loop->finish_tick());
}

TEST(PeriodicLoop, TheWindowSummaryHasTheFiguresOfLoopTimingT) {
  test::FakeClock clock;
  auto loop = std::make_unique<PeriodicLoop>(clock, 2500us);
  loop->start();
  for (int k = 0; k < 1000; ++k) {
    clock.wake_latency_ns = (k % 100 == 99) ? 400'000 : 50'000;  // 1 % late wake-ups
    loop->wait();
    clock.advance(80'000);
    loop->finish_tick();
  }
  const LoopTimingSummary s = loop->take_window();
  EXPECT_EQ(s.window_ticks, 1000u);
  EXPECT_EQ(s.first_tick, 0u);
  EXPECT_EQ(s.period_target_us, 2500);
  EXPECT_NEAR(s.wakeup_latency_p50_us, 50.0, 50.0 / 32);
  EXPECT_NEAR(s.wakeup_latency_p999_us, 400.0, 400.0 / 32);
  EXPECT_DOUBLE_EQ(s.wakeup_latency_max_us, 400.0);
  EXPECT_NEAR(s.wakeup_latency_mean_us, 0.99 * 50 + 0.01 * 400, 1e-9);
  EXPECT_NEAR(s.tick_duration_p99_us, 80.0, 80.0 / 32);
  EXPECT_DOUBLE_EQ(s.tick_duration_max_us, 80.0);
  EXPECT_EQ(s.overrun_count, 0u);
  EXPECT_EQ(s.missed_periods, 0u);
  // A new window begins at the next tick; counters since start are kept.
  loop->wait();
  loop->finish_tick();
  const LoopTimingSummary s2 = loop->take_window();
  EXPECT_EQ(s2.window_ticks, 1u);
  EXPECT_EQ(s2.first_tick, 1000u);
}

TEST(PeriodicLoop, RejectsANonPositivePeriod) {
  test::FakeClock clock;
  EXPECT_THROW((PeriodicLoop{clock, 0ns}), std::invalid_argument);
  EXPECT_THROW((PeriodicLoop{clock, -1ms}), std::invalid_argument);
}

// The real clock: it returns, ticks advance, deadlines lie on one grid and are never
// woken before. Nothing about how late.
TEST(PeriodicLoop, RealMonotonicClockRunsFunctionally) {
  MonotonicClock clock;
  const std::int64_t a = clock.now_ns();
  const std::int64_t b = clock.now_ns();
  EXPECT_LE(a, b);
  auto loop = std::make_unique<PeriodicLoop>(clock, 1ms);
  loop->start();
  const LoopTick first = loop->wait();
  std::uint64_t last_tick = first.tick;
  for (int k = 0; k < 30; ++k) {
    const LoopTick t = loop->wait();
    EXPECT_GT(t.tick, last_tick);
    EXPECT_GE(t.wake_ns, t.deadline_ns);  // absolute sleep never returns early
    EXPECT_EQ((t.deadline_ns - first.deadline_ns) % 1'000'000, 0);
    EXPECT_EQ(static_cast<std::int64_t>(t.tick - first.tick),
              (t.deadline_ns - first.deadline_ns) / 1'000'000);
    loop->finish_tick();
    last_tick = t.tick;
  }
  EXPECT_EQ(loop->stats().wakeup_latency.count(), 31u);
}

}  // namespace
}  // namespace legd::daemon
