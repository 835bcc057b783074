#pragma once
// The telemetry thread's conversions: records from the real-time tick into the LCM
// messages of lcmtypes/ (field meanings and units there). Pure functions; not real-time
// safe (the messages hold std::vector and std::string).
#include <cstdint>
#include <string>
#include <vector>
#include <legd_msgs/can_health_t.hpp>
#include <legd_msgs/controller_status_t.hpp>
#include <legd_msgs/event_t.hpp>
#include <legd_msgs/joint_command_t.hpp>
#include <legd_msgs/loop_timing_t.hpp>
#include <legd_msgs/robot_state_t.hpp>

#include "legd/daemon/app/records.hpp"

namespace legd::daemon {

/// robot_state_t of one tick. `period_us`: the tick period, for the reply ages.
legd_msgs::robot_state_t to_robot_state(const TelemetryRecord& r, double period_us,
                                        std::uint32_t stale_after_ticks);
/// joint_command_t: what went to the drives this tick.
legd_msgs::joint_command_t to_joint_command(const TelemetryRecord& r);
/// controller_status_t from the plugin's status of this tick (only when it ran).
legd_msgs::controller_status_t to_controller_status(const TelemetryRecord& r);
legd_msgs::loop_timing_t to_loop_timing(const LoopTimingSummary& s, std::int64_t utime_us);
/// can_health_t of one tick: `names` the buses' names (config order).
legd_msgs::can_health_t to_can_health(const TelemetryRecord& r, const std::vector<std::string>& names);
/// event_t of a safety event: `utime_us` when it happened, `sequence` the published count.
legd_msgs::event_t to_event(const EventRecord& e, std::int64_t utime_us, std::int64_t sequence);

}  // namespace legd::daemon
