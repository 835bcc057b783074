#pragma once
// legd-scenario: a scenario file (tools/scenario/scenarios/*.yaml, docs/scenarios.md) as
// plain structs, and its strict loader (legd::config's reader: an unknown or misspelt key
// anywhere is an error with file:line:column and key path).

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "legd/config/yaml_reader.hpp"
#include "legd/sim/model.hpp"
#include "legd/sim/model_error.hpp"

namespace legd::scenario {

inline constexpr int kNumFeet = 4;
/// Foot names in legd's order (LF, RF, LH, RH), as written in scenario files.
inline constexpr const char* kFootNames[kNumFeet] = {"LF", "RF", "LH", "RH"};

enum class FootEvent { kLiftOff, kTouchDown };

/// When an event fires: at time `t`, or `delay` seconds after the `nth` (1-based)
/// lift-off or touch-down of `foot` at or after time `after`, in the contacts the plugin
/// reports as planned (legd_controller_status.contact[]: 1 -> 0 is a lift-off, 0 -> 1 a
/// touch-down; the event's time is that of the tick whose update first reported it).
struct Trigger {
  double t = 0.0;  ///< [s] a time trigger (when foot < 0)
  int foot = -1;   ///< 0..3 (LF, RF, LH, RH) for a gait-phase trigger
  FootEvent event = FootEvent::kLiftOff;
  int nth = 1;
  double after = 0.0;  ///< [s] count events from this time on
  double delay = 0.0;  ///< [s] after the foot event
  bool by_foot() const { return foot >= 0; }
  std::string describe() const;  ///< "t 3 s" or "LH lift-off #2 + 0.1 s"
};

/// A commanded mode; the most recently fired command applies (file order among those
/// firing on the same tick).
struct CommandEvent {
  Trigger at;
  bool walk = false;
  double vx = 0.0, vy = 0.0, yaw_rate = 0.0;  ///< [m/s, m/s, rad/s], heading frame
};

/// A base wrench applied for `duration` seconds (a new push replaces one in progress).
struct PushEvent {
  Trigger at;
  double duration = 0.0;
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   ///< [N] world
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();  ///< [Nm] world
};

/// A payload rigidly added to the torso (unknown to the controller).
struct PayloadEvent {
  Trigger at;
  double mass = 0.0;                              ///< [kg]
  Eigen::Vector3d p_B = Eigen::Vector3d::Zero();  ///< [m] base frame
};

/// A plugin parameter set when the trigger fires (the `compensation` section is
/// compensation.enabled events).
struct ParamEvent {
  Trigger at;
  std::string name;
  double value = 0.0;
  std::string where;  ///< key path in the file, for messages
  /// Compensation switched off: a plugin without the parameter has nothing to switch
  /// off, so the event is skipped (and noted) instead of refused.
  bool skip_if_absent = false;
};

/// A figure computed over [from, to] (to = end of the run when infinite).
struct Metric {
  std::string name;   ///< printed as FIGURE <scenario>.<name>
  std::string kind;   ///< docs/scenarios.md, "Metric kinds"
  std::string of;     ///< the signal of a statistic kind (mean, max, ...)
  std::string along;  ///< distance: x, y or command
  int foot = -1;      ///< slip: one foot (0..3), or all (-1)
  double from = 0.0;
  double to = std::numeric_limits<double>::infinity();
};

/// A pass criterion on a metric: value <= max, value >= min, and/or
/// |value - target| <= rel_tol |target|, target a number or another metric's value.
struct Criterion {
  std::string metric;
  std::optional<double> min, max, target, rel_tol;
  std::string target_metric;
  bool full_only = false;  ///< not judged in a --short run (e.g. a distance to cover)
};

enum class StateSource {
  kTruth,      ///< the simulator's true base and joint states
  kEstimated,  ///< legd::estimator (the daemon's wiring) on the noisy encoders and IMU
};

struct Scenario {
  std::string name;
  std::string file;             ///< the file it was read from
  double duration = 0.0;        ///< [s] full run
  double short_duration = 0.0;  ///< [s] --short run (CI)
  std::uint64_t seed = 1;       ///< the simulator's noise
  std::string initial_state = "standing";
  std::filesystem::path robot_config;                             ///< legd.yaml (robot, joints, limits, estimator)
  std::filesystem::path controller_config;                        ///< the plugin's YAML (empty: none)
  std::vector<std::pair<std::string, double>> controller_params;  ///< set before activation
  StateSource state = StateSource::kTruth;
  sim::ModelError model_error;              ///< none by default
  sim::GroundParams ground;                 ///< flat, mu 1.0 by default
  std::map<std::string, double> estimator;  ///< overrides of robot_config's estimator section
  bool stop_on_fall = false;                ///< end the run at the first fallen tick
  std::vector<CommandEvent> commands;
  std::vector<PushEvent> pushes;
  std::vector<PayloadEvent> payloads;
  std::vector<ParamEvent> params;
  std::vector<Metric> metrics;
  std::vector<Criterion> criteria;
};

/// Reads a scenario from a parsed document (`sweep`, if present, is left to the sweep
/// reader when `allow_sweep`, else an unknown key). Relative paths are resolved against
/// `source_root`. Throws legd::config::ConfigError (file:line:column: key: reason).
Scenario parse_scenario(const config::Value& root, const std::filesystem::path& source_root, bool allow_sweep = false);

/// parse_yaml_file + parse_scenario.
Scenario load_scenario(const std::filesystem::path& file, const std::filesystem::path& source_root,
                       bool allow_sweep = false);

/// Index of a foot name (LF, RF, LH, RH), or -1.
int foot_index(std::string_view name);

}  // namespace legd::scenario
