#pragma once
// Shared by the canlog command-line tools: a stop flag set by SIGINT/SIGTERM and a
// monotonic clock in seconds. Not real-time code.

#include <atomic>
#include <csignal>
#include <ctime>

namespace legd::canlog::cli {

inline std::atomic<bool> g_stop{false};

extern "C" inline void on_stop_signal(int) { g_stop.store(true); }

/// Makes SIGINT and SIGTERM set g_stop.
inline void stop_on_signals() {
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
}

/// CLOCK_MONOTONIC in seconds.
inline double monotonic_s() {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

}  // namespace legd::canlog::cli
