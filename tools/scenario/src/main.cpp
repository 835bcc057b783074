// legd-scenario [--short] [--output-dir DIR] [--plugin FILE] [--plugin-config FILE]
//               [--jobs N] [--case N] SCENARIO
// (docs/cli.md.) Runs one scenario, or a sweep (a file with a `sweep` section), on
// legd::sim::SimRobot with any controller plugin (docs/scenarios.md). Exit status: 0 pass,
// 1 a criterion (or the sweep's pass rate) failed or the scenario, configuration or plugin
// did not load, 2 usage error.

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "host.hpp"
#include "legd/common/cli.hpp"
#include "legd/common/paths.hpp"
#include "output.hpp"
#include "report.hpp"
#include "scenario.hpp"
#include "sweep.hpp"

#ifndef LEGD_SCENARIO_DEFAULT_PLUGIN
#define LEGD_SCENARIO_DEFAULT_PLUGIN ""
#endif

namespace {

namespace fs = std::filesystem;
namespace scn = legd::scenario;

// One run with its CSV, PNG and report.
int run_single(const scn::Scenario& sc, const scn::RunOptions& opt, const fs::path& out, const std::string& tag) {
  fs::create_directories(out);
  const scn::RunResult r = scn::run(sc, opt);
  const auto csv = fs::absolute(out / (tag + ".csv"));
  scn::write_csv(csv, r.samples);
  std::printf("csv: %s\n", csv.c_str());
  scn::plot_run(csv, fs::absolute(out / (tag + ".png")), tag, stdout);
  const scn::Outcome o = scn::evaluate(sc, r);
  scn::print_outcome(stdout, sc, o, tag);
  return o.pass ? 0 : 1;
}

int run(int argc, char** argv) {
  // Installed, the default plugin is the installed impedance_qp; in a build tree, this build's.
  std::string file, out_text = ".", plugin_config;
  std::string plugin = legd::paths::installed_prefix() ? "libimpedance_qp.so" : LEGD_SCENARIO_DEFAULT_PLUGIN;
  scn::SweepOptions opt;
  std::uint64_t jobs = 1, only_case = 0;
  CLI::App app;
  legd::cli::setup(app, "legd-scenario",
                   "Runs a scenario file, or a sweep of cases (a file with a sweep section), with a controller "
                   "plugin loaded as the daemon loads it, on the simulated robot at 400 Hz (docs/scenarios.md). "
                   "Writes DIR/<scenario>.csv and, with gnuplot, DIR/<scenario>.png (a sweep: a summary CSV and "
                   "an overlay PNG); prints FIGURE lines and PASS or FAIL.",
                   "  0  every criterion passed (a sweep: its pass rate reached min_pass_rate)\n"
                   "  1  a criterion failed, or the scenario, config or plugin did not load\n"
                   "  2  usage error\n");
  app.add_option("SCENARIO", file, "the scenario or sweep file (YAML)")->required()->check(legd::cli::existing_file());
  app.add_flag("--short", opt.run.short_run,
               "the short form: short_duration, a sweep's short_values / short_range (what CI runs)");
  app.add_option("--output-dir", out_text, "where the CSV, PNG and summaries go (default .)")->type_name("DIR");
  app.add_option("--plugin", plugin, "controller plugin: a path or a bare name searched in the plugin "
                                     "directories (default impedance_qp)")
      ->type_name("FILE");
  app.add_option("--plugin-config", plugin_config, "the plugin's YAML (default the scenario's controller_config)")
      ->type_name("FILE")
      ->check(legd::cli::existing_file());
  app.add_option("--jobs", jobs, "a sweep's cases in N worker processes at a time (default 1)")
      ->type_name("N")
      ->check(legd::cli::whole(1, 256));
  app.add_option("--case", only_case, "run case N of a sweep alone, with its CSV and PNG")
      ->type_name("N")
      ->check(legd::cli::whole(1, 100'000));
  if (const auto status = legd::cli::parse(app, argc, argv)) return *status;
  opt.run.plugin = legd::paths::resolve_plugin(plugin).string();
  if (!plugin_config.empty()) opt.run.controller_config = fs::absolute(plugin_config);
  opt.jobs = static_cast<int>(jobs);
  const fs::path out = out_text;
  opt.out = out;
  const char* src_env = std::getenv("LEGD_SOURCE_DIR");
  const fs::path source_root = src_env ? src_env : legd::paths::data_dir();

  const auto sweep = scn::load_sweep(file, source_root, opt.run.short_run);
  const std::string suffix = opt.run.short_run ? "_short" : "";
  if (!sweep) {
    if (only_case != 0) throw legd::cli::UsageError("--case needs a sweep file (" + file + " has no sweep section)");
    const scn::Scenario sc = scn::load_scenario(file, source_root);
    return run_single(sc, opt.run, out, sc.name + suffix);
  }
  if (only_case != 0) {
    if (only_case > sweep->cases.size()) {
      throw legd::cli::UsageError("--case " + std::to_string(only_case) + ": the sweep has " +
                                  std::to_string(sweep->cases.size()) + " cases");
    }
    const scn::Case& c = sweep->cases[only_case - 1];
    std::printf("case %d of %zu: %s\n", c.index, sweep->cases.size(), c.label.c_str());
    return run_single(c.scenario, opt.run, out, c.scenario.name + suffix + "_case" + std::to_string(c.index));
  }
  return scn::run_sweep(*sweep, opt);
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // in order with stderr and the workers' lines
  return legd::cli::run("legd-scenario", [&] { return run(argc, argv); });
}
