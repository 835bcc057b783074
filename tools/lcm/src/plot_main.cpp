// legd-plot: reads an LCM log (lcm-logger's format) with the bounded reader
// (log_reader.hpp: a truncated, corrupt or hostile log is an error that names the event,
// never a crash) and writes CSV of what it holds, then, if gnuplot is on PATH, a PNG over
// robot time: base height, commanded and estimated velocity, the joint torques one panel
// per leg with the joints' names, the feet's contacts, loop timing; the daemon's mode
// phases shaded behind every panel. Prints FIGURE lines of what it read.
// Usage: tools/lcm/README.md.
//
// Exit status (docs/cli.md): 0 done (also without gnuplot: no PNG then), 1 an unreadable,
// truncated or corrupt log, an unwritable output or gnuplot failed, 2 usage error.

#include "plot_columns.hpp"

#include "legd/common/cli.hpp"
#include "legd/lcm_tools/log_reader.hpp"
#include "legd/lcm_tools/names.hpp"

#include <legd/lcm/decode.hpp>
#include <legd/lcm/defaults.hpp>
#include <legd_msgs/mode_command_t.hpp>
#include <legd_msgs/robot_info_t.hpp>

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

extern char** environ;

namespace {

using namespace legd::lcm_tools;
namespace ch = legd::msgs::channel;
namespace fs = std::filesystem;
using legd_msgs::controller_status_t;
using legd_msgs::joint_command_t;
using legd_msgs::loop_timing_t;
using legd_msgs::mode_command_t;
using legd_msgs::robot_info_t;
using legd_msgs::robot_state_t;

constexpr double kCommandTimeoutS = 0.25;  // the daemon's default daemon.command_timeout

/// What the first pass finds: names, the period, the robot's clock (utime -> tick).
struct Scan {
  std::vector<std::string> joint_names;
  std::vector<std::string> foot_names = {"LF", "RF", "LH", "RH"};
  std::optional<double> period_s;  // from loop_timing_t.period_target_us
  std::vector<std::pair<std::int64_t, std::int64_t>> clock;  // (utime, tick) of each state
  std::int64_t events = 0;
};

/// One CSV file of one message type: t_s (robot time: tick x period), utime_us, then the
/// type's columns. Made on the first message (which fixes the joint count); later
/// messages of another joint count are skipped and counted.
template <class Message>
class CsvTable {
 public:
  using Columns = std::vector<legd::lcm_tools::plot::Column<Message>>;
  using MakeColumns = std::function<Columns(const Message&)>;
  using RobotTime = std::function<double(const Message&)>;

  CsvTable(std::string key, fs::path path, MakeColumns make, RobotTime time)
      : key_(std::move(key)), path_(std::move(path)), make_(std::move(make)), time_(std::move(time)) {}

  /// Decodes one logged message; false if it does not decode.
  bool add(const LogEvent& event) {
    Message message{};
    if (!legd::msgs::try_decode(event.data.data(), event.data.size(), message)) return false;
    if (!out_.is_open()) open(message);
    if (joint_count(message) != joints_) {
      ++skipped_;
      return true;
    }
    ++rows_;
    const double t = time_(message);
    if (!first_t_) first_t_ = t;
    last_t_ = t;
    char cell[64];
    std::snprintf(cell, sizeof cell, "%.6f,%lld", t, static_cast<long long>(message.utime));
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
    const double span = last_t_ - first_t_.value_or(0.0);
    const double rate = rows_ >= 2 && span > 0.0 ? static_cast<double>(rows_ - 1) / span : 0.0;
    std::printf("FIGURE log.%s.rate %.1f Hz\n", key_.c_str(), rate);
    if (skipped_ > 0) std::printf("FIGURE log.%s.skipped %lld count\n", key_.c_str(), skipped_);
  }

  [[nodiscard]] long long rows() const { return rows_; }
  [[nodiscard]] const fs::path& path() const { return path_; }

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
  fs::path path_;
  MakeColumns make_;
  RobotTime time_;
  Columns columns_;
  std::ofstream out_;
  int joints_ = 0;
  long long rows_ = 0;
  long long skipped_ = 0;
  std::optional<double> first_t_;
  double last_t_ = 0.0;
};

/// A gnuplot single-quoted string (a quote inside is doubled).
std::string quoted(const fs::path& path) {
  std::string text = "'";
  for (const char c : path.string()) text += c == '\'' ? std::string("''") : std::string(1, c);
  return text + "'";
}

std::optional<fs::path> find_on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::string dirs = path != nullptr ? path : "/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const auto end = std::min(dirs.find(':', start), dirs.size());
    const fs::path candidate = fs::path(end > start ? dirs.substr(start, end - start) : ".") / program;
    if (access(candidate.c_str(), X_OK) == 0) return candidate;
    start = end + 1;
  }
  return std::nullopt;
}

