#include "legd/common/logging.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>

#include <stdexcept>
#include <unistd.h>

namespace legd {

void init_logging(std::string_view program, std::string_view level, bool journal) {
  const auto lvl = spdlog::level::from_str(std::string(level));
  // from_str maps anything unknown to off; only "off" itself may mean off.
  if (lvl == spdlog::level::off && level != "off") {
    throw std::invalid_argument("log level '" + std::string(level) +
                                "': expected trace, debug, info, warn, error, critical or off");
  }
  auto log = spdlog::stderr_color_mt(std::string(program));
  log->set_pattern(journal ? "[%n] [%l] %v" : "%Y-%m-%d %H:%M:%S.%e [%n] [%^%l%$] %v");
  log->set_level(lvl);
  spdlog::set_default_logger(log);
}

std::shared_ptr<spdlog::logger> logger(const std::string& name) {
  if (auto existing = spdlog::get(name)) return existing;
  auto base = spdlog::default_logger();
  auto log = std::make_shared<spdlog::logger>(name, base->sinks().begin(), base->sinks().end());
  log->set_level(base->level());
  spdlog::register_logger(log);
  return log;
}

}  // namespace legd
