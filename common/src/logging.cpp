#include "legd/common/logging.hpp"

#include <spdlog/async.h>
#include <spdlog/sinks/stdout_color_sinks.h>

#include <stdexcept>
#include <unistd.h>

namespace legd {

void init_logging(std::string_view program, std::string_view level, bool journal, bool async) {
  const auto lvl = spdlog::level::from_str(std::string(level));
  // from_str maps anything unknown to off; only "off" itself may mean off.
  if (lvl == spdlog::level::off && level != "off") {
    throw std::invalid_argument("log level '" + std::string(level) +
                                "': expected trace, debug, info, warn, error, critical or off");
  }
  std::shared_ptr<spdlog::logger> log;
  if (async) {
    spdlog::init_thread_pool(8192, 1);  // 8192 queued lines, one logging thread
    log = spdlog::create_async_nb<spdlog::sinks::stderr_color_sink_mt>(std::string(program));
    // Loggers made later by logger() share the sinks, not the queue: make them async too.
  } else {
    log = spdlog::stderr_color_mt(std::string(program));
  }
  log->set_pattern(journal ? "[%n] [%l] %v" : "%Y-%m-%d %H:%M:%S.%e [%n] [%^%l%$] %v");
  log->set_level(lvl);
  spdlog::set_default_logger(log);
}

std::size_t dropped_log_lines() {
  auto pool = spdlog::thread_pool();
  return pool ? pool->overrun_counter() : 0;
}

std::shared_ptr<spdlog::logger> logger(const std::string& name) {
  if (auto existing = spdlog::get(name)) return existing;
  auto base = spdlog::default_logger();
  std::shared_ptr<spdlog::logger> log;
  if (auto async = std::dynamic_pointer_cast<spdlog::async_logger>(base)) {
    log = std::make_shared<spdlog::async_logger>(name, base->sinks().begin(), base->sinks().end(),
                                                 spdlog::thread_pool(), spdlog::async_overflow_policy::overrun_oldest);
  } else {
    log = std::make_shared<spdlog::logger>(name, base->sinks().begin(), base->sinks().end());
  }
  log->set_level(base->level());
  spdlog::register_logger(log);
  return log;
}

}  // namespace legd
