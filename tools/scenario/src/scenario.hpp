#pragma once
// legd-scenario: a scenario file (tools/scenario/scenarios/*.yaml, docs/scenarios.md) as
// plain structs, and its loader.

#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace legd::scenario {

/// A commanded mode from time t on (the last entry with t <= now applies).
struct CommandEvent {
  double t = 0.0;
  bool walk = false;
  double vx = 0.0, vy = 0.0, yaw_rate = 0.0;  ///< [m/s, m/s, rad/s]
};

/// A base wrench applied from t for `duration` seconds.
struct PushEvent {
  double t = 0.0;
  double duration = 0.0;
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   ///< [N] world
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();  ///< [Nm] world
};

/// A payload rigidly added to the torso from t on (unknown to the controller).
struct PayloadEvent {
  double t = 0.0;
  double mass = 0.0;                              ///< [kg]
  Eigen::Vector3d p_B = Eigen::Vector3d::Zero();  ///< [m] base frame
};

/// The controller's compensation.enabled parameter set at t.
struct CompensationEvent {
  double t = 0.0;
  bool enabled = false;
};

/// A figure computed over [from, to] (to = end of the run when absent).
struct Metric {
  std::string name;  ///< printed as FIGURE <scenario>.<name>
  std::string kind;  ///< see docs/scenarios.md
  double from = 0.0;
  double to = std::numeric_limits<double>::infinity();
};

/// A pass criterion on a metric: value <= max, value >= min, and/or
/// |value - target| <= rel_tol * |target|.
struct Criterion {
  std::string metric;
  std::optional<double> min, max, target, rel_tol;
};

struct Scenario {
  std::string name;
  double duration = 0.0;        ///< [s] full run
  double short_duration = 0.0;  ///< [s] --short run (CI)
  std::uint64_t seed = 1;
  std::string initial_state = "standing";
  std::filesystem::path robot_config;       ///< legd.yaml (robot, joints, limits)
  std::filesystem::path controller_config;  ///< the plugin's YAML
  std::vector<CommandEvent> commands;
  std::vector<PushEvent> pushes;
  std::vector<PayloadEvent> payloads;
  std::vector<CompensationEvent> compensation;
  std::vector<Metric> metrics;
  std::vector<Criterion> criteria;
};

/// Reads and checks a scenario file. Relative paths in it are resolved against
/// `source_root`. Throws std::runtime_error naming the file and the problem.
Scenario load_scenario(const std::filesystem::path& file, const std::filesystem::path& source_root);

}  // namespace legd::scenario
