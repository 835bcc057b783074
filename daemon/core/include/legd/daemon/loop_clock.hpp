#pragma once
// The real-time loop's clock: a periodic schedule on absolute CLOCK_MONOTONIC deadlines
// (clock_nanosleep with TIMER_ABSTIME, so errors never accumulate), which skips the
// periods it missed instead of running them back to back, and counts them, plus the
// loop's timing statistics (period, wake-up latency, tick duration) in fixed histograms.
//
//   MonotonicClock clock;
//   PeriodicLoop loop(clock, cfg.loop.period());
//   loop.start();
//   while (!stop.load(std::memory_order_relaxed)) {
//     const LoopTick t = loop.wait();   // t.tick: the controller's clock
//     ... the tick's work ...
//     loop.finish_tick();               // duration, overruns (consecutive: the K limit)
//   }
//
// Skipping: when the loop wakes (or finishes a tick) after one or more later deadlines
// have passed, those periods are skipped: the tick counter advances by the periods
// elapsed (so tick * period stays the time since start, as legd_robot_state.tick
// requires) and the next deadline is the first one still in the future. Never a burst.
//
// Overrun: a tick whose work ended after the next deadline (it ran into the next period).
// That is stricter than "duration > period" (wake-up latency counts too) and is what
// makes the next period late. consecutive_overruns() feeds the K-in-a-row fault.
//
// The clock is an interface so that tests drive the loop with a fake clock; the real one
// is MonotonicClock. Real-time safe: Clock::now/sleep_until of MonotonicClock (vDSO
// clock_gettime, clock_nanosleep: the one blocking call the loop is meant to make),
// PeriodicLoop's functions, LoopStats. Construction validates and throws (not RT).

#include <chrono>
#include <cstdint>

#include "legd/daemon/histogram.hpp"

namespace legd::daemon {

/// A monotonic time source and absolute sleep, in nanoseconds.
class Clock {
 public:
  virtual ~Clock() = default;
  /// Current time [ns].
  [[nodiscard]] virtual std::int64_t now_ns() noexcept = 0;
  /// Sleeps until now_ns() >= deadline_ns (returns at once if it has passed).
  virtual void sleep_until(std::int64_t deadline_ns) noexcept = 0;
};

/// CLOCK_MONOTONIC: clock_gettime and clock_nanosleep(TIMER_ABSTIME), retried on EINTR.
class MonotonicClock final : public Clock {
 public:
  [[nodiscard]] std::int64_t now_ns() noexcept override;
  void sleep_until(std::int64_t deadline_ns) noexcept override;
};

/// What wait() returns for one tick.
struct LoopTick {
  std::uint64_t tick = 0;        ///< ticks since start(): 0 for the first deadline
  std::int64_t deadline_ns = 0;  ///< the deadline this tick runs for
  std::int64_t wake_ns = 0;      ///< when the loop woke
  std::int64_t latency_ns = 0;   ///< wake_ns - deadline_ns, in [0, period) when on time
  std::uint64_t skipped = 0;     ///< periods skipped just before this tick
};

/// A window's timing, as legd_msgs::loop_timing_t wants it (all in microseconds).
struct LoopTimingSummary {
  std::uint64_t first_tick = 0;
  std::uint32_t window_ticks = 0;
  std::int32_t period_target_us = 0;
  double period_mean_us = 0, period_min_us = 0, period_max_us = 0;
  double period_p50_us = 0, period_p99_us = 0, period_p999_us = 0;
  double tick_duration_mean_us = 0, tick_duration_p50_us = 0, tick_duration_p99_us = 0;
  double tick_duration_p999_us = 0, tick_duration_max_us = 0;
  double wakeup_latency_mean_us = 0, wakeup_latency_p50_us = 0, wakeup_latency_p90_us = 0;
  double wakeup_latency_p99_us = 0, wakeup_latency_p999_us = 0, wakeup_latency_max_us = 0;
  std::uint64_t overrun_count = 0;   ///< since start
  std::uint64_t missed_periods = 0;  ///< since start
};

/// Histograms of one window of ticks plus counters since start.
struct LoopStats {
  LatencyHistogram period;          ///< wake-up to wake-up [ns]
  LatencyHistogram wakeup_latency;  ///< wake-up minus deadline [ns]
  LatencyHistogram tick_duration;   ///< wake-up to finish_tick [ns]
  std::uint64_t window_first_tick = 0;
  std::uint64_t overruns = 0;        ///< since start
  std::uint64_t missed_periods = 0;  ///< since start

  /// The window as a summary (percentiles walk the histograms once each).
  [[nodiscard]] LoopTimingSummary summarize(std::int64_t period_ns) const noexcept;
  /// Starts a new window at `first_tick` (the counters since start are kept).
  void reset_window(std::uint64_t first_tick) noexcept;
};

class PeriodicLoop {
 public:
  /// `clock` must outlive the loop. Throws std::invalid_argument for a period <= 0.
  PeriodicLoop(Clock& clock, std::chrono::nanoseconds period);

  /// The first deadline is now + one period; statistics restart. Real-time safe.
  void start() noexcept;
  /// Sleeps until the next deadline, skipping passed ones, and records the period and
  /// latency. Real-time safe.
  LoopTick wait() noexcept;
  /// Ends the tick begun by the last wait(): records its duration and overruns. Returns
  /// true if it overran. Real-time safe.
  bool finish_tick() noexcept;

  [[nodiscard]] std::int64_t period_ns() const noexcept { return period_ns_; }
  [[nodiscard]] std::uint64_t tick() const noexcept { return tick_; }
  [[nodiscard]] std::uint64_t missed_periods() const noexcept { return stats_.missed_periods; }
  [[nodiscard]] std::uint64_t overruns() const noexcept { return stats_.overruns; }
  [[nodiscard]] std::uint32_t consecutive_overruns() const noexcept { return consecutive_; }
  [[nodiscard]] std::int64_t next_deadline_ns() const noexcept { return next_deadline_; }
  [[nodiscard]] const LoopStats& stats() const noexcept { return stats_; }
  /// Summary of the window and a new window from the next tick. Real-time safe.
  LoopTimingSummary take_window() noexcept;

 private:
  Clock& clock_;
  std::int64_t period_ns_;
  std::int64_t next_deadline_ = 0;  // deadline the next wait() sleeps until
  std::int64_t last_wake_ = 0;
  std::int64_t current_deadline_ = 0;
  std::uint64_t tick_ = 0;  // tick of the last wait()
  bool started_ = false;
  bool first_wait_ = true;
  std::uint32_t consecutive_ = 0;
  LoopStats stats_;
};

}  // namespace legd::daemon
