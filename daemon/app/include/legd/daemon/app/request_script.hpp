#pragma once
// A scripted run: operator requests by tick, read from a file (legd --requests FILE),
// so that a run is reproducible without LCM (replay tests, demos, benchmarks).
//
//   # comment
//   40 damping
//   60 stand_up
//   1600-5600 control 0.1 0 0     # MODE_CONTROL with vx vy yaw_rate, renewed every 20 ticks
//   6000 sit_down
//
// Modes: idle, damping, stand_up, control, sit_down, estop, clear_estop. A tick range
// repeats the request every `repeat_every` ticks (20: 20 Hz at 400 Hz, as a teleop).
// Not real-time safe (reads a file, allocates): load at start-up; the daemon then takes
// the requests of each tick with requests_at() (real-time safe).
#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

#include "legd/daemon/intake.hpp"

namespace legd::daemon {

class RequestScript {
 public:
  /// Throws std::runtime_error "<file>:<line>: <reason>" for a bad line.
  static RequestScript load(const std::filesystem::path& file, std::uint64_t repeat_every = 20);
  /// The requests of `tick`, in file order (ticks must be visited in increasing order).
  std::span<const IntakeRequest> requests_at(std::uint64_t tick) noexcept;
  [[nodiscard]] std::size_t size() const noexcept { return requests_.size(); }

 private:
  std::vector<std::uint64_t> ticks_;
  std::vector<IntakeRequest> requests_;
  std::size_t next_ = 0;
};

}  // namespace legd::daemon
