#pragma once
// Command-line parsing shared by the LCM tools (legd-spy, legd-tune, legd-ctl, legd-plot).
//
// Not real-time code. Every malformed input (unknown option, missing value, a number
// that is not one) throws UsageError with a message naming the culprit; cli.hpp's
// run_main() turns that into one error line, the usage and exit status 2.

#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace legd::lcm_tools {

/// A bad command line. The message names what was wrong, e.g. "--vx: not a number: 'x'".
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Thrown by ArgParser::parse for -h/--help; run_main() prints the usage and `options`
/// on stdout and exits 0.
struct HelpRequested {
  std::string options;  ///< ArgParser::describe()
};

/// `text` as a finite double (whole string, no trailing characters). Throws UsageError
/// "<what>: not a number: '<text>'" otherwise.
double parse_double(std::string_view text, std::string_view what);

/// `text` as seconds: a finite double > 0.
double parse_seconds(std::string_view text, std::string_view what);

/// `text` as a count: an integer >= 1.
long long parse_count(std::string_view text, std::string_view what);

/// Options of the form `--name`, `--name VALUE` or `--name=VALUE`, anywhere on the line.
/// Everything else is a positional argument, including negative numbers ("-0.5") and
/// whatever follows `--`. `-h`/`--help` throw HelpRequested (after the whole line parsed
/// without error).
class ArgParser {
 public:
  void flag(std::string name, bool* out, std::string help);
  void text(std::string name, std::string* out, std::string metavar, std::string help);
  void number(std::string name, double* out, std::string metavar, std::string help);
  void seconds(std::string name, double* out, std::string help);
  void count(std::string name, long long* out, std::string help);

  /// Parses argv[1..argc-1]; returns the positional arguments in order.
  std::vector<std::string> parse(int argc, const char* const* argv);

  /// Whether option `name` (e.g. "--duration") appeared on the command line.
  [[nodiscard]] bool given(std::string_view name) const;
  /// One line per option, for the usage text.
  [[nodiscard]] std::string describe() const;

 private:
  struct Option {
    std::string name;
    std::string metavar;  // empty: a flag, takes no value
    std::string help;
    std::function<void(std::string_view)> set;
  };
  const Option* find(std::string_view name) const;

  std::vector<Option> options_;
  std::vector<std::string> given_;
  bool help_ = false;
};

}  // namespace legd::lcm_tools
