// legd-can-replay: plays the devices' side of a candump log (legd/canlog/replayer.hpp):
// answers each SYNC a host sends with that tick's recorded replies.
//
//   legd-can-replay [--iface NAME=IFACE]... [--match order|tick] [--exit-when-done]
//                   [--idle-exit S] LOG
//
// --iface can0=vcan0 answers what the log has on can0 on vcan0 (legd's order, docs/cli.md;
// canplayer's assignments are the other way round); a name not mapped is used as is.
// Stops on SIGINT/SIGTERM, when every recorded tick has been played (--exit-when-done), or after S seconds without a frame,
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
#include "legd/common/cli.hpp"
#include "legd/canlog/log_format.hpp"
#include "legd/canlog/replayer.hpp"
#include "legd/drivers/socket_can_bus.hpp"

using legd::canlog::cli::g_stop;
using legd::canlog::cli::monotonic_s;
using legd::canlog::cli::stop_on_signals;

int main(int argc, char** argv) {
  std::vector<std::string> ifaces;
  std::string match_name = "order";
  bool exit_when_done = false;
  double idle_exit = 0.0;
  std::string log;
  CLI::App app;
  legd::cli::setup(app, "legd-can-replay",
                   "Plays the devices' side of a candump log: answers each SYNC a host sends with that tick's "
                   "recorded replies, byte for byte. Says 'legd-can-replay: ready' on stderr; stops on "
                   "SIGINT/SIGTERM, when every recorded tick was played (--exit-when-done) or after --idle-exit "
                   "seconds without a frame; prints FIGURE lines. docs/simulation.md, \"Record and replay\".",
                   "  0  the replay was clean (every SYNC matched a recorded tick, every tick played)\n"
                   "  1  it was not (the mismatch on stderr), or the log or a socket failed\n"
                   "  2  usage error\n");
  legd::cli::add_iface(app, ifaces,
                       "answer the log's interface NAME on SocketCAN interface IFACE, e.g. can0=vcan0 (repeatable; "
                       "a name not given is used as the interface)");
  app.add_option("--match", match_name, "which recorded tick answers a SYNC: the n-th (order, default) or the "
                                        "one with the same tick number (tick)")
      ->type_name("order|tick")
      ->check(CLI::IsMember({"order", "tick"}).description(""));
  app.add_flag("--exit-when-done", exit_when_done, "stop once every recorded tick was played");
  app.add_option("--idle-exit", idle_exit, "stop after S seconds without a frame")
      ->type_name("S")
      ->check(legd::cli::positive());
  app.add_option("LOG", log, "the candump log (candump -l / -L, legd-can-record)")
      ->required()
      ->check(legd::cli::existing_file());
  if (const auto status = legd::cli::parse(app, argc, argv)) return *status;
  const legd::canlog::MatchBy match =
      match_name == "tick" ? legd::canlog::MatchBy::kTick : legd::canlog::MatchBy::kOrder;
  std::map<std::string, std::string> write_if;  // log interface -> live interface
  try {
    for (const auto& [name, iface] : legd::cli::iface_pairs(ifaces)) write_if[name] = iface;
  } catch (const legd::cli::UsageError& e) {
    std::fprintf(stderr, "legd-can-replay: error: %s\nRun with --help for more information.\n", e.what());
    return legd::cli::kExitUsage;
  }

  try {
    legd::canlog::ReplayScript script = legd::canlog::make_script(legd::canlog::read_log_file(log));
    const std::size_t remote_frames = script.remote_frames;
    const std::size_t error_frames = script.error_frames;
    if (remote_frames + error_frames > 0) {
      std::fprintf(stderr, "legd-can-replay: %zu remote and %zu error frames in %s are not replayed\n",
                   remote_frames, error_frames, log.c_str());
    }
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
    std::printf("FIGURE canlog.replay.syncs_answered %llu count\n", static_cast<unsigned long long>(r.syncs_answered));
    std::printf("FIGURE canlog.replay.frames_sent %llu count\n", static_cast<unsigned long long>(r.frames_sent));
    std::printf("FIGURE canlog.replay.extra_syncs %llu count\n", static_cast<unsigned long long>(r.extra_syncs));
    std::printf("FIGURE canlog.replay.tick_mismatches %llu count\n", static_cast<unsigned long long>(r.tick_mismatches));
    std::printf("FIGURE canlog.replay.ticks_unplayed %llu count\n", static_cast<unsigned long long>(r.ticks_unplayed));
    std::printf("FIGURE canlog.replay.bad_syncs %llu count\n", static_cast<unsigned long long>(r.bad_syncs));
    std::printf("FIGURE canlog.replay.remote_frames_skipped %zu count\n", remote_frames);
    std::printf("FIGURE canlog.replay.error_frames_skipped %zu count\n", error_frames);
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
    std::fprintf(stderr, "legd-can-replay: error: %s\n", e.what());
    return legd::cli::kExitFailure;
  }
}
