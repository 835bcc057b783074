#pragma once
// legd-scenario: gait-phase events. FootEvents watches the contacts a plugin reports as
// planned (legd_controller_status.contact[]) tick by tick and remembers when each foot
// lifted off (1 -> 0) and touched down (0 -> 1); fire_time resolves a Trigger against it.
// Generic: any plugin that fills status.contact[] can be pushed "at LH lift-off + 0.1 s".

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "scenario.hpp"

namespace legd::scenario {

class FootEvents {
 public:
  /// The planned contacts reported by the update at time t [s] (call once per tick, in
  /// time order). The first call only sets the reference state.
  void observe(double t, const std::uint8_t (&contact)[kNumFeet]);

  /// [s] The time of the nth (1-based) event of a foot at or after `after`, if seen.
  std::optional<double> time_of(int foot, FootEvent event, int nth, double after) const;

  /// Every event of a foot so far [s].
  const std::vector<double>& events(int foot, FootEvent event) const;

 private:
  std::array<std::vector<double>, kNumFeet> lift_off_, touch_down_;
  std::array<std::uint8_t, kNumFeet> last_{};
  bool have_last_ = false;
};

/// [s] When the trigger fires (t, or the foot event + delay), if known yet.
std::optional<double> fire_time(const Trigger& trigger, const FootEvents& events);

}  // namespace legd::scenario
