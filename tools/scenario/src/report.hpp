#pragma once
// legd-scenario: the outcome of one run (figures, verdict, diagnosis), printed as FIGURE /
// FAIL / PASS lines, and carried from a sweep's worker process to its parent as text.

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "host.hpp"
#include "metrics.hpp"

namespace legd::scenario {

struct Outcome {
  bool pass = false;
  bool error = false;  ///< the run could not start or stopped on an exception
  std::string error_text;
  double stopped_at = 0.0;  ///< [s] the end of the run
  std::vector<NamedFigure> figures;
  Verdict verdict;
  std::string diagnosis;
};

/// Figures, criteria and diagnosis of a run.
Outcome evaluate(const Scenario& scenario, const RunResult& run);

/// The single-run report: `FAIL <criterion>` lines, notes, `why: ...`, then one
/// `FIGURE <scenario>.<metric> <value> <unit>` per computed metric, then PASS/FAIL <tag>.
void print_outcome(std::FILE* out, const Scenario& scenario, const Outcome& outcome, const std::string& tag);

/// Text form of an Outcome (one tab-separated record per line) and back.
void write_outcome(const std::filesystem::path& file, const Outcome& outcome);
Outcome read_outcome(const std::filesystem::path& file);

}  // namespace legd::scenario
