#pragma once
// Shared helpers of the daemon/core tests.

#include <array>
#include <cstdint>

#include "legd/daemon/loop_clock.hpp"
#include "legd/daemon/safety.hpp"

namespace legd::daemon::test {

inline constexpr std::uint32_t kJoints = 12;

// The simulator's lying and nominal stand postures (tools/sim), joint order.
inline constexpr std::array<double, kJoints> kLying = {0.0, 1.6,  -2.8, 0.0, 1.6,  -2.8,
                                                       0.0, -1.6, 2.8,  0.0, -1.6, 2.8};
inline constexpr std::array<double, kJoints> kStand = {0.0, 0.4,  -0.8, 0.0, 0.4,  -0.8,
                                                       0.0, -0.4, 0.8,  0.0, -0.4, 0.8};

inline SafetyConfig safety_config(std::uint64_t stand_ticks = 10, std::uint64_t sit_ticks = 8) {
  SafetyConfig c;
  c.joint_count = kJoints;
  c.period = 0.0025;
  for (std::uint32_t i = 0; i < kJoints; ++i) {
    c.stand_posture[i] = kStand[i];
    c.stand_kp[i] = 80.0 + i;  // distinct per joint, so a mix-up shows
    c.stand_kd[i] = 2.0 + 0.1 * i;
    c.damping_kd[i] = 1.0 + 0.01 * i;
  }
  c.stand_up_ticks = stand_ticks;
  c.sit_down_ticks = sit_ticks;
  return c;
}

/// A clock the test moves by hand. sleep_until jumps to the deadline (if it is ahead)
/// plus `wake_latency_ns`, as a scheduler that wakes late would.
class FakeClock final : public Clock {
 public:
  std::int64_t now_ns() noexcept override { return now; }
  void sleep_until(std::int64_t deadline_ns) noexcept override {
    ++sleeps;
    if (deadline_ns > now) now = deadline_ns + wake_latency_ns;
  }
  void advance(std::int64_t ns) noexcept { now += ns; }

  std::int64_t now = 1'000'000'000;  // 1 s: any origin works
  std::int64_t wake_latency_ns = 0;
  int sleeps = 0;
};

}  // namespace legd::daemon::test
