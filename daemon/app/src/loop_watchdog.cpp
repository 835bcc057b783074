// LoopWatchdog (loop_watchdog.hpp).
#include "legd/daemon/app/loop_watchdog.hpp"

#include <systemd/sd-daemon.h>

namespace legd::daemon {

bool LoopWatchdog::start(std::chrono::microseconds interval) {
  if (thread_.joinable()) return true;
  if (interval.count() <= 0) {
    std::uint64_t usec = 0;
    if (sd_watchdog_enabled(0, &usec) <= 0 || usec == 0) return false;
    interval = std::chrono::microseconds(static_cast<std::int64_t>(usec / 4));
  }
  interval_ = interval;
  stop_ = false;
  thread_ = std::thread([this] { loop(); });
  return true;
}

void LoopWatchdog::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void LoopWatchdog::loop() {
  std::uint64_t last = progress_.load(std::memory_order_relaxed);
  auto next = std::chrono::steady_clock::now();
  while (!stop_.load(std::memory_order_relaxed)) {
    next += interval_;
    std::this_thread::sleep_until(next);
    const std::uint64_t now = progress_.load(std::memory_order_relaxed);
    if (now != last) {  // the loop finished a tick since the last look
      sd_notify(0, "WATCHDOG=1");
      pets_.fetch_add(1, std::memory_order_relaxed);
    }
    last = now;
  }
}

}  // namespace legd::daemon
