// legd-spy: live view of the legd LCM channels. Per channel: message rate, count,
// bytes, decode failures and a one-line summary of the latest message that decoded.
// Every message is decoded from raw bytes with legd::msgs::try_decode, so a malformed
// one is counted, never fatal. Usage: tools/lcm/README.md, or legd-spy --help.

#include "legd/common/cli.hpp"
#include "legd/lcm_tools/cli.hpp"
#include "legd/lcm_tools/clock.hpp"
#include "legd/lcm_tools/messages.hpp"
#include "legd/lcm_tools/progress.hpp"
#include "legd/lcm_tools/session.hpp"

#include <legd/lcm/decode.hpp>
#include <legd/lcm/defaults.hpp>
#include <legd_msgs/loop_timing_t.hpp>
#include <legd_msgs/robot_state_t.hpp>

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <deque>
#include <iostream>
#include <map>
#include <sstream>
#include <string>

namespace {

using namespace legd::lcm_tools;

constexpr double kRateWindowS = 5.0;  // rate = arrivals in the last 5 s / 5 s (or run time)

struct ChannelStats {
  long long count = 0;
  long long bytes = 0;
  long long failures = 0;
  std::deque<double> recent;  // arrival times within the rate window
  std::string latest = "(nothing decoded yet)";
};

class Spy {
 public:
  Spy(std::string print_channel, double start_s)
      : print_channel_(std::move(print_channel)), start_s_(start_s) {}

  /// Counts and decodes one message; dumps it if it is on the --print channel.
  /// Returns whether it counts towards --count: any message, or with --print one of that
  /// channel that decoded (so `--print CHANNEL --once` shows one whole message).
  bool on_message(const lcm::ReceiveBuffer& buffer, const std::string& channel) {
    const double now = monotonic_s();
    ChannelStats& stats = channels_[channel];
    ++stats.count;
    stats.bytes += buffer.data_size;
    stats.recent.push_back(now);
    const auto size = static_cast<std::size_t>(buffer.data_size);
    const DecodedSummary decoded = summarize_message(channel, buffer.data, size);
    if (decoded.ok) {
      stats.latest = decoded.summary;
    } else {
      ++stats.failures;
    }
    if (print_channel_.empty()) return true;
    if (channel != print_channel_) return false;
    const bool printed = print_message(std::cout, channel, buffer.data, size);
    std::cout << std::flush;
    return printed;
  }

  /// The table, one row per channel seen, the latest summary cut to `width` (0: whole).
  std::string table(double now, std::size_t width) {
    std::ostringstream out;
    char line[256];
    std::snprintf(line, sizeof line, "%-18s %9s %9s %11s %6s  %s\n", "CHANNEL", "RATE[Hz]", "COUNT",
                  "BYTES", "FAIL", "LATEST");
    out << line;
    const double window = std::clamp(now - start_s_, 1e-3, kRateWindowS);
    for (auto& [name, stats] : channels_) {
      while (!stats.recent.empty() && stats.recent.front() < now - kRateWindowS) {
        stats.recent.pop_front();
      }
      std::snprintf(line, sizeof line, "%-18s %9.1f %9lld %11lld %6lld  ", name.c_str(),
                    static_cast<double>(stats.recent.size()) / window, stats.count, stats.bytes,
                    stats.failures);
      std::string row = line + stats.latest;
      if (width > 0 && row.size() > width) row.resize(width);
      out << row << '\n';
    }
    if (channels_.empty()) out << "(no messages)\n";
    return out.str();
  }

