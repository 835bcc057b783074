#pragma once
// spdlog set-up for legd's non-real-time threads.
//
// Not real-time safe: logging formats, allocates and writes. The real-time tick never
// logs; it records events into a ring that a non-real-time thread logs and publishes.

#include <spdlog/spdlog.h>

#include <cstddef>
#include <memory>
#include <string>
#include <string_view>

namespace legd {

/// Sets the default logger: colour on a terminal, plain otherwise (systemd's journal adds
/// its own timestamps, so `journal` drops them). Level names as spdlog's: trace, debug,
/// info, warn, error, critical, off. Throws std::invalid_argument for an unknown level.
/// `async`: lines go through a bounded queue to a logging thread of their own (spdlog's
/// async logger, overrun-oldest), so a caller never waits on stderr: when stderr is not
/// read (a full pipe) the logging thread waits and the oldest queued lines are dropped,
/// counted in dropped_log_lines(). legd logs this way (issue 14).
void init_logging(std::string_view program, std::string_view level = "info",
                  bool journal = false, bool async = false);

/// Lines an async logger dropped because its queue was full (0 for a synchronous one).
std::size_t dropped_log_lines();

/// A named logger sharing the default logger's sinks and level (created on first use).
std::shared_ptr<spdlog::logger> logger(const std::string& name);

}  // namespace legd
