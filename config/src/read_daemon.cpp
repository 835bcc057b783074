// The `daemon` and `estimator` sections of legd.yaml.
#include "sections.hpp"

#include <array>
#include <cmath>
#include <string>
#include <string_view>
#include <utility>

namespace legd::config::detail {
namespace {

// Drive status bit names, bit k = 1 << k. The same order as
// legd::drivers::protocol::drive_status (the daemon static_asserts the match).
constexpr std::array<std::string_view, 8> kDriveStatusBits = {
    "over_temperature", "over_current",     "supply_voltage", "encoder_fault",
    "watchdog_tripped", "command_rejected", "position_limit", "saturated"};

// Estimator keys and their accepted ranges (units in config/README.md).
struct EstimatorKey {
  std::string_view name;
  double lo;
  double hi;
};
constexpr std::array<EstimatorKey, 12> kEstimatorKeys = {{
    {"accel_noise_density", 1e-6, 100.0},
    {"base_position_random_walk", 0.0, 10.0},
    {"foot_stance_random_walk", 1e-6, 10.0},
    {"foot_swing_random_walk", 1e-3, 1000.0},
    {"kinematic_position_std", 1e-6, 1.0},
    {"kinematic_velocity_std", 1e-6, 10.0},
    {"foot_height_std", 1e-6, 10.0},
    {"foot_height_in_stance", -1.0, 1.0},
    {"stance_threshold", 0.0, 1.0},
    {"stance_noise_exponent", 0.0, 10.0},
    {"max_velocity_std", 1e-3, 100.0},
    {"initial_velocity_std", 1e-6, 100.0},
}};

}  // namespace

void read_daemon(const Value& v, const Config& cfg, DaemonConfig& d) {
  v.read_map([&](MapReader& m) {
    const Value posture = m.required("stand_posture");
    if (posture.list_size() != cfg.num_joints()) {
      posture.fail("expected " + std::to_string(cfg.num_joints()) +
                   " joint positions (one per joint of robot.joint_order), got " +
                   std::to_string(posture.list_size()));
    }
    std::size_t i = 0;
    posture.read_list([&](const Value& item) {
      const JointLimits& lim = cfg.drives.limits[i];
      d.stand_posture.push_back(item.as_double(lim.position_lower, lim.position_upper));
      ++i;
    });
    d.stand_up_duration = m.required("stand_up_duration").as_double(0.01, 60.0);
    d.sit_down_duration = m.required("sit_down_duration").as_double(0.01, 60.0);
    d.max_reply_age_ticks = static_cast<int>(m.required("max_reply_age_ticks").as_int(1, 1000));
    d.fault_status_bits = 0;
    m.required("fault_status_bits").read_list([&](const Value& item) {
      const std::string name = item.as_string();
      for (std::size_t b = 0; b < kDriveStatusBits.size(); ++b) {
        if (kDriveStatusBits[b] == name) {
          d.fault_status_bits = static_cast<std::uint16_t>(d.fault_status_bits | (1U << b));
          return;
        }
      }
      std::string known;
      for (std::string_view k : kDriveStatusBits) known += (known.empty() ? "" : ", ") + std::string(k);
      item.fail("'" + name + "' is not a drive status bit (known: " + known + ")");
    });
    const double period_s = 1.0 / cfg.loop.rate_hz;
    const Value timeout = m.required("command_timeout");
    d.command_timeout = timeout.as_double(0.0, 10.0);
    if (d.command_timeout < period_s) {
      timeout.fail("must be at least one tick period (" + std::to_string(period_s) + " s)");
    }
    m.required("requests").read_map([&](MapReader& r) {
      d.requests.max_age = std::chrono::microseconds(r.required("max_age_ms").as_int(1, 60'000) * 1000);
      d.requests.max_future =
          std::chrono::microseconds(r.required("max_future_ms").as_int(0, 1000) * 1000);
      d.requests.max_vx = r.required("max_vx").as_double(0.0, 10.0);
      d.requests.max_vy = r.required("max_vy").as_double(0.0, 10.0);
      d.requests.max_yaw_rate = r.required("max_yaw_rate").as_double(0.0, 20.0);
    });
  });
}

void read_estimator(const Value& v, EstimatorConfig& e) {
  v.read_map([&](MapReader& m) {
    for (const EstimatorKey& k : kEstimatorKeys) {
      if (auto x = m.optional(k.name)) e.values[std::string(k.name)] = x->as_double(k.lo, k.hi);
    }
    if (auto x = m.optional("use_foot_height")) e.values["use_foot_height"] = x->as_bool() ? 1.0 : 0.0;
  });
}

}  // namespace legd::config::detail
