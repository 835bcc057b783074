// Entry-point scaffolding for the LCM tools (cli.hpp).

#include "legd/lcm_tools/cli.hpp"

#include "legd/lcm_tools/args.hpp"

#include <atomic>
#include <csignal>
#include <cstdio>
#include <exception>
#include <string>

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

int run_main(std::string_view program, std::string_view usage, const std::function<int()>& body) {
  const std::string name(program);
  try {
    return body();
  } catch (const HelpRequested& help) {
    std::printf("%.*soptions:\n%s", static_cast<int>(usage.size()), usage.data(),
                help.options.c_str());
    return kExitOk;
  } catch (const UsageError& e) {
    std::fprintf(stderr, "%s: error: %s\n%.*s", name.c_str(), e.what(),
                 static_cast<int>(usage.size()), usage.data());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", name.c_str(), e.what());
  }
  return kExitError;
}

}  // namespace legd::lcm_tools
