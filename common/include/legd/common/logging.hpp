#pragma once
// spdlog set-up for legd's non-real-time threads.
//
// Not real-time safe: logging formats, allocates and writes. The real-time tick never
// logs; it records events into a ring that a non-real-time thread logs and publishes.

#include <spdlog/spdlog.h>

#include <memory>
#include <string>
#include <string_view>

namespace legd {

/// Sets the default logger: colour on a terminal, plain otherwise (systemd's journal adds
/// its own timestamps, so `journal` drops them). Level names as spdlog's: trace, debug,
/// info, warn, error, critical, off. Throws std::invalid_argument for an unknown level.
void init_logging(std::string_view program, std::string_view level = "info",
                  bool journal = false);

/// A named logger sharing the default logger's sinks and level (created on first use).
std::shared_ptr<spdlog::logger> logger(const std::string& name);

}  // namespace legd
