#pragma once
// legd-scenario: one run of a scenario. Any controller plugin, loaded through
// legd::controller_loader, drives legd::sim::SimRobot at 400 Hz; the controller sees the
// simulator's truth or the daemon's estimator on the noisy sensors (`state`), the
// simulated robot may differ from the URDF (`model_error`) and stand on any ground
// (`ground`). docs/scenarios.md, "The loop".

#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "metrics.hpp"
#include "scenario.hpp"

namespace legd::scenario {

struct RunOptions {
  bool short_run = false;
  std::filesystem::path plugin;             ///< the plugin's shared object
  std::filesystem::path controller_config;  ///< overrides the scenario's when not empty
  std::FILE* log = stdout;                  ///< notes (clamps, model error, stop on fall)
};

struct RunResult {
  std::vector<Sample> samples;
  RunContext context;
  std::string plugin_version;
  std::vector<std::string> notes;  ///< also printed to the log as they happen
};

/// Runs the scenario. Throws std::runtime_error (or PluginError, ConfigError) when it
/// cannot start: the robot config, the plugin, a parameter it lacks, a refused activation.
RunResult run(const Scenario& scenario, const RunOptions& options);

/// The metrics of a run, in file order.
std::vector<NamedFigure> figures_of(const Scenario& scenario, const RunResult& run);

}  // namespace legd::scenario
