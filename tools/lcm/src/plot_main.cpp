// legd-plot: reads an LCM log (lcm-logger's format, lcm::LogFile) and writes CSV of the
// robot_state_t, joint_command_t and loop_timing_t it holds, then, if gnuplot is on
// PATH, a PNG of base height, base velocity, joint torques and loop timing over time.
// Prints FIGURE lines of what it read. Usage: tools/lcm/README.md.
//
// Exit status (docs/cli.md): 0 done (also without gnuplot: no PNG then), 1 an unreadable
// log, an unwritable output or gnuplot failed, 2 usage error.

#include "plot_columns.hpp"

#include "legd/common/cli.hpp"

#include <legd/lcm/decode.hpp>
#include <legd/lcm/defaults.hpp>

#include <lcm/lcm-cpp.hpp>

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <fstream>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

extern char** environ;

namespace {

using namespace legd::lcm_tools;
namespace ch = legd::msgs::channel;

/// One CSV file of one message type: t_s (seconds since the log's first legd message),
/// utime_us, then the type's columns. Made on the first message (which fixes the joint
/// count); later messages of another joint count are skipped and counted.
template <class Message>
class CsvTable {
 public:
  using Columns = std::vector<plot::Column<Message>>;
  using MakeColumns = std::function<Columns(const Message&)>;

  CsvTable(std::string key, std::filesystem::path path, MakeColumns make)
      : key_(std::move(key)), path_(std::move(path)), make_(std::move(make)) {}

  /// Decodes one logged message; false if it does not decode.
  bool add(const lcm::LogEvent& event, std::optional<std::int64_t>& t0_us) {
    Message message{};
    if (!legd::msgs::try_decode(event.data, static_cast<std::size_t>(event.datalen), message)) {
      return false;
    }
    if (!t0_us) t0_us = message.utime;
    if (!out_.is_open()) open(message);
    if (joint_count(message) != joints_) {
      ++skipped_;
      return true;
    }
    ++rows_;
    if (!first_us_) first_us_ = message.utime;
    last_us_ = message.utime;
    char cell[64];
    std::snprintf(cell, sizeof cell, "%.6f,%lld",
                  1e-6 * static_cast<double>(message.utime - *t0_us),
                  static_cast<long long>(message.utime));
    out_ << cell;
    for (const auto& column : columns_) {
      std::snprintf(cell, sizeof cell, ",%.9g", column.get(message));
      out_ << cell;
    }
    out_ << '\n';
    return true;
  }

  /// Writes the header-only file if no message came, and checks the writes.
  void finish() {
    if (!out_.is_open()) open(Message{});
    out_.close();
    if (out_.fail()) throw std::runtime_error("cannot write " + path_.string());
  }

  void print_figures() const {
    std::printf("FIGURE log.%s.messages %lld count\n", key_.c_str(), rows_);
    const double span_s = 1e-6 * static_cast<double>(last_us_ - first_us_.value_or(0));
    const double rate = rows_ >= 2 && span_s > 0.0 ? static_cast<double>(rows_ - 1) / span_s : 0.0;
    std::printf("FIGURE log.%s.rate %.1f Hz\n", key_.c_str(), rate);
    if (skipped_ > 0) {
      std::printf("FIGURE log.%s.skipped %lld count\n", key_.c_str(), skipped_);
    }
  }

  [[nodiscard]] long long rows() const { return rows_; }
  [[nodiscard]] int joints() const { return joints_; }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  static int joint_count(const Message& m) {
    if constexpr (requires { m.num_joints; }) {
      return m.num_joints;
    } else {
      return 0;
    }
  }

  void open(const Message& first) {
    joints_ = joint_count(first);
    columns_ = make_(first);
    out_.open(path_);
    if (!out_) throw std::runtime_error("cannot write " + path_.string());
    out_ << "t_s,utime_us";
    for (const auto& column : columns_) out_ << ',' << column.name;
    out_ << '\n';
  }