/// A stretch of robot time in one daemon mode.
struct Phase {
  double from_s = 0.0;
  double to_s = 0.0;
  std::int8_t mode = 0;
};

const char* phase_colour(std::int8_t mode) {
  switch (mode) {
    case mode_command_t::MODE_IDLE: return "#bbbbbb";
    case mode_command_t::MODE_DAMPING: return "#9ecae1";
    case mode_command_t::MODE_STAND_UP: return "#fdd49e";
    case mode_command_t::MODE_CONTROL: return "#a1d99b";
    case mode_command_t::MODE_SIT_DOWN: return "#fdae6b";
    case mode_command_t::MODE_ESTOP: return "#fb6a4a";
    default: return "#dddddd";
  }
}

struct PlotInput {
  fs::path png, state, status, request, timing;
  std::vector<std::string> joints;
  std::vector<std::string> feet;
  std::vector<Phase> phases;
  bool have_status = false;
  bool have_request = false;
  bool have_timing = false;
};

std::string empty_panel(const std::string& why) {
  return "set label 99 '" + why + "' at graph 0.5,0.5 center noenhanced\nplot [][0:1] NaN notitle\nunset label 99\n";
}

/// The gnuplot script: panels over robot time, the mode phases behind them, one PNG.
std::string gnuplot_script(const PlotInput& in) {
  const std::string s_file = quoted(in.state);
  const int panels = 3 + 4 + 1 + (in.have_timing ? 1 : 0);  // z, velocity, yaw rate, legs, contacts
  std::string s = "set terminal pngcairo size 1400," + std::to_string(260 * panels + 80) + " noenhanced\n";
  s += "set output " + quoted(in.png) + "\nset datafile separator ','\nset grid\nset key outside right\n";
  // Fixed margins, so the time axes line up whatever the legends' widths.
  s += "set lmargin at screen 0.07\nset rmargin at screen 0.82\n";
  // One time axis for every panel; a little room above and below each curve.
  if (!in.phases.empty() && in.phases.back().to_s > in.phases.front().from_s) {
    char range[96];
    std::snprintf(range, sizeof range, "set xrange [%.4f:%.4f]\n", in.phases.front().from_s, in.phases.back().to_s);
    s += range;
  }
  s += "set offsets 0, 0, graph 0.08, graph 0.08\n";
  int object = 1;
  for (const Phase& p : in.phases) {
    char line[256];
    std::snprintf(line, sizeof line,
                  "set object %d rect from %.4f, graph 0 to %.4f, graph 1 behind fc rgb '%s' fs solid 0.35 noborder\n",
                  object++, p.from_s, p.to_s, phase_colour(p.mode));
    s += line;
  }
  s += "set multiplot layout " + std::to_string(panels) + ",1 title 'legd log: robot time, the daemon mode shaded'\n";
  s += "set xlabel 'robot time [s]'\n";
  // Mode names on the first panel only.
  int label = 1;
  for (const Phase& p : in.phases) {
    if (p.to_s - p.from_s <= 0.0) continue;
    char line[160];
    std::snprintf(line, sizeof line, "set label %d '%s' at %.4f, graph 0.92 center front\n", label++,
                  mode_name(p.mode).c_str(), 0.5 * (p.from_s + p.to_s));
    s += line;
  }
  s += "set ylabel 'base z [m]'\nplot " + s_file + " using 't_s':'base_z' with lines title 'z (estimate)'\n";
  for (int l = 1; l < label; ++l) s += "unset label " + std::to_string(l) + "\n";

  s += "set ylabel 'velocity [m/s]'\nplot " + s_file +
       " using 't_s':'base_vx_h' with lines lc rgb '#1f77b4' title 'vx estimate', '' using 't_s':'base_vy_h' "
       "with lines lc rgb '#2ca02c' title 'vy estimate'";
  if (in.have_request) {
    s += ", " + quoted(in.request) +
         " using 't_s':'vx' with steps lw 2 lc rgb '#d62728' title 'vx command', '' using 't_s':'vy' with steps "
         "lw 2 dt 2 lc rgb '#9467bd' title 'vy command'";
  }
  s += "\nset ylabel 'yaw rate [rad/s]'\nplot " + s_file + " using 't_s':'base_wz_w' with lines title 'estimate'";
  if (in.have_request) s += ", " + quoted(in.request) + " using 't_s':'yaw_rate' with steps lw 2 title 'command'";
  s += "\n";

  // One panel per leg: the joints whose index falls in it (3 per leg on the ANYmal class).
  const std::size_t per_leg = std::max<std::size_t>(1, (in.joints.size() + 3) / 4);
  for (std::size_t leg = 0; leg < 4; ++leg) {
    s += "set ylabel '" + (leg < in.feet.size() ? in.feet[leg] : std::to_string(leg)) + " torque [Nm]'\n";
    std::string plots;
    for (std::size_t j = leg * per_leg; j < std::min(in.joints.size(), (leg + 1) * per_leg); ++j) {
      plots += std::string(plots.empty() ? "plot " + s_file : ", ''") + " using 't_s':'tau_" + in.joints[j] +
               "' with lines title '" + in.joints[j] + "'";
    }
    s += plots.empty() ? empty_panel("no joints of this leg in robot_state_t") : plots + "\n";
  }

  // Contacts: foot f at f*1.5 + contact, the estimator solid, the controller's plan dashed.
  s += "set ylabel 'contact'\nset ytics (";
  for (std::size_t f = 0; f < in.feet.size(); ++f) {
    s += (f ? ", '" : "'") + in.feet[f] + "' " + std::to_string(1.5 * static_cast<double>(f) + 0.5);
  }
  s += ")\nplot [][-0.25:" + std::to_string(1.5 * static_cast<double>(in.feet.size())) + "] ";
  for (std::size_t f = 0; f < in.feet.size(); ++f) {
    const std::string off = std::to_string(1.5 * static_cast<double>(f));
    s += std::string(f ? ", " : "") + s_file + " using 't_s':(column('contact_" + in.feet[f] + "') + " + off +
         ") with steps lc " + std::to_string(f + 1) + " title '" + in.feet[f] + (f == 0 ? " estimator'" : "'");
    if (in.have_status) {
      s += ", " + quoted(in.status) + " using 't_s':(column('plan_" + in.feet[f] + "') * 0.8 + " + off +
           ") with steps dt 2 lc " + std::to_string(f + 1) + (f == 0 ? " title 'plan (dashed)'" : " notitle");
    }
  }
  s += "\nunset ytics\nset ytics\n";
  if (in.have_timing) {
    s += "set ylabel 'loop timing [us]'\nplot " + quoted(in.timing) +
         " using 't_s':'wakeup_latency_p99_us' with linespoints title 'wake-up latency p99', "
         "'' using 't_s':'tick_duration_p99_us' with linespoints title 'tick duration p99', "
         "'' using 't_s':'wakeup_latency_max_us' with linespoints title 'wake-up latency max'\n";
  }
  return s + "unset multiplot\n";
}

