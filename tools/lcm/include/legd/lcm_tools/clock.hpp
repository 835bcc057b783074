#pragma once
// CLOCK_MONOTONIC, the clock every legd_msgs utime is on (lcmtypes/README.md). Real-time
// safe (one vDSO call), though the tools that use it are not real-time code.

#include <time.h>

#include <cstdint>

namespace legd::lcm_tools {

/// CLOCK_MONOTONIC in microseconds: the utime of a request a tool sends.
inline std::int64_t monotonic_us() {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  return static_cast<std::int64_t>(now.tv_sec) * 1'000'000 + now.tv_nsec / 1'000;
}

/// CLOCK_MONOTONIC in seconds, for deadlines.
inline double monotonic_s() {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

}  // namespace legd::lcm_tools