  std::string key_;
  std::filesystem::path path_;
  MakeColumns make_;
  Columns columns_;
  std::ofstream out_;
  int joints_ = 0;
  long long rows_ = 0;
  long long skipped_ = 0;
  std::optional<std::int64_t> first_us_;
  std::int64_t last_us_ = 0;
};

/// A gnuplot single-quoted string (a quote inside is doubled).
std::string quoted(const std::filesystem::path& path) {
  std::string text = "'";
  for (const char c : path.string()) text += c == '\'' ? std::string("''") : std::string(1, c);
  return text + "'";
}

std::optional<std::filesystem::path> find_on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::string dirs = path != nullptr ? path : "/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const auto end = std::min(dirs.find(':', start), dirs.size());
    const std::filesystem::path candidate =
        std::filesystem::path(end > start ? dirs.substr(start, end - start) : ".") / program;
    if (access(candidate.c_str(), X_OK) == 0) return candidate;
    start = end + 1;
  }
  return std::nullopt;
}

/// An empty panel saying why it is empty.
std::string empty_panel(const std::string& why) {
  return "set label 1 '" + why +
         "' at graph 0.5,0.5 center noenhanced\nplot [0:1][0:1] NaN notitle\nunset label 1\n";
}

/// The gnuplot script: four panels over time, one PNG.
std::string gnuplot_script(const std::filesystem::path& png, const std::filesystem::path& state,
                           int joints, const std::filesystem::path& timing, bool have_timing) {
  const std::string s_file = quoted(state);
  std::string s = "set terminal pngcairo size 1200,1400\nset output " + quoted(png) + "\n";
  // Fixed margins, so the four time axes line up whatever the legends' widths.
  s += "set datafile separator ','\nset grid\nset key outside right\n";
  s += "set lmargin at screen 0.08\nset rmargin at screen 0.78\n";
  s += "set multiplot layout 4,1 title 'legd log'\nset xlabel 't [s]'\n";
  s += "set ylabel 'base z [m]'\nplot " + s_file + " using 't_s':'base_z' with lines title 'z'\n";
  s += "set ylabel 'base velocity [m/s]'\nplot " + s_file +
       " using 't_s':'base_vx' with lines title 'vx', '' using 't_s':'base_vy' with lines "
       "title 'vy', '' using 't_s':'base_vz' with lines title 'vz'\n";
  s += "set ylabel 'joint torque [Nm]'\n";
  if (joints > 0) {
    s += "plot for [i=0:" + std::to_string(joints - 1) + "] " + s_file +
         " using 't_s':(column(sprintf('tau_%d', i))) with lines title sprintf('tau %d', i)\n";
  } else {
    s += empty_panel("no joints in robot_state_t");
  }
  s += "set ylabel 'loop timing [us]'\n";
  if (have_timing) {
    s += "plot " + quoted(timing) +
         " using 't_s':'wakeup_latency_p99_us' with linespoints title 'wake-up latency p99', "
         "'' using 't_s':'tick_duration_p99_us' with linespoints title 'tick duration p99', "
         "'' using 't_s':'wakeup_latency_max_us' with linespoints title 'wake-up latency max'\n";
  } else {
    s += empty_panel("no loop_timing_t in the log (a --lockstep run has no clock to time)");
  }
  return s + "unset multiplot\n";
}

