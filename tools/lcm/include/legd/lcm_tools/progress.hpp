#pragma once
// A running mission in one line (legd-spy --progress): robot time, the daemon's mode, the
// base's position and how far it moved since CONTROL began, ticks per second.
//
//   progress: robot 12.30 s, CONTROL, x 0.532 m, moved 0.421 m, 97 ticks/s
//
// Robot time is tick x period (the period from loop_timing_t once one came, else 400 Hz):
// the daemon's own clock, which a lock-step run drives slower than the wall clock; ticks
// per second are measured against the wall clock between two lines. Not real-time code.

#include <legd_msgs/loop_timing_t.hpp>
#include <legd_msgs/robot_state_t.hpp>

#include <cstdint>
#include <optional>
#include <string>

namespace legd::lcm_tools {

class ProgressMeter {
 public:
  void on_state(const legd_msgs::robot_state_t& state);
  void on_timing(const legd_msgs::loop_timing_t& timing);

  /// The line for now (`wall_s`: a monotonic clock), nullopt before the first
  /// robot_state_t. Starts the next ticks-per-second interval.
  std::optional<std::string> line(double wall_s);

 private:
  std::optional<legd_msgs::robot_state_t> latest_;
  double period_s_ = 1.0 / 400.0;
  std::optional<std::pair<double, double>> control_start_xy_;
  std::optional<std::pair<double, std::int64_t>> last_line_;  // wall time, tick
};

}  // namespace legd::lcm_tools
