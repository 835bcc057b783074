// legd-bus-budget [--config FILE] [-v]: the worst-case load of every CAN bus of a
// configuration, one `FIGURE can.bus_load.<bus> <load> %` line per bus on stdout; with
// -v also each bus's frames per tick. Exit status: 0 all buses within the 80 % limit,
// 1 a bus over it (the reason on stderr) or a configuration that does not load, 2 bad
// arguments (docs/cli.md).
#include <cstdio>
#include <exception>
#include <string>

#include "legd/common/cli.hpp"
#include "legd/common/paths.hpp"
#include "legd/config/config.hpp"
#include "legd/drivers/bus_budget.hpp"

int main(int argc, char** argv) {
  std::string file = legd::paths::default_config().string();
  bool verbose = false;
  CLI::App app;
  legd::cli::setup(app, "legd-bus-budget",
                   "The worst-case load of every CAN bus of a configuration: one "
                   "'FIGURE can.bus_load.<bus> <load> %' line per bus on stdout, checked against the 80 % "
                   "limit (docs/can-protocol.md).",
                   "  0  every bus within the limit\n"
                   "  1  a bus over it (the reason on stderr), or the configuration does not load\n"
                   "  2  usage error\n");
  legd::cli::add_config(app, file);
  app.add_flag("-v,--verbose", verbose, "also each bus's bit rates and frames per tick");
  if (const auto status = legd::cli::parse(app, argc, argv)) return *status;
  try {
    const legd::config::Config config = legd::config::load_config(file);
    const auto loads = legd::drivers::compute_bus_loads(config);
    for (const auto& load : loads) {
      std::printf("FIGURE can.bus_load.%s %.2f %%\n", load.bus.c_str(), load.load_percent);
      if (verbose) {
        std::printf("# %s: %.0f/%.0f kbit/s, %.0f us tick: %s\n", load.bus.c_str(),
                    load.nominal_bitrate / 1e3, load.data_bitrate / 1e3, load.period_us,
                    load.describe().c_str());
      }
    }
    std::fflush(stdout);
    try {
      (void)legd::drivers::check_bus_budget(config);
    } catch (const legd::drivers::BusBudgetError& error) {
      std::fprintf(stderr, "legd-bus-budget: %s\n", error.what());
      return legd::cli::kExitFailure;
    }
  } catch (const std::exception& error) {
    std::fprintf(stderr, "legd-bus-budget: error: %s\n", error.what());
    return legd::cli::kExitFailure;
  }
  return 0;
}