/// Runs gnuplot on `script`; returns its exit status (127: could not be started).
int run_gnuplot(const std::filesystem::path& gnuplot, const std::filesystem::path& script) {
  const std::string program = gnuplot.string();
  const std::string argument = script.string();
  char* argv[] = {const_cast<char*>(program.c_str()), const_cast<char*>(argument.c_str()), nullptr};
  pid_t pid = 0;
  if (posix_spawn(&pid, program.c_str(), nullptr, nullptr, argv, environ) != 0) return 127;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return 127;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

int run(int argc, char** argv) {
  std::string dir_text;
  std::string log_text;
  bool no_png = false;
  CLI::App app;
  legd::cli::setup(app, "legd-plot",
                   "Reads an LCM log (lcm-logger's format) and writes CSV files of the robot_state_t, "
                   "joint_command_t and loop_timing_t it holds, then, if gnuplot is on PATH, a PNG. Prints "
                   "FIGURE lines of what it read. The files are DIR/STEM.state.csv, STEM.command.csv, "
                   "STEM.timing.csv, STEM.png (STEM.gnuplot its script), STEM the log's name without its "
                   "extension. tools/lcm/README.md.",
                   "  0  done (also without gnuplot: no PNG then)\n"
                   "  1  the log is unreadable, an output cannot be written, or gnuplot failed\n"
                   "  2  usage error\n");
  app.add_option("--output-dir", dir_text, "where the files go (default: the log's directory)")->type_name("DIR");
  app.add_flag("--no-png", no_png, "CSV only, do not run gnuplot");
  app.add_option("LOG", log_text, "the LCM log file")->required()->check(legd::cli::existing_file());
  if (const auto status = legd::cli::parse(app, argc, argv)) return *status;
  const std::filesystem::path log_path = log_text;
  lcm::LogFile log(log_path.string(), "r");
  if (!log.good()) throw std::runtime_error("cannot read LCM log " + log_path.string());
  const std::filesystem::path dir = dir_text.empty() ? log_path.parent_path() : std::filesystem::path(dir_text);
  if (!dir.empty()) std::filesystem::create_directories(dir);
  const std::filesystem::path prefix = dir / log_path.stem();
  const auto with_suffix = [&](const char* suffix) {
    return std::filesystem::path(prefix.string() + suffix);
  };

  using legd_msgs::joint_command_t;
  using legd_msgs::loop_timing_t;
  using legd_msgs::robot_state_t;
  CsvTable<robot_state_t> states("state", with_suffix(".state.csv"), [](const robot_state_t& m) {
    return plot::state_columns(m.num_joints);
  });
  CsvTable<joint_command_t> commands(
      "command", with_suffix(".command.csv"),
      [](const joint_command_t& m) { return plot::command_columns(m.num_joints); });
  CsvTable<loop_timing_t> timings("timing", with_suffix(".timing.csv"),
                                  [](const loop_timing_t&) { return plot::timing_columns(); });

  std::optional<std::int64_t> t0_us;
  long long events = 0;
  long long failures = 0;
  while (const lcm::LogEvent* event = log.readNextEvent()) {
    ++events;
    bool ok = true;
    if (event->channel == ch::kState)
      ok = states.add(*event, t0_us);
    else if (event->channel == ch::kCommand)
      ok = commands.add(*event, t0_us);
    else if (event->channel == ch::kTiming)
      ok = timings.add(*event, t0_us);
    failures += ok ? 0 : 1;
  }
  states.finish();
  commands.finish();
  timings.finish();
  if (events == 0) {
    throw std::runtime_error("no LCM events in " + log_path.string() +
                             " (empty, or not a log written by lcm-logger / lcm::LogFile)");
  }

  std::printf("FIGURE log.events %lld count\n", events);
  states.print_figures();
  commands.print_figures();
  timings.print_figures();
  std::printf("FIGURE log.decode_failures %lld count\n", failures);
  std::printf("legd-plot: wrote %s, %s, %s\n", states.path().c_str(), commands.path().c_str(),
              timings.path().c_str());

  if (no_png) return legd::cli::kExitOk;
  if (states.rows() == 0) {
    std::fprintf(stderr, "legd-plot: no robot_state_t in the log, no PNG\n");
    return legd::cli::kExitOk;
  }
  const auto gnuplot = find_on_path("gnuplot");
  if (!gnuplot) {
    std::fprintf(stderr, "legd-plot: gnuplot is not on PATH (Debian gnuplot-nox), no PNG\n");
    return legd::cli::kExitOk;
  }
  const auto script = with_suffix(".gnuplot");
  const auto png = with_suffix(".png");
  {
    std::ofstream out(script);
    out << gnuplot_script(png, states.path(), states.joints(), timings.path(), timings.rows() > 0);
    if (!out) throw std::runtime_error("cannot write " + script.string());
  }
  std::fflush(stdout);
  const int status = run_gnuplot(*gnuplot, script);
  if (status != 0) {
    std::fprintf(stderr, "legd-plot: gnuplot %s failed (status %d)\n", script.c_str(), status);
    return legd::cli::kExitFailure;
  }
  std::printf("legd-plot: wrote %s\n", png.c_str());
  return legd::cli::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  return legd::cli::run("legd-plot", [&] { return run(argc, argv); });
}
