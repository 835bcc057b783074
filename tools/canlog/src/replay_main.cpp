// legd-can-replay: plays the devices' side of a candump log (legd/canlog/replayer.hpp):
// answers each SYNC a host sends with that tick's recorded replies.
//
//   legd-can-replay [--iface WRITE_IF=LOG_IF]... [--match order|tick] [--exit-when-done]
//                   [--idle-exit S] LOG
//
// --iface maps a log's interface to the one to answer on, as canplayer does (vcan0=can0);
// an interface not mapped is used under its own name. Stops on SIGINT/SIGTERM, when every
// recorded tick has been played (--exit-when-done), or after S seconds without a frame,
// then prints FIGURE lines and exits 0 if the replay was clean (every SYNC matched a
// recorded tick, every recorded tick played), 1 otherwise.

#include <poll.h>
#include <time.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "cli_common.hpp"
#include "legd/canlog/log_format.hpp"
#include "legd/canlog/replayer.hpp"
#include "legd/drivers/socket_can_bus.hpp"

namespace {

[[noreturn]] void usage(const std::string& why) {
  std::fprintf(stderr,
               "legd-can-replay: %s\nusage: legd-can-replay [--iface WRITE_IF=LOG_IF]... "
               "[--match order|tick] [--exit-when-done] [--idle-exit S] LOG\n",
               why.c_str());
  std::exit(2);
}

}  // namespace

using legd::canlog::cli::g_stop;
using legd::canlog::cli::monotonic_s;
using legd::canlog::cli::stop_on_signals;

int main(int argc, char** argv) {
  std::map<std::string, std::string> write_if;  // log interface -> live interface
  legd::canlog::MatchBy match = legd::canlog::MatchBy::kOrder;
  bool exit_when_done = false;
  double idle_exit = 0.0;
  std::string log;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg == "-h" || arg == "--help") usage("help");
    if (arg == "--exit-when-done") { exit_when_done = true; continue; }
    if (arg == "--iface" || arg == "--match" || arg == "--idle-exit") {
      if (i + 1 >= argc) usage(std::string(arg) + " lacks its value");
      const std::string value = argv[++i];
      if (arg == "--iface") {
        const auto eq = value.find('=');
        if (eq == std::string::npos || eq == 0 || eq + 1 == value.size()) usage("--iface takes WRITE_IF=LOG_IF");
        write_if[value.substr(eq + 1)] = value.substr(0, eq);
      } else if (arg == "--match") {
        if (value == "order") match = legd::canlog::MatchBy::kOrder;
        else if (value == "tick") match = legd::canlog::MatchBy::kTick;
        else usage("--match takes order or tick");
      } else {
        char* end = nullptr;
        idle_exit = std::strtod(value.c_str(), &end);
        if (end == value.c_str() || *end != '\0') usage("not a number: " + value);
      }
      continue;
    }
    if (!arg.empty() && arg.front() == '-') usage("unknown option " + std::string(arg));
    if (!log.empty()) usage("more than one log");
    log = std::string(arg);
  }
  if (log.empty()) usage("no log");

  try {
    legd::canlog::ReplayScript script = legd::canlog::make_script(legd::canlog::read_log_file(log));
    legd::drivers::SocketCanOptions options;
    options.fd = true;
    options.receive_buffer_bytes = 1 << 20;
    std::vector<legd::drivers::SocketCanBus> sockets(script.interfaces.size());
    std::vector<legd::drivers::CanBus*> buses;
    std::vector<pollfd> fds;
    std::size_t recorded = 0;
    for (std::size_t b = 0; b < script.interfaces.size(); ++b) {
      const std::string& name = script.interfaces[b];
      const auto it = write_if.find(name);
      sockets[b].open(it == write_if.end() ? name : it->second, options);
      buses.push_back(&sockets[b]);
      fds.push_back({sockets[b].native_handle(), POLLIN, 0});
      recorded += script.ticks[b].size();
    }
    legd::canlog::Replayer replayer(std::move(script), buses, match);
    stop_on_signals();
    std::fprintf(stderr, "legd-can-replay: ready, %zu recorded ticks on %zu interfaces\n", recorded,
                 buses.size());
    std::fflush(stderr);

    double last_frame = monotonic_s();
    while (!g_stop.load() && !(exit_when_done && replayer.done())) {
      if (::poll(fds.data(), fds.size(), 50) > 0) {
        for (std::size_t b = 0; b < fds.size(); ++b) {
          if ((fds[b].revents & POLLIN) != 0) replayer.serve(b);
        }
        last_frame = monotonic_s();
      } else if (idle_exit > 0.0 && monotonic_s() - last_frame >= idle_exit) {
        break;
      }
    }
    const legd::canlog::ReplayReport r = replayer.report();
    std::printf("FIGURE canlog.replay.syncs_answered %llu\n", static_cast<unsigned long long>(r.syncs_answered));
    std::printf("FIGURE canlog.replay.frames_sent %llu\n", static_cast<unsigned long long>(r.frames_sent));
    std::printf("FIGURE canlog.replay.extra_syncs %llu\n", static_cast<unsigned long long>(r.extra_syncs));
    std::printf("FIGURE canlog.replay.tick_mismatches %llu\n", static_cast<unsigned long long>(r.tick_mismatches));
    std::printf("FIGURE canlog.replay.ticks_unplayed %llu\n", static_cast<unsigned long long>(r.ticks_unplayed));
    std::printf("FIGURE canlog.replay.bad_syncs %llu\n", static_cast<unsigned long long>(r.bad_syncs));
    std::fflush(stdout);
    if (!r.clean()) {
      std::fprintf(stderr, "legd-can-replay: mismatch: %llu SYNCs beyond the recording, %llu tick "
                   "mismatches, %llu recorded ticks not asked for, %llu bad SYNCs\n",
                   static_cast<unsigned long long>(r.extra_syncs),
                   static_cast<unsigned long long>(r.tick_mismatches),
                   static_cast<unsigned long long>(r.ticks_unplayed),
                   static_cast<unsigned long long>(r.bad_syncs));
      return 1;
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "legd-can-replay: %s\n", e.what());
    return 1;
  }
}
