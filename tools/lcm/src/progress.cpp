// legd-spy --progress (progress.hpp).

#include "legd/lcm_tools/progress.hpp"

#include <cmath>
#include <cstdio>

#include "legd/lcm_tools/names.hpp"

namespace legd::lcm_tools {

void ProgressMeter::on_state(const legd_msgs::robot_state_t& state) {
  const bool control = state.daemon_mode == 3;  // mode_command_t::MODE_CONTROL
  if (control && state.base_valid && !control_start_xy_) {
    control_start_xy_ = std::pair{state.base_position[0], state.base_position[1]};
  }
  latest_ = state;
}

void ProgressMeter::on_timing(const legd_msgs::loop_timing_t& timing) {
  if (timing.period_target_us > 0) period_s_ = 1e-6 * static_cast<double>(timing.period_target_us);
}

std::optional<std::string> ProgressMeter::line(double wall_s) {
  if (!latest_) return std::nullopt;
  const legd_msgs::robot_state_t& s = *latest_;
  char position[96] = "x -";
  if (s.base_valid) {
    double moved = 0.0;
    if (control_start_xy_) {
      moved = std::hypot(s.base_position[0] - control_start_xy_->first, s.base_position[1] - control_start_xy_->second);
    }
    std::snprintf(position, sizeof position, "x %.3f m, moved %.3f m", s.base_position[0], moved);
  }
  char rate[48] = "";
  if (last_line_ && wall_s > last_line_->first) {
    std::snprintf(rate, sizeof rate, ", %.0f ticks/s",
                  static_cast<double>(s.tick - last_line_->second) / (wall_s - last_line_->first));
  }
  last_line_ = std::pair{wall_s, s.tick};
  char out[256];
  std::snprintf(out, sizeof out, "progress: robot %.2f s, %s, %s%s", static_cast<double>(s.tick) * period_s_,
                mode_name(s.daemon_mode).c_str(), position, rate);
  return std::string(out);
}

}  // namespace legd::lcm_tools
