// legd-scenario <file.yaml> [--short] [--out DIR] [--plugin FILE] [--controller-config FILE]
//               [--jobs N] [--case N]
// Runs one scenario, or a sweep (a file with a `sweep` section), on legd::sim::SimRobot with
// a controller plugin (docs/scenarios.md). Exit status: 0 pass, 1 a criterion (or the
// sweep's pass rate) failed, 2 usage, configuration or plugin error.

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>
#include <string_view>

#include "host.hpp"
#include "output.hpp"
#include "report.hpp"
#include "scenario.hpp"
#include "sweep.hpp"

#ifndef LEGD_SCENARIO_DEFAULT_PLUGIN
#define LEGD_SCENARIO_DEFAULT_PLUGIN ""
#endif
#ifndef LEGD_SOURCE_DIR
#define LEGD_SOURCE_DIR "."
#endif

namespace {

namespace fs = std::filesystem;
namespace scn = legd::scenario;

int usage() {
  std::fprintf(stderr,
               "usage: legd-scenario <file.yaml> [--short] [--out DIR] [--plugin FILE] [--controller-config FILE]\n"
               "                     [--jobs N] [--case N]\n");
  return 2;
}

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
  fs::path file, out = ".";
  scn::SweepOptions opt;
  opt.run.plugin = LEGD_SCENARIO_DEFAULT_PLUGIN;
  int only_case = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--short") {
      opt.run.short_run = true;
    } else if (a == "--out" && has_value) {
      out = argv[++i];
    } else if (a == "--plugin" && has_value) {
      opt.run.plugin = argv[++i];
    } else if (a == "--controller-config" && has_value) {
      opt.run.controller_config = fs::absolute(argv[++i]);
    } else if ((a == "--jobs" || a == "--case") && has_value) {
      char* end = nullptr;
      const long n = std::strtol(argv[++i], &end, 10);
      if (*end != '\0' || n < 1 || n > 100000) return usage();
      (a == "--jobs" ? opt.jobs : only_case) = static_cast<int>(n);
    } else if (!a.empty() && a[0] != '-' && file.empty()) {
      file = a;
    } else {
      return usage();
    }
  }
  if (file.empty() || opt.run.plugin.empty()) return usage();
  const char* src_env = std::getenv("LEGD_SOURCE_DIR");
  const fs::path source_root = src_env ? src_env : LEGD_SOURCE_DIR;
  opt.out = out;

  const auto sweep = scn::load_sweep(file, source_root, opt.run.short_run);
  const std::string suffix = opt.run.short_run ? "_short" : "";
  if (!sweep) {
    if (only_case) {
      std::fprintf(stderr, "legd-scenario: --case needs a sweep file (%s has no sweep section)\n", file.c_str());
      return 2;
    }
    const scn::Scenario sc = scn::load_scenario(file, source_root);
    return run_single(sc, opt.run, out, sc.name + suffix);
  }
  if (only_case) {
    if (only_case > static_cast<int>(sweep->cases.size())) {
      std::fprintf(stderr, "legd-scenario: --case %d: the sweep has %zu cases\n", only_case, sweep->cases.size());
      return 2;
    }
    const scn::Case& c = sweep->cases[static_cast<std::size_t>(only_case - 1)];
    std::printf("case %d of %zu: %s\n", c.index, sweep->cases.size(), c.label.c_str());
    return run_single(c.scenario, opt.run, out, c.scenario.name + suffix + "_case" + std::to_string(c.index));
  }
  return scn::run_sweep(*sweep, opt);
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // in order with stderr and the workers' lines
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "legd-scenario: %s\n", e.what());
    return 2;
  }
}
