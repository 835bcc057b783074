#pragma once
// The command-line convention of every legd program (docs/cli.md) on top of CLI11
// (Debian libcli11-dev): -h/--help and --version on stdout with exit 0, usage errors on
// stderr with exit 2, failures exit 1; every number checked (finite, in range, whole
// numbers as decimal digits only) before CLI11 converts it; the options several programs
// share declared once here, so they have one spelling and one help line.
//
// Not real-time code.

#include <CLI/CLI.hpp>

#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace legd::cli {

inline constexpr int kExitOk = 0;       ///< success, --help, --version
inline constexpr int kExitFailure = 1;  ///< the program ran and it did not work out
inline constexpr int kExitUsage = 2;    ///< a bad command line

/// A bad command line found after parsing (options that exclude each other, a bus name
/// the config does not have, ...). run() turns it into exit status 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// "<program> (legd) <version>", the first line of --version (what help2man reads).
std::string version_line(std::string_view program);

/// Sets up `app` as docs/cli.md says: its name, the description (one paragraph),
/// -h/--help, --version, the help layout (usage first, then the description, options,
/// and the footer) and an "Exit status:" paragraph (`exit_status`; the default one says
/// 0 success, 1 failure, 2 usage error).
void setup(CLI::App& app, std::string program, std::string description,
           std::string exit_status = {});

/// Adds a paragraph after "Exit status:" (e.g. "Examples:" or "Files:").
void add_footer(CLI::App& app, std::string_view heading, std::string_view text);

/// Parses the command line. nullopt: carry on. Otherwise the status to exit with now:
/// 0 after --help or --version (printed on stdout), 2 after a usage error (printed on
/// stderr as "<program>: error: <what>" and a hint).
std::optional<int> parse(CLI::App& app, int argc, const char* const* argv);

/// Runs `body` and returns its status: UsageError gives 2 (with the hint), any other
/// exception "<program>: error: <what>" and 1.
int run(std::string_view program, const std::function<int()>& body);

// ---- Numbers: strict parsing (a thrown std::invalid_argument says what was wrong) ----

/// `text` as a finite decimal number in [min, max].
double parse_real(std::string_view text, double min, double max);
/// `text` as a whole number written with decimal digits only (no leading zero), in [min, max].
std::uint64_t parse_whole(std::string_view text, std::uint64_t min, std::uint64_t max);

// ---- Validators (they check the option's text before CLI11 converts it) ----

/// A finite number in [min, max].
CLI::Validator real(double min, double max);
/// A finite number > 0 and <= max (seconds, rates).
CLI::Validator positive(double max = 1e9);
/// A whole number (decimal digits only, no leading zero: CLI11 would read "010" as octal)
/// in [min, max].
CLI::Validator whole(std::uint64_t min, std::uint64_t max);
/// An existing regular file.
CLI::Validator existing_file();
/// "LEFT<sep>RIGHT" with both sides non-empty, e.g. mapping('=', "BUS=IFACE").
CLI::Validator mapping(char separator, std::string shape);

// ---- Options several programs share (docs/cli.md, "Shared options") ----

/// --config FILE: the daemon's configuration (legd.yaml). `path` holds the default.
CLI::Option* add_config(CLI::App& app, std::string& path);
/// --iface BUS=IFACE, repeatable.
CLI::Option* add_iface(CLI::App& app, std::vector<std::string>& mappings, std::string help = {});
/// --iface-prefix PREFIX: bus i uses PREFIX<i>.
CLI::Option* add_iface_prefix(CLI::App& app, std::string& prefix);
/// --duration S (> 0).
CLI::Option* add_duration(CLI::App& app, double& seconds, std::string help);
/// --ticks N (>= 1).
CLI::Option* add_ticks(CLI::App& app, std::uint64_t& ticks, std::string help);
/// --count N (>= 1).
CLI::Option* add_count(CLI::App& app, std::uint64_t& count, std::string help);
/// --timeout S (> 0).
CLI::Option* add_timeout(CLI::App& app, double& seconds, std::string help);
/// --lcm-url URL.
CLI::Option* add_lcm_url(CLI::App& app, std::string& url);

/// The --iface values as (name, interface) pairs, in order. A name given twice is a
/// UsageError.
std::vector<std::pair<std::string, std::string>> iface_pairs(const std::vector<std::string>& mappings);

}  // namespace legd::cli
