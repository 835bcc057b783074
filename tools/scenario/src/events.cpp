#include "events.hpp"

namespace legd::scenario {

void FootEvents::observe(double t, const std::uint8_t (&contact)[kNumFeet]) {
  for (std::size_t f = 0; f < kNumFeet; ++f) {
    const bool down = contact[f] != 0;
    if (have_last_ && down != (last_[f] != 0)) (down ? touch_down_ : lift_off_)[f].push_back(t);
    last_[f] = down ? 1 : 0;
  }
  have_last_ = true;
}

const std::vector<double>& FootEvents::events(int foot, FootEvent event) const {
  const auto f = static_cast<std::size_t>(foot);
  return event == FootEvent::kLiftOff ? lift_off_[f] : touch_down_[f];
}

std::optional<double> FootEvents::time_of(int foot, FootEvent event, int nth, double after) const {
  if (foot < 0 || foot >= kNumFeet || nth < 1) return std::nullopt;
  int seen = 0;
  for (double t : events(foot, event)) {
    if (t < after - 1e-9) continue;
    if (++seen == nth) return t;
  }
  return std::nullopt;
}

std::optional<double> fire_time(const Trigger& trigger, const FootEvents& events) {
  if (!trigger.by_foot()) return trigger.t;
  const auto t = events.time_of(trigger.foot, trigger.event, trigger.nth, trigger.after);
  if (!t) return std::nullopt;
  return *t + trigger.delay;
}

}  // namespace legd::scenario