 private:
  std::string print_channel_;
  double start_s_;
  std::map<std::string, ChannelStats> channels_;
};

std::size_t terminal_width() {
  winsize size{};
  if (ioctl(STDOUT_FILENO, TIOCGWINSZ, &size) == 0 && size.ws_col > 0) return size.ws_col;
  return 0;
}

int run(int argc, char** argv) {
  std::string url = legd::msgs::kUrl;
  std::string channel = legd::msgs::channel::kAllRegex;
  std::string print_channel;
  bool once = false;
  std::uint64_t count = 0;
  double duration = 0.0;
  double interval = 1.0;
  double progress = 0.0;
  CLI::App app;
  legd::cli::setup(app, "legd-spy",
                   "Live view of the legd LCM channels: per channel the message rate, count, bytes, decode "
                   "failures and a summary of the latest message that decoded. Every message is decoded from "
                   "raw bytes, so a malformed one is counted, never fatal. tools/lcm/README.md.",
                   "  0  done (SIGINT/SIGTERM, --duration, or --once/--count reached)\n"
                   "  1  --once/--count not reached within --duration, or LCM failed\n"
                   "  2  usage error\n");
  legd::cli::add_lcm_url(app, url);
  app.add_option("--channel", channel, "channels to watch, an LCM regex (default " + channel + ")")
      ->type_name("REGEX");
  app.add_option("--print", print_channel, "dump every message on CHANNEL field by field")->type_name("CHANNEL");
  auto* once_flag = app.add_flag("--once", once, "stop after the first message (--print: the first decoded)");
  legd::cli::add_count(app, count, "stop after N messages (--print: N decoded on CHANNEL)")
      ->excludes(once_flag);
  legd::cli::add_duration(app, duration, "stop after S seconds");
  app.add_option("--interval", interval, "refresh the view every S seconds (default 1)")
      ->type_name("S")
      ->check(legd::cli::positive());
  auto* progress_option =
      app.add_option("--progress", progress,
                     "instead of the table, one line every S seconds: robot time, the daemon's mode, the base's "
                     "x and how far it moved since CONTROL began, ticks per second")
          ->type_name("S")
          ->check(legd::cli::positive());
  app.get_option("--print")->excludes(progress_option);
  legd::cli::add_footer(app, "Examples",
                        "  legd-spy --channel 'LEGD_(STATE|TIMING)'\n\n"
                        "  legd-spy --print LEGD_EVENT\n\n"
                        "  legd-spy --progress 5\n");
  if (const auto status = legd::cli::parse(app, argc, argv)) return *status;
  if (once) count = 1;

  stop_on_signals();
  const auto lcm = open_lcm(url);
  const double start = monotonic_s();
  Spy spy(print_channel, start);
  ProgressMeter meter;
  std::uint64_t counted = 0;
  RawSubscription subscription(*lcm, channel, [&](const lcm::ReceiveBuffer& buffer, const std::string& name) {
    counted += spy.on_message(buffer, name) ? 1 : 0;
    if (progress <= 0.0) return;
    if (name == legd::msgs::channel::kState) {
      legd_msgs::robot_state_t state{};
      if (legd::msgs::try_decode(buffer.data, buffer.data_size, state)) meter.on_state(state);
    } else if (name == legd::msgs::channel::kTiming) {
      legd_msgs::loop_timing_t timing{};
      if (legd::msgs::try_decode(buffer.data, buffer.data_size, timing)) meter.on_timing(timing);
    }
  });
  if (progress > 0.0) interval = progress;

  // The live view: redrawn in place on a terminal, one block per interval otherwise;
  // none while --print dumps messages; a line per interval with --progress. The final
  // table always ends the output.
  const bool live = print_channel.empty() && progress <= 0.0;
  const auto progress_line = [&] {
    if (const auto text = meter.line(monotonic_s())) std::cout << *text << '\n' << std::flush;
  };
  const bool terminal = isatty(STDOUT_FILENO) == 1;
  const double end = duration > 0.0 ? start + duration : start + 1e12;
  bool reached = false;
  while (!stop_requested() && monotonic_s() < end) {
    const double slice_end = std::min(end, monotonic_s() + interval);
    reached = handle_until(*lcm, slice_end, [&] { return count > 0 && counted >= count; });
    if (reached) break;
    if (progress > 0.0 && !stop_requested() && monotonic_s() < end) progress_line();
    if (live && !stop_requested() && monotonic_s() < end) {
      const double now = monotonic_s();
      if (terminal) std::cout << "\033[H\033[2J";
      std::printf("legd-spy  %s  t=%.1f s\n", channel.c_str(), now - start);
      std::cout << spy.table(now, terminal ? terminal_width() : 0) << (terminal ? "" : "\n")
                << std::flush;
    }
  }
  if (progress > 0.0) progress_line();
  if (!live) std::cout << '\n';
  std::cout << spy.table(monotonic_s(), 0) << std::flush;
  if (count > 0 && !reached) {
    std::fprintf(stderr, "legd-spy: %llu of %llu messages within the time allowed\n",
                 static_cast<unsigned long long>(counted),
                 static_cast<unsigned long long>(count));
    return legd::cli::kExitFailure;
  }
  return legd::cli::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  return legd::cli::run("legd-spy", [&] { return run(argc, argv); });
}