/// Runs gnuplot on `script`; returns its exit status (127: could not be started).
int run_gnuplot(const fs::path& gnuplot, const fs::path& script) {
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

/// First pass: names, the period and the robot's clock. Throws LogFormatError.
Scan scan(const fs::path& log) {
  Scan s;
  LogReader reader(log);
  while (const LogEvent* e = reader.next()) {
    ++s.events;
    if (e->channel == ch::kRobotInfo) {
      robot_info_t info{};
      if (legd::msgs::try_decode(e->data.data(), e->data.size(), info)) {
        s.joint_names = info.joint_names;
        for (std::size_t f = 0; f < 4; ++f) {
          const auto label = plot::joint_labels({info.foot_names[f]}, 1).front();
          if (label != "0") s.foot_names[f] = label;
        }
      }
    } else if (e->channel == ch::kTiming) {
      loop_timing_t timing{};
      if (legd::msgs::try_decode(e->data.data(), e->data.size(), timing) && timing.period_target_us > 0) {
        s.period_s = 1e-6 * static_cast<double>(timing.period_target_us);
      }
    } else if (e->channel == ch::kState) {
      robot_state_t state{};
      if (legd::msgs::try_decode(e->data.data(), e->data.size(), state)) s.clock.emplace_back(state.utime, state.tick);
    }
  }
  std::stable_sort(s.clock.begin(), s.clock.end());
  return s;
}

int run(int argc, char** argv) {
  std::string dir_text;
  std::string log_text;
  bool no_png = false;
  double rate_hz = 0.0;
  CLI::App app;
  legd::cli::setup(app, "legd-plot",
                   "Reads an LCM log (lcm-logger's format) and writes CSV files of what it holds, then, if "
                   "gnuplot is on PATH, a PNG over robot time (tick x period): base height, commanded and "
                   "estimated velocity, the joint torques one panel per leg with the joints' names, the feet's "
                   "contacts and loop timing, the daemon's mode phases shaded behind them. Prints FIGURE lines "
                   "of what it read. The files are DIR/STEM.state.csv, STEM.command.csv, STEM.status.csv, "
                   "STEM.request.csv, STEM.timing.csv, STEM.png (STEM.gnuplot its script), STEM the log's name "
                   "without its extension. A truncated or corrupt log is an error that names the event and its "
                   "offset. tools/lcm/README.md.",
                   "  0  done (also without gnuplot: no PNG then)\n"
                   "  1  the log is unreadable, truncated or corrupt, an output cannot be written, or gnuplot "
                   "failed\n"
                   "  2  usage error\n");
  app.add_option("--output-dir", dir_text, "where the files go (default: the log's directory)")->type_name("DIR");
  app.add_option("--rate", rate_hz,
                 "the daemon's loop rate, for robot time (default: the logged loop_timing_t's, else 400)")
      ->type_name("HZ")
      ->check(legd::cli::real(1.0, 100'000.0));
  app.add_flag("--no-png", no_png, "CSV only, do not run gnuplot");
  app.add_option("LOG", log_text, "the LCM log file")->required()->check(legd::cli::existing_file());
  if (const auto status = legd::cli::parse(app, argc, argv)) return *status;
  const fs::path log_path = log_text;

  const Scan sc = scan(log_path);
  if (sc.events == 0) {
    throw std::runtime_error("no LCM events in " + log_path.string() + " (an empty log)");
  }
  const double period = rate_hz > 0.0 ? 1.0 / rate_hz : sc.period_s.value_or(1.0 / 400.0);
  const auto robot_time = [period](std::int64_t tick) { return static_cast<double>(tick) * period; };
  // A request's robot time: the tick of the last state sampled at or before it.
  const auto tick_at = [&](std::int64_t utime) -> double {
    if (sc.clock.empty()) return 0.0;
    auto it = std::upper_bound(sc.clock.begin(), sc.clock.end(), std::pair{utime, INT64_MAX});
    if (it == sc.clock.begin()) return robot_time(sc.clock.front().second);
    return robot_time(std::prev(it)->second);
  };

  const fs::path dir = dir_text.empty() ? log_path.parent_path() : fs::path(dir_text);
  if (!dir.empty()) fs::create_directories(dir);
  const fs::path prefix = dir / log_path.stem();
  const auto with_suffix = [&](const char* suffix) { return fs::path(prefix.string() + suffix); };

  std::vector<std::string> joints;
  CsvTable<robot_state_t> states(
      "state", with_suffix(".state.csv"),
      [&](const robot_state_t& m) {
        joints = plot::joint_labels(sc.joint_names, m.num_joints);
        return plot::state_columns(joints, sc.foot_names);
      },
      [&](const robot_state_t& m) { return robot_time(m.tick); });
  CsvTable<joint_command_t> commands(
      "command", with_suffix(".command.csv"),
      [&](const joint_command_t& m) { return plot::command_columns(plot::joint_labels(sc.joint_names, m.num_joints)); },
      [&](const joint_command_t& m) { return robot_time(m.tick); });
  CsvTable<controller_status_t> statuses(
      "status", with_suffix(".status.csv"), [&](const controller_status_t&) { return plot::status_columns(sc.foot_names); },
      [&](const controller_status_t& m) { return robot_time(m.tick); });
  CsvTable<loop_timing_t> timings(
      "timing", with_suffix(".timing.csv"), [](const loop_timing_t&) { return plot::timing_columns(); },
      [&](const loop_timing_t& m) { return robot_time(static_cast<std::int64_t>(m.first_tick)); });

  // Requests (legd-ctl, teleop): a velocity holds until the next request or the daemon's
  // command timeout, after which it is zero (a row of zeros marks the drop).
  const fs::path request_path = with_suffix(".request.csv");
  std::ofstream requests(request_path);
  if (!requests) throw std::runtime_error("cannot write " + request_path.string());
  requests << "t_s,utime_us,requested_mode,vx,vy,yaw_rate\n";
  long long request_rows = 0;
  std::optional<std::pair<double, std::int64_t>> last_request;  // robot time, utime

  std::vector<Phase> phases;
  std::map<std::int8_t, double> mode_seconds;
  long long failures = 0;
  LogReader reader(log_path);
  while (const LogEvent* event = reader.next()) {
    bool ok = true;
    if (event->channel == ch::kState) {
      robot_state_t m{};
      ok = legd::msgs::try_decode(event->data.data(), event->data.size(), m);
      if (ok) {
        const double t = robot_time(m.tick);
        if (phases.empty() || phases.back().mode != m.daemon_mode) {
          if (!phases.empty()) phases.back().to_s = t;
          phases.push_back({t, t, m.daemon_mode});
        }
        phases.back().to_s = t;
        ok = states.add(*event);
      }
    } else if (event->channel == ch::kCommand) {
      ok = commands.add(*event);
    } else if (event->channel == ch::kStatus) {
      ok = statuses.add(*event);
    } else if (event->channel == ch::kTiming) {
      ok = timings.add(*event);
    } else if (event->channel == ch::kMode) {
      mode_command_t m{};
      ok = legd::msgs::try_decode(event->data.data(), event->data.size(), m);
      if (ok) {
        const double t = tick_at(m.utime);
        if (last_request && 1e-6 * static_cast<double>(m.utime - last_request->second) > kCommandTimeoutS) {
          // The daemon's timeout runs on its clock (utime): the zero goes in at the robot
          // time of that instant, which a lock-step run (robot time slower than the clock)
          // puts well before last + timeout.
          const auto timeout_utime = last_request->second + static_cast<std::int64_t>(kCommandTimeoutS * 1e6);
          char row[128];
          std::snprintf(row, sizeof row, "%.6f,%lld,,0,0,0\n", tick_at(timeout_utime),
                        static_cast<long long>(timeout_utime));
          requests << row;
        }
        const bool walking = m.requested_mode == mode_command_t::MODE_CONTROL;
        char row[160];
        std::snprintf(row, sizeof row, "%.6f,%lld,%d,%.9g,%.9g,%.9g\n", t, static_cast<long long>(m.utime),
                      static_cast<int>(m.requested_mode), walking ? m.vx : 0.0, walking ? m.vy : 0.0,
                      walking ? m.yaw_rate : 0.0);
        requests << row;
        ++request_rows;
        last_request = std::pair{t, m.utime};
      }
    }
    failures += ok ? 0 : 1;
  }
  if (last_request) {
    requests << std::to_string(last_request->first + kCommandTimeoutS) << ","
             << last_request->second + static_cast<std::int64_t>(kCommandTimeoutS * 1e6) << ",,0,0,0\n";
  }
  requests.close();
  if (requests.fail()) throw std::runtime_error("cannot write " + request_path.string());
  states.finish();
  commands.finish();
  statuses.finish();
  timings.finish();
  for (std::size_t i = 0; i < phases.size(); ++i) {
    // A phase lasts until the next one starts.
    if (i + 1 < phases.size()) phases[i].to_s = phases[i + 1].from_s;
    mode_seconds[phases[i].mode] += phases[i].to_s - phases[i].from_s;
  }

  std::printf("FIGURE log.events %lld count\n", static_cast<long long>(sc.events));
  states.print_figures();
  commands.print_figures();
  statuses.print_figures();
  timings.print_figures();
  std::printf("FIGURE log.request.messages %lld count\n", request_rows);
  std::printf("FIGURE log.decode_failures %lld count\n", failures);
  std::printf("FIGURE log.period %.6f s\n", period);
  if (!phases.empty()) {
    std::printf("FIGURE log.robot_time %.3f s\n", phases.back().to_s - phases.front().from_s);
  }
  for (const auto& [mode, seconds] : mode_seconds) {
    std::printf("FIGURE log.mode.%s %.3f s\n", mode_name(mode).c_str(), seconds);
  }
  std::printf("legd-plot: wrote %s, %s, %s, %s, %s\n", states.path().c_str(), commands.path().c_str(),
              statuses.path().c_str(), request_path.c_str(), timings.path().c_str());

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
  PlotInput in;
  in.png = with_suffix(".png");
  in.state = states.path();
  in.status = statuses.path();
  in.request = request_path;
  in.timing = timings.path();
  in.joints = joints;
  in.feet = sc.foot_names;
  in.phases = phases;
  in.have_status = statuses.rows() > 0;
  in.have_request = request_rows > 0;
  in.have_timing = timings.rows() > 0;
  const auto script = with_suffix(".gnuplot");
  {
    std::ofstream out(script);
    out << gnuplot_script(in);
    if (!out) throw std::runtime_error("cannot write " + script.string());
  }
  std::fflush(stdout);
  const int status = run_gnuplot(*gnuplot, script);
  if (status != 0) {
    std::fprintf(stderr, "legd-plot: gnuplot %s failed (status %d)\n", script.c_str(), status);
    return legd::cli::kExitFailure;
  }
  std::printf("legd-plot: wrote %s\n", in.png.c_str());
  return legd::cli::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  return legd::cli::run("legd-plot", [&] { return run(argc, argv); });
}
