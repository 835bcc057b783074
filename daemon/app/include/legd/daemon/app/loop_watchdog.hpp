#pragma once
// LoopWatchdog: systemd's watchdog (WATCHDOG=1) means "the real-time loop is alive".
// Its own thread pets only when the loop's progress counter (the real-time thread adds
// one per finished tick) has moved since the last pet. Nothing else runs on that thread
// and it takes no lock the other threads hold: a stalled telemetry thread (stderr not
// read, an LCM flood) does not stop it; a hung loop does, and systemd (WatchdogSec=)
// then stops the daemon, whose drives' own watchdogs take over.
//
// The pet interval: a quarter of WATCHDOG_USEC when systemd asks for a watchdog
// (sd_watchdog_enabled), and nothing is sent otherwise.
//
// Not real-time safe (a thread, sd_notify); the counter it reads is (one relaxed atomic).
#include <atomic>
#include <chrono>
#include <cstdint>
#include <thread>

namespace legd::daemon {

class LoopWatchdog {
 public:
  /// `progress`: the loop's tick counter, must outlive the watchdog.
  explicit LoopWatchdog(const std::atomic<std::uint64_t>& progress) noexcept : progress_(progress) {}
  ~LoopWatchdog() { stop(); }
  LoopWatchdog(const LoopWatchdog&) = delete;
  LoopWatchdog& operator=(const LoopWatchdog&) = delete;

  /// Starts the thread if systemd asked for a watchdog (or `interval` is given: tests).
  /// Returns whether it runs.
  bool start(std::chrono::microseconds interval = std::chrono::microseconds{0});
  void stop();
  /// WATCHDOG=1 sent so far.
  [[nodiscard]] std::uint64_t pets() const noexcept { return pets_.load(); }
  [[nodiscard]] std::chrono::microseconds interval() const noexcept { return interval_; }

 private:
  void loop();
  const std::atomic<std::uint64_t>& progress_;
  std::chrono::microseconds interval_{0};
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> pets_{0};
  std::thread thread_;
};

}  // namespace legd::daemon
