// MonotonicClock, PeriodicLoop, LoopStats (loop_clock.hpp).
#include "legd/daemon/loop_clock.hpp"

#include <cerrno>
#include <ctime>
#include <stdexcept>

namespace legd::daemon {

namespace {
constexpr std::int64_t kNsPerS = 1'000'000'000;
double us(std::int64_t ns) noexcept { return static_cast<double>(ns) * 1e-3; }
double us(double ns) noexcept { return ns * 1e-3; }
}  // namespace

std::int64_t MonotonicClock::now_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
}

void MonotonicClock::sleep_until(std::int64_t deadline_ns) noexcept {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(deadline_ns / kNsPerS);
  ts.tv_nsec = static_cast<long>(deadline_ns % kNsPerS);
  // Absolute: a retry after a signal sleeps until the same instant, never longer.
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

LoopTimingSummary LoopStats::summarize(std::int64_t period_ns) const noexcept {
  LoopTimingSummary s;
  s.first_tick = window_first_tick;
  s.window_ticks = static_cast<std::uint32_t>(wakeup_latency.count());
  s.period_target_us = static_cast<std::int32_t>(period_ns / 1000);
  s.period_mean_us = us(period.mean());
  s.period_min_us = us(period.min());
  s.period_max_us = us(period.max());
  s.period_p50_us = us(period.percentile(0.5));
  s.period_p99_us = us(period.percentile(0.99));
  s.period_p999_us = us(period.percentile(0.999));
  s.tick_duration_mean_us = us(tick_duration.mean());
  s.tick_duration_p50_us = us(tick_duration.percentile(0.5));
  s.tick_duration_p99_us = us(tick_duration.percentile(0.99));
  s.tick_duration_p999_us = us(tick_duration.percentile(0.999));
  s.tick_duration_max_us = us(tick_duration.max());
  s.wakeup_latency_mean_us = us(wakeup_latency.mean());
  s.wakeup_latency_p50_us = us(wakeup_latency.percentile(0.5));
  s.wakeup_latency_p90_us = us(wakeup_latency.percentile(0.9));
  s.wakeup_latency_p99_us = us(wakeup_latency.percentile(0.99));
  s.wakeup_latency_p999_us = us(wakeup_latency.percentile(0.999));
  s.wakeup_latency_max_us = us(wakeup_latency.max());
  s.overrun_count = overruns;
  s.missed_periods = missed_periods;
  return s;
}

void LoopStats::reset_window(std::uint64_t first_tick) noexcept {
  period.reset();
  wakeup_latency.reset();
  tick_duration.reset();
  window_first_tick = first_tick;
}

PeriodicLoop::PeriodicLoop(Clock& clock, std::chrono::nanoseconds period)
    : clock_(clock), period_ns_(period.count()) {
  if (period_ns_ <= 0) throw std::invalid_argument("PeriodicLoop: the period must be > 0");
}

void PeriodicLoop::start() noexcept {
  next_deadline_ = clock_.now_ns() + period_ns_;
  current_deadline_ = next_deadline_;
  last_wake_ = 0;
  tick_ = 0;
  consecutive_ = 0;
  started_ = true;
  first_wait_ = true;
  stats_.overruns = 0;
  stats_.missed_periods = 0;
  stats_.reset_window(0);
}

LoopTick PeriodicLoop::wait() noexcept {
  if (!started_) start();
  const std::int64_t target = next_deadline_;
  clock_.sleep_until(target);
  const std::int64_t woke = clock_.now_ns();
  // Deadlines that passed while we were late are skipped: run for the latest one.
  std::uint64_t skipped = 0;
  if (woke - target >= period_ns_) {
    skipped = static_cast<std::uint64_t>((woke - target) / period_ns_);
  }
  const std::int64_t deadline = target + static_cast<std::int64_t>(skipped) * period_ns_;
  LoopTick t;
  t.tick = first_wait_ ? skipped : tick_ + 1 + skipped;
  t.deadline_ns = deadline;
  t.wake_ns = woke;
  t.latency_ns = woke - deadline;
  t.skipped = skipped;

  if (!first_wait_) stats_.period.record(woke - last_wake_);
  stats_.wakeup_latency.record(t.latency_ns);
  stats_.missed_periods += skipped;
  first_wait_ = false;
  tick_ = t.tick;
  last_wake_ = woke;
  current_deadline_ = deadline;
  next_deadline_ = deadline + period_ns_;
  return t;
}

bool PeriodicLoop::finish_tick() noexcept {
  const std::int64_t end = clock_.now_ns();
  stats_.tick_duration.record(end - last_wake_);
  const bool overrun = end > next_deadline_;
  if (overrun) {
    ++stats_.overruns;
    ++consecutive_;
  } else {
    consecutive_ = 0;
  }
  return overrun;
}

LoopTimingSummary PeriodicLoop::take_window() noexcept {
  const LoopTimingSummary s = stats_.summarize(period_ns_);
  stats_.reset_window(tick_ + 1);
  return s;
}

}  // namespace legd::daemon
