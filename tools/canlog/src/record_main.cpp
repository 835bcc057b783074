// legd-can-record: records the traffic of one or more SocketCAN interfaces in candump's
// log format (readable by canplayer, log2asc and legd-can-replay).
//
//   legd-can-record [-o FILE] [--count N] [--seconds S] IFACE[=LOGNAME]...
//
// IFACE=LOGNAME writes LOGNAME instead of the interface's name (e.g. vcan0=can0, to log
// under the config's bus names). Stops on SIGINT/SIGTERM, after N frames or S seconds,
// then prints "FIGURE canlog.record.frames N". It says "ready" on stderr once listening.

#include <poll.h>
#include <time.h>

#include <array>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>
#include <vector>

#include "cli_common.hpp"
#include "legd/canlog/log_format.hpp"
#include "legd/canlog/recorder.hpp"
#include "legd/drivers/socket_can_bus.hpp"

namespace {

[[noreturn]] void usage(const std::string& why) {
  std::fprintf(stderr,
               "legd-can-record: %s\nusage: legd-can-record [-o FILE] [--count N] "
               "[--seconds S] IFACE[=LOGNAME]...\n",
               why.c_str());
  std::exit(2);
}

}  // namespace

using legd::canlog::cli::g_stop;
using legd::canlog::cli::monotonic_s;
using legd::canlog::cli::stop_on_signals;

int main(int argc, char** argv) {
  std::string output;
  unsigned long long count = 0;
  double seconds = 0.0;
  std::vector<std::string> interfaces;
  std::vector<std::string> log_names;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg == "-h" || arg == "--help") usage("help");
    if (arg == "-o" || arg == "--count" || arg == "--seconds") {
      if (i + 1 >= argc) usage(std::string(arg) + " lacks its value");
      const char* value = argv[++i];
      char* end = nullptr;
      if (arg == "-o") output = value;
      else if (arg == "--count") count = std::strtoull(value, &end, 10);
      else seconds = std::strtod(value, &end);
      if (end != nullptr && (end == value || *end != '\0')) usage("not a number: " + std::string(value));
      continue;
    }
    if (!arg.empty() && arg.front() == '-') usage("unknown option " + std::string(arg));
    const std::string spec(arg);
    const auto eq = spec.find('=');
    interfaces.push_back(spec.substr(0, eq));
    log_names.push_back(eq == std::string::npos ? spec : spec.substr(eq + 1));
    if (interfaces.back().empty() || log_names.back().empty()) usage("bad interface " + spec);
  }
  if (interfaces.empty()) usage("no interface");

  try {
    std::FILE* out = stdout;
    if (!output.empty()) {
      out = std::fopen(output.c_str(), "w");
      if (out == nullptr) throw std::runtime_error("cannot write " + output);
    }
    legd::drivers::SocketCanOptions options;
    options.fd = true;
    options.receive_buffer_bytes = 1 << 20;
    std::vector<legd::drivers::SocketCanBus> buses(interfaces.size());
    std::vector<pollfd> fds;
    for (std::size_t b = 0; b < interfaces.size(); ++b) {
      buses[b].open(interfaces[b], options);
      fds.push_back({buses[b].native_handle(), POLLIN, 0});
    }
    stop_on_signals();
    std::fprintf(stderr, "legd-can-record: ready\n");
    std::fflush(stderr);

    const double end_time = seconds > 0.0 ? monotonic_s() + seconds : 0.0;
    unsigned long long frames = 0;
    std::array<legd::drivers::CanFrame, 64> batch;
    legd::canlog::LogRecord record;
    while (!g_stop.load() && (count == 0 || frames < count)) {
      if (end_time > 0.0 && monotonic_s() >= end_time) break;
      if (::poll(fds.data(), fds.size(), 50) <= 0) continue;
      for (std::size_t b = 0; b < buses.size(); ++b) {
        for (;;) {
          const std::size_t n = buses[b].receive(batch);
          for (std::size_t i = 0; i < n && (count == 0 || frames < count); ++i) {
            // Receive time, not the kernel's timestamp: good to the poll's wake-up.
            const std::int64_t t = legd::canlog::wall_clock_us();
            record.sec = t / 1'000'000;
            record.usec = static_cast<std::int32_t>(t % 1'000'000);
            record.interface = log_names[b];
            record.frame = batch[i];
            std::fprintf(out, "%s\n", legd::canlog::format_record(record).c_str());
            ++frames;
          }
          if (n < batch.size()) break;
        }
      }
    }
    std::fflush(out);
    if (out != stdout) std::fclose(out);
    std::fprintf(output.empty() ? stderr : stdout, "FIGURE canlog.record.frames %llu\n", frames);
    for (std::size_t b = 0; b < buses.size(); ++b) {
      if (buses[b].counters().rx_overflow > 0) {
        std::fprintf(stderr, "legd-can-record: %s: %llu frames lost (receive queue full)\n",
                     interfaces[b].c_str(),
                     static_cast<unsigned long long>(buses[b].counters().rx_overflow));
      }
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "legd-can-record: %s\n", e.what());
    return 1;
  }
}
