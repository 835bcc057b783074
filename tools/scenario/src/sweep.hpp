#pragma once
// legd-scenario: sweeps. A scenario file with a `sweep` section is a grid: each axis sets
// one or more keys of the file (key paths such as `commands[1].vx`) to each of its
// values, and the cases are every combination (the first axis varies slowest). Each case
// is the file with those values put in and read by the same strict loader, so a case is
// exactly a scenario file. Cases run in worker processes (`--jobs N`); the sweep prints
// `FIGURE <name>.pass_rate <x> %` and every failing case with its failing criteria, and
// writes the per-case figures to a summary CSV. docs/scenarios.md, "Sweeps".

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "host.hpp"
#include "scenario.hpp"

namespace legd::scenario {

struct Axis {
  std::string name;
  std::vector<std::string> paths;  ///< keys set together
  std::vector<YAML::Node> values;  ///< per point: the value (one path) or a list (several)
  std::vector<std::string> labels;
  int line = 0, column = 0;  ///< of its `set`, for messages
};

struct SweepSpec {
  std::vector<Axis> grid;
  double min_pass_rate = 100.0;     ///< [%] the sweep passes at this rate or above
  std::string case_csv = "none";    ///< none | failing | all: which cases write a CSV
  std::vector<std::string> figure;  ///< CSV columns overlaid across cases in one PNG
};

struct Case {
  int index = 0;                    ///< 1-based
  std::string label;                ///< "vx=0.1 vy=0 yaw=0.3"
  std::vector<std::string> values;  ///< per axis, its label
  Scenario scenario;
};

/// The most cases a sweep may have: every case is read (and held) before the first runs,
/// and a grid of ranges with count 100000 each would otherwise never finish reading.
inline constexpr std::size_t kMaxSweepCases = 10000;

struct Sweep {
  std::string name;  ///< the scenario name
  SweepSpec spec;
  std::vector<Case> cases;
};

/// The sweep of a file, or nullopt when it has no `sweep` section. `short_run` takes the
/// axes' short_values / short_range where given. Throws legd::config::ConfigError.
std::optional<Sweep> load_sweep(const std::filesystem::path& file, const std::filesystem::path& source_root,
                                bool short_run);

struct SweepOptions {
  RunOptions run;
  int jobs = 1;
  std::filesystem::path out = ".";
};

/// Runs every case and reports. Returns the exit status: 0 if the pass rate reaches
/// min_pass_rate, 1 if not, 2 if a case could not run (plugin, parameters).
int run_sweep(const Sweep& sweep, const SweepOptions& options);

}  // namespace legd::scenario
