#pragma once
// CommandHold: the operator's velocity command as the controller sees it. Velocity
// commands arrive with MODE_CONTROL requests, repeated (e.g. at 20 Hz); one that is not
// renewed within a timeout falls back to zero velocity (stand still), so a crashed or
// disconnected teleop cannot leave the robot walking.
//
// Real-time safe: every member (the RT thread sets it when it pops a mode request and
// reads it when it fills legd_robot_state.command).

#include <cstdint>

namespace legd::daemon {

struct VelocityCommand {
  double vx = 0.0;        ///< [m/s] heading frame, forward
  double vy = 0.0;        ///< [m/s] heading frame, left
  double yaw_rate = 0.0;  ///< [rad/s] about world z
};

class CommandHold {
 public:
  /// `timeout_ticks` >= 1: a command set at tick t is used up to tick t + timeout_ticks.
  explicit CommandHold(std::uint64_t timeout_ticks) noexcept
      : timeout_(timeout_ticks == 0 ? 1 : timeout_ticks) {}

  void set(const VelocityCommand& c, std::uint64_t tick) noexcept {
    command_ = c;
    set_tick_ = tick;
    has_ = true;
  }
  void clear() noexcept { has_ = false; }
  /// Changes the timeout (>= 1 tick) for the command in force and later ones.
  void set_timeout(std::uint64_t timeout_ticks) noexcept { timeout_ = timeout_ticks == 0 ? 1 : timeout_ticks; }
  [[nodiscard]] std::uint64_t timeout() const noexcept { return timeout_; }

  /// The command if it is fresh at `tick`, else zero velocity.
  [[nodiscard]] VelocityCommand get(std::uint64_t tick) const noexcept {
    return fresh(tick) ? command_ : VelocityCommand{};
  }
  [[nodiscard]] bool fresh(std::uint64_t tick) const noexcept {
    return has_ && tick >= set_tick_ && tick - set_tick_ <= timeout_;
  }

 private:
  std::uint64_t timeout_;
  std::uint64_t set_tick_ = 0;
  VelocityCommand command_{};
  bool has_ = false;
};

}  // namespace legd::daemon
