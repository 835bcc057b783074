// The command-line convention (cli.hpp, docs/cli.md).

#include "legd/common/cli.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <set>
#include <sstream>

#include "legd/common/version.hpp"

namespace legd::cli {

namespace {

std::string in_quotes(std::string_view text) { return "'" + std::string(text) + "'"; }

/// `text` with its spaces broken into lines of at most `width` characters.
std::string wrap(const std::string& text, std::size_t width) {
  std::string out;
  std::size_t line = 0;
  std::istringstream words(text);
  std::string word;
  while (words >> word) {
    if (line > 0 && line + 1 + word.size() > width) {
      out += '\n';
      line = 0;
    } else if (line > 0) {
      out += ' ';
      ++line;
    }
    out += word;
    line += word.size();
  }
  return out;
}

/// Usage first, then the description: the layout help2man reads (SYNOPSIS, DESCRIPTION,
/// OPTIONS, then one section per "Heading:" paragraph of the footer).
class Formatter : public CLI::Formatter {
 public:
  Formatter() {
    column_width(30);
    label("SUBCOMMAND", "COMMAND");
  }

  std::string make_help(const CLI::App* app, std::string name, CLI::AppFormatMode mode) const override {
    if (mode == CLI::AppFormatMode::Sub) return make_expanded(app);
    std::ostringstream out;
    out << make_usage(app, name);
    out << make_description(app);
    out << make_positionals(app);
    out << make_groups(app, mode);
    out << make_subcommands(app, mode);
    const std::string footer = make_footer(app);
    if (!footer.empty()) out << '\n' << footer;
    std::string help = out.str();
    // CLI11 heads the subcommands' list with their group's name.
    const std::string heading = "\nSubcommands:\n";
    if (const auto at = help.find(heading); at != std::string::npos) help.replace(at, heading.size(), "\nCommands:\n");
    return help;
  }

  std::string make_description(const CLI::App* app) const override {
    const std::string text = app->get_description();
    return text.empty() ? std::string() : wrap(text, 88) + "\n";
  }

  /// The value's shape and "..." for a repeatable option; no CLI11 "Needs:"/"REQUIRED"
  /// notes (the description says so where it matters).
  std::string make_option_opts(const CLI::Option* opt) const override {
    if (opt->get_type_size() == 0) return {};
    std::string text = " " + opt->get_type_name();
    if (opt->get_expected_max() == CLI::detail::expected_max_vector_size) text += " ...";
    return text;
  }

