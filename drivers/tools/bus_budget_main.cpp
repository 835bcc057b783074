// legd-bus-budget <config.yaml> [-v]: the worst-case load of every CAN bus of a
// configuration, one `FIGURE can.bus_load.<bus> <load> %` line per bus on stdout; with
// -v also each bus's frames per tick. Exit status: 0 all buses within the 80 % limit,
// 1 a bus over it (the reason on stderr), 2 bad arguments or a configuration that does
// not load.
#include <cstdio>
#include <exception>
#include <string>

#include "legd/config/config.hpp"
#include "legd/drivers/bus_budget.hpp"

int main(int argc, char** argv) {
  std::string file;
  bool verbose = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-v" || arg == "--verbose") {
      verbose = true;
    } else if (file.empty() && !arg.empty() && arg[0] != '-') {
      file = arg;
    } else {
      file.clear();
      break;
    }
  }
  if (file.empty()) {
    std::fprintf(stderr, "usage: legd-bus-budget <config.yaml> [-v]\n");
    return 2;
  }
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
      return 1;
    }
  } catch (const std::exception& error) {
    std::fprintf(stderr, "legd-bus-budget: %s\n", error.what());
    return 2;
  }
  return 0;
}
