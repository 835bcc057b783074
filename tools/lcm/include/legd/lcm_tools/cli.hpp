#pragma once
// Entry-point scaffolding shared by the LCM tools. Not real-time code.
//
// Exit statuses the tools share: 0 success, 1 the answer was "no" (a refusal, a mode that
// never came, a count not reached), 2 usage errors and failures to talk at all (no LCM,
// no answer in time).

#include <functional>
#include <string_view>

namespace legd::lcm_tools {

inline constexpr int kExitOk = 0;
inline constexpr int kExitNo = 1;
inline constexpr int kExitError = 2;

/// Calls `body` and returns its status. HelpRequested (-h, --help) prints `usage` and the
/// options on stdout and gives kExitOk. A UsageError is printed as
/// "<program>: error: <message>" followed by `usage`, on stderr, and gives kExitError;
/// any other exception prints the error line alone and gives kExitError too.
int run_main(std::string_view program, std::string_view usage, const std::function<int()>& body);

/// Makes SIGINT and SIGTERM set a flag that stop_requested() reads (and that
/// handle_until() in session.hpp obeys).
void stop_on_signals();
[[nodiscard]] bool stop_requested();

}  // namespace legd::lcm_tools
