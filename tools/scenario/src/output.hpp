#pragma once
// legd-scenario: the per-tick CSV of a run, its gnuplot PNG, and the PNG of a sweep that
// overlays its cases (one panel per signal, one line per case: the shape of the paper's
// Fig. 9). Without gnuplot the PNGs are skipped with a note (not a failure).

#include <cstdio>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "metrics.hpp"

namespace legd::scenario {

/// One column per field of Sample (docs/scenarios.md, "CSV columns").
void write_csv(const std::filesystem::path& file, std::span<const Sample> samples);

/// The 1-based CSV column of a name, or 0.
int csv_column(std::string_view name);
bool is_csv_column(std::string_view name);

/// The run's PNG: torso errors, forces, velocities, QP cost, planned contacts.
void plot_run(const std::filesystem::path& csv, const std::filesystem::path& png, const std::string& title,
              std::FILE* log);

struct PlotSeries {
  std::string label;
  std::filesystem::path csv;
};

/// One panel per signal (CSV column names, e.g. e_z, qp_cost), one line per series.
void plot_overlay(std::span<const PlotSeries> series, std::span<const std::string> signals,
                  const std::filesystem::path& png, const std::string& title, std::FILE* log);

}  // namespace legd::scenario
