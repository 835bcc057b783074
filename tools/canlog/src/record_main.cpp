// legd-can-record: records the traffic of one or more SocketCAN interfaces in candump's
// log format (readable by canplayer, log2asc and legd-can-replay).
//
//   legd-can-record [-o FILE] [--count N] [--duration S] --iface [NAME=]IFACE...
//
// NAME=IFACE writes NAME instead of the interface's name (e.g. can0=vcan0, to log under
// the config's bus names; docs/cli.md). Stops on SIGINT/SIGTERM, after N frames or S seconds,
// then prints "FIGURE canlog.record.frames N". It says "ready" on stderr once listening.
//
// It reads as candump does (legd/canlog/capture.hpp): every frame with the kernel's receive
// timestamp, remote frames, error frames and the FD flags as the kernel delivered them, so
// its log matches `candump -L` of the same traffic line for line.

#include <poll.h>
#include <time.h>

#include <cerrno>
#include <cstring>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>
#include <vector>

#include "cli_common.hpp"
#include "legd/common/cli.hpp"
#include "legd/canlog/log_format.hpp"
#include "legd/canlog/capture.hpp"

using legd::canlog::cli::g_stop;
using legd::canlog::cli::monotonic_s;
using legd::canlog::cli::stop_on_signals;

int main(int argc, char** argv) {
  std::string output;
  std::uint64_t count = 0;
  double seconds = 0.0;
  std::vector<std::string> specs;
  CLI::App app;
  legd::cli::setup(app, "legd-can-record",
                   "Records the frames of SocketCAN interfaces in candump's log format (readable by canplayer, "
                   "log2asc and legd-can-replay). Says 'legd-can-record: ready' on stderr once listening; stops "
                   "on SIGINT/SIGTERM, after --count frames or --duration seconds, then prints "
                   "FIGURE canlog.record.frames N. docs/simulation.md, \"Record and replay\".");
  app.add_option("-o,--output", output, "the log file to write (default stdout)")->type_name("FILE");
  legd::cli::add_count(app, count, "stop after N frames");
  legd::cli::add_duration(app, seconds, "stop after S seconds");
  app.add_option("--iface", specs,
                 "record interface IFACE under the name NAME (NAME= left out: under its own name); repeatable")
      ->type_name("NAME=IFACE")
      ->required()
      ->check(CLI::Validator(
          [](std::string& text) {
            const auto eq = text.find('=');
            if (text.empty() || eq == 0 || (eq != std::string::npos && eq + 1 == text.size()) ||
                (eq != std::string::npos && text.find('=', eq + 1) != std::string::npos)) {
              return "'" + text + "' is not NAME=IFACE or IFACE";
            }
            return std::string();
          },
          ""));
  legd::cli::add_footer(app, "Example", "  legd-can-record -o run.log --iface can0=vcan0 --iface can1=vcan1\n");
  if (const auto status = legd::cli::parse(app, argc, argv)) return *status;
  std::vector<legd::canlog::Capture::Source> sources;
  for (const std::string& spec : specs) {
    const auto eq = spec.find('=');
    sources.push_back(eq == std::string::npos ? legd::canlog::Capture::Source{spec, spec}
                                              : legd::canlog::Capture::Source{spec.substr(eq + 1), spec.substr(0, eq)});
  }

  try {
    std::FILE* out = stdout;
    if (!output.empty()) {
      out = std::fopen(output.c_str(), "w");
      if (out == nullptr) throw std::runtime_error("cannot write " + output + ": " + std::strerror(errno));
    }
    legd::canlog::Capture capture(sources);
    stop_on_signals();
    std::fprintf(stderr, "legd-can-record: ready\n");
    std::fflush(stderr);

    const double end_time = seconds > 0.0 ? monotonic_s() + seconds : 0.0;
    std::uint64_t frames = 0;
    std::vector<legd::canlog::LogRecord> records;
    while (!g_stop.load() && (count == 0 || frames < count)) {
      if (end_time > 0.0 && monotonic_s() >= end_time) break;
      records.clear();
      (void)capture.read(50, records);
      for (const auto& record : records) {
        if (count != 0 && frames >= count) break;
        std::fprintf(out, "%s\n", legd::canlog::format_record(record).c_str());
        ++frames;
      }
      std::fflush(out);  // a line per frame as it comes, as candump -L does
    }
    if (std::ferror(out) != 0) throw std::runtime_error("cannot write " + (output.empty() ? "stdout" : output));
    if (out != stdout) std::fclose(out);
    std::fprintf(output.empty() ? stderr : stdout, "FIGURE canlog.record.frames %llu count\n",
                 static_cast<unsigned long long>(frames));
    for (std::size_t b = 0; b < sources.size(); ++b) {
      if (capture.dropped(b) > 0) {
        std::fprintf(stderr, "legd-can-record: %s: %llu frames lost (receive queue full)\n",
                     sources[b].interface.c_str(), static_cast<unsigned long long>(capture.dropped(b)));
      }
    }
    if (capture.unstamped() > 0) {
      std::fprintf(stderr, "legd-can-record: %llu frames came without a kernel timestamp (stamped on reading)\n",
                   static_cast<unsigned long long>(capture.unstamped()));
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "legd-can-record: error: %s\n", e.what());
    return legd::cli::kExitFailure;
  }
}
