// Command-line parsing for the LCM tools (args.hpp).

#include "legd/lcm_tools/args.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace legd::lcm_tools {

namespace {

[[noreturn]] void bad(std::string_view what, std::string_view problem, std::string_view text) {
  throw UsageError(std::string(what) + ": " + std::string(problem) + ": '" + std::string(text) +
                   "'");
}

bool looks_like_number(std::string_view arg) {
  return arg.size() >= 2 && arg[0] == '-' && ((arg[1] >= '0' && arg[1] <= '9') || arg[1] == '.');
}

}  // namespace

double parse_double(std::string_view text, std::string_view what) {
  const std::string copy(text);
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(copy.c_str(), &end);
  if (copy.empty() || end != copy.c_str() + copy.size() || errno == ERANGE) {
    bad(what, "not a number", text);
  }
  if (!std::isfinite(value)) bad(what, "not a finite number", text);
  return value;
}

double parse_seconds(std::string_view text, std::string_view what) {
  const double value = parse_double(text, what);
  if (!(value > 0.0)) bad(what, "seconds must be > 0", text);
  return value;
}

long long parse_count(std::string_view text, std::string_view what) {
  const std::string copy(text);
  char* end = nullptr;
  errno = 0;
  const long long value = std::strtoll(copy.c_str(), &end, 10);
  if (copy.empty() || end != copy.c_str() + copy.size() || errno == ERANGE) {
    bad(what, "not a whole number", text);
  }
  if (value < 1) bad(what, "must be at least 1", text);
  return value;
}

void ArgParser::flag(std::string name, bool* out, std::string help) {
  options_.push_back(
      {std::move(name), "", std::move(help), [out](std::string_view) { *out = true; }});
}

void ArgParser::text(std::string name, std::string* out, std::string metavar, std::string help) {
  options_.push_back({std::move(name), std::move(metavar), std::move(help),
                      [out](std::string_view value) { *out = std::string(value); }});
}

void ArgParser::number(std::string name, double* out, std::string metavar, std::string help) {
  const std::string what = name;
  options_.push_back({std::move(name), std::move(metavar), std::move(help),
                      [out, what](std::string_view value) { *out = parse_double(value, what); }});
}

void ArgParser::seconds(std::string name, double* out, std::string help) {
  const std::string what = name;
  options_.push_back({std::move(name), "S", std::move(help),
                      [out, what](std::string_view value) { *out = parse_seconds(value, what); }});
}

void ArgParser::count(std::string name, long long* out, std::string help) {
  const std::string what = name;
  options_.push_back({std::move(name), "N", std::move(help),
                      [out, what](std::string_view value) { *out = parse_count(value, what); }});
}

const ArgParser::Option* ArgParser::find(std::string_view name) const {
  for (const auto& option : options_) {
    if (option.name == name) return &option;
  }
  return nullptr;
}

std::vector<std::string> ArgParser::parse(int argc, const char* const* argv) {
  std::vector<std::string> positional;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg == "--") {
      for (++i; i < argc; ++i) positional.emplace_back(argv[i]);
      break;
    }
    if (arg == "-h" || arg == "--help") {
      help_ = true;
      continue;
    }
    if (arg.empty() || arg[0] != '-' || arg == "-" || looks_like_number(arg)) {
      positional.emplace_back(arg);
      continue;
    }
    const auto eq = arg.find('=');
    const std::string_view name = arg.substr(0, eq);
    const Option* option = find(name);
    if (option == nullptr) throw UsageError("unknown option '" + std::string(name) + "'");
    if (option->metavar.empty()) {
      if (eq != std::string_view::npos) {
        throw UsageError(std::string(name) + " takes no value");
      }
      option->set({});
    } else if (eq != std::string_view::npos) {
      option->set(arg.substr(eq + 1));
    } else if (i + 1 < argc) {
      option->set(argv[++i]);
    } else {
      throw UsageError(std::string(name) + " needs a value (" + option->metavar + ")");
    }
    given_.emplace_back(name);
  }
  if (help_) throw HelpRequested{describe()};
  return positional;
}

bool ArgParser::given(std::string_view name) const {
  for (const auto& g : given_) {
    if (g == name) return true;
  }
  return false;
}

std::string ArgParser::describe() const {
  std::ostringstream out;
  const auto line = [&out](std::string left, const std::string& help) {
    left.resize(std::max<std::size_t>(left.size() + 1, 24), ' ');
    out << left << help << '\n';
  };
  for (const auto& option : options_) {
    line("  " + option.name + (option.metavar.empty() ? "" : " " + option.metavar), option.help);
  }
  line("  -h, --help", "this text");
  return out.str();
}

}  // namespace legd::lcm_tools
