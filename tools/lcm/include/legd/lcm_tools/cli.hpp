#pragma once
// Stop requests shared by the LCM tools. Not real-time code. (Argument parsing, help,
// version and exit statuses are legd::cli's, docs/cli.md.)

namespace legd::lcm_tools {

/// Makes SIGINT and SIGTERM set a flag that stop_requested() reads (and that
/// handle_until() in session.hpp obeys).
void stop_on_signals();
[[nodiscard]] bool stop_requested();

}  // namespace legd::lcm_tools
