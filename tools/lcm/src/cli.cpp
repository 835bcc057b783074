// Stop requests of the LCM tools (cli.hpp).

#include "legd/lcm_tools/cli.hpp"

#include <atomic>
#include <csignal>

namespace legd::lcm_tools {

namespace {
std::atomic<bool> g_stop{false};
extern "C" void on_stop_signal(int) { g_stop.store(true); }
}  // namespace

void stop_on_signals() {
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
}

bool stop_requested() { return g_stop.load(); }

}  // namespace legd::lcm_tools