  std::string make_option_name(const CLI::Option* opt, bool positional) const override {
    if (positional) return opt->get_name(true, false);
    std::string names = opt->get_name(false, true);  // "-o,--output"
    for (std::size_t at = names.find(','); at != std::string::npos; at = names.find(',', at + 2)) {
      names.replace(at, 1, ", ");
    }
    return names;
  }
};

std::string program_of(const CLI::App& app) {
  const CLI::App* root = &app;
  while (root->get_parent() != nullptr) root = root->get_parent();
  return root->get_name();
}

void print_usage_error(const std::string& program, const std::string& what) {
  std::fprintf(stderr, "%s: error: %s\nRun with --help for more information.\n", program.c_str(),
               what.c_str());
}

const char* const kDefaultExitStatus =
    "  0  success\n"
    "  1  failure (the reason on stderr)\n"
    "  2  usage error (an unknown option, a bad value, a missing argument)\n";

}  // namespace

std::string version_line(std::string_view program) {
  return std::string(program) + " (legd) " + LEGD_VERSION;
}

void setup(CLI::App& app, std::string program, std::string description, std::string exit_status) {
  app.name(program);
  app.description(std::move(description));
  app.formatter(std::make_shared<Formatter>());
  app.set_help_flag("-h,--help", "print this help and exit");
  const std::string version = version_line(program);
  app.set_version_flag("--version", version, "print the version and exit");
  app.footer("Exit status:\n" + (exit_status.empty() ? std::string(kDefaultExitStatus) : exit_status));
  app.option_defaults()->always_capture_default(false);
}

void add_footer(CLI::App& app, std::string_view heading, std::string_view text) {
  std::string footer = app.get_footer();
  if (!footer.empty() && footer.back() != '\n') footer += '\n';
  footer += "\n" + std::string(heading) + ":\n" + std::string(text);
  app.footer(footer);
}

std::optional<int> parse(CLI::App& app, int argc, const char* const* argv) {
  try {
    app.parse(argc, argv);
    return std::nullopt;
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help() << std::flush;
    return kExitOk;
  } catch (const CLI::CallForAllHelp&) {
    std::cout << app.help("", CLI::AppFormatMode::All) << std::flush;
    return kExitOk;
  } catch (const CLI::CallForVersion& e) {
    std::cout << e.what() << '\n' << std::flush;
    return kExitOk;
  } catch (const CLI::ParseError& e) {
    // CLI11 checks values before it looks at the help flag: --help wins all the same.
    for (int i = 1; i < argc; ++i) {
      const std::string_view arg = argv[i];
      if (arg == "--") break;
      if (arg == "-h" || arg == "--help") {
        std::cout << app.help() << std::flush;
        return kExitOk;
      }
      if (arg == "--version") {
        std::cout << version_line(program_of(app)) << '\n' << std::flush;
        return kExitOk;
      }
    }
    std::string what = e.what();
    if (app.get_require_subcommand_min() > 0 && app.get_subcommands().empty()) {
      std::string names;
      for (const CLI::App* sub : app.get_subcommands({})) names += (names.empty() ? "" : ", ") + sub->get_name();
      const auto rest = app.remaining();
      what = rest.empty() ? "no command given (" + names + ")"
                          : "unknown command '" + rest.front() + "' (" + names + ")";
    }
    print_usage_error(program_of(app), what);
    return kExitUsage;
  }
}

int run(std::string_view program, const std::function<int()>& body) {
  const std::string name(program);
  try {
    return body();
  } catch (const UsageError& e) {
    print_usage_error(name, e.what());
    return kExitUsage;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", name.c_str(), e.what());
    return kExitFailure;
  }
}

double parse_real(std::string_view text, double min, double max) {
  const std::string copy(text);
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(copy.c_str(), &end);
  if (copy.empty() || end != copy.c_str() + copy.size() || std::isspace(static_cast<unsigned char>(copy[0]))) {
    throw std::invalid_argument(in_quotes(text) + " is not a number");
  }
  if (!std::isfinite(value) || errno == ERANGE) {
    throw std::invalid_argument(in_quotes(text) + " is not a finite number");
  }
  if (value < min || value > max) {
    std::ostringstream out;
    out << in_quotes(text) << " is out of range [" << min << ", " << max << "]";
    throw std::invalid_argument(out.str());
  }
  return value;
}

std::uint64_t parse_whole(std::string_view text, std::uint64_t min, std::uint64_t max) {
  if (text.empty() || text.find_first_not_of("0123456789") != std::string_view::npos) {
    throw std::invalid_argument(in_quotes(text) + " is not a whole number (decimal digits only)");
  }
  if (text.size() > 1 && text[0] == '0') {
    // CLI11 would read it as octal: refused rather than guessed.
    throw std::invalid_argument(in_quotes(text) + " has a leading zero (octal?): write it without");
  }
  const std::string copy(text);
  errno = 0;
  const unsigned long long value = std::strtoull(copy.c_str(), nullptr, 10);
  if (errno == ERANGE || value < min || value > max) {
    throw std::invalid_argument(in_quotes(text) + " is out of range [" + std::to_string(min) + ", " +
                                std::to_string(max) + "]");
  }
  return value;
}

CLI::Validator real(double min, double max) {
  return CLI::Validator(
      [min, max](std::string& text) {
        try {
          (void)parse_real(text, min, max);
          return std::string();
        } catch (const std::invalid_argument& e) {
          return std::string(e.what());
        }
      },
      "");
}

CLI::Validator positive(double max) {
  return CLI::Validator(
      [max](std::string& text) {
        try {
          if (parse_real(text, -max, max) <= 0.0) return in_quotes(text) + " must be > 0";
          return std::string();
        } catch (const std::invalid_argument& e) {
          return std::string(e.what());
        }
      },
      "");
}

CLI::Validator whole(std::uint64_t min, std::uint64_t max) {
  return CLI::Validator(
      [min, max](std::string& text) {
        try {
          (void)parse_whole(text, min, max);
          return std::string();
        } catch (const std::invalid_argument& e) {
          return std::string(e.what());
        }
      },
      "");
}

CLI::Validator existing_file() {
  return CLI::Validator(
      [](std::string& text) {
        std::error_code ec;
        const auto status = std::filesystem::status(text, ec);
        if (!std::filesystem::exists(status)) return "no such file: " + text;
        if (!std::filesystem::is_regular_file(status)) return text + " is not a regular file";
        return std::string();
      },
      "");
}

CLI::Validator mapping(char separator, std::string shape) {
  return CLI::Validator(
      [separator, shape](std::string& text) {
        const auto at = text.find(separator);
        if (at == std::string::npos || at == 0 || at + 1 == text.size() ||
            text.find(separator, at + 1) != std::string::npos) {
          return in_quotes(text) + " is not " + shape;
        }
        return std::string();
      },
      "");
}

CLI::Option* add_config(CLI::App& app, std::string& path) {
  return app.add_option("--config", path,
                        "the daemon's configuration (default: " LEGD_INSTALL_FULL_CONFDIR
                        "/legd.yaml for an installed program, config/legd.yaml of the source tree for one "
                        "in a build tree)")
      ->type_name("FILE")
      ->check(existing_file());
}

CLI::Option* add_iface(CLI::App& app, std::vector<std::string>& mappings, std::string help) {
  if (help.empty()) help = "bus BUS (the config's name) on SocketCAN interface IFACE, e.g. can0=vcan0 (repeatable)";
  return app.add_option("--iface", mappings, std::move(help))
      ->type_name("BUS=IFACE")
      ->check(mapping('=', "BUS=IFACE"));
}

CLI::Option* add_iface_prefix(CLI::App& app, std::string& prefix) {
  return app.add_option("--iface-prefix", prefix, "bus i of the config on interface PREFIXi (e.g. vcan)")
      ->type_name("PREFIX");
}

CLI::Option* add_duration(CLI::App& app, double& seconds, std::string help) {
  return app.add_option("--duration", seconds, std::move(help))->type_name("S")->check(positive());
}

CLI::Option* add_ticks(CLI::App& app, std::uint64_t& ticks, std::string help) {
  return app.add_option("--ticks", ticks, std::move(help))
      ->type_name("N")
      ->check(whole(1, std::uint64_t{1} << 53));
}

CLI::Option* add_count(CLI::App& app, std::uint64_t& count, std::string help) {
  return app.add_option("--count", count, std::move(help))
      ->type_name("N")
      ->check(whole(1, std::uint64_t{1} << 53));
}

CLI::Option* add_timeout(CLI::App& app, double& seconds, std::string help) {
  return app.add_option("--timeout", seconds, std::move(help))->type_name("S")->check(positive());
}

CLI::Option* add_lcm_url(CLI::App& app, std::string& url) {
  return app.add_option("--lcm-url", url, "LCM provider URL (default " + url + ")")->type_name("URL");
}

std::vector<std::pair<std::string, std::string>> iface_pairs(const std::vector<std::string>& mappings) {
  std::vector<std::pair<std::string, std::string>> pairs;
  std::set<std::string> seen;
  for (const std::string& m : mappings) {
    const auto at = m.find('=');
    if (at == std::string::npos) throw UsageError("--iface: '" + m + "' is not BUS=IFACE");
    std::string name = m.substr(0, at);
    if (!seen.insert(name).second) throw UsageError("--iface: " + name + " given twice");
    pairs.emplace_back(std::move(name), m.substr(at + 1));
  }
  return pairs;
}

}  // namespace legd::cli
