// legd-sim: the simulated robot on CAN interfaces (SocketCAN, e.g. vcan0..vcan3), answering
// a host's SYNCs as the real drives and IMU would. docs/simulation.md, "Simulated robot on
// the bus".
//
//   legd-sim [--config FILE] [--iface-prefix PREFIX | --iface BUS=IFACE ...] [--seed N]
//            [--start lying|standing] [--free-run] [--ticks N] [--silent JOINT@TICK]...
//
// (docs/cli.md: the options, help, version and exit statuses all programs share.)
//
// --silent J@T: drive J (joint index, joint order) answers no SYNC of tick T or later
// (its commands are still received): a drive gone silent, for the daemon's fault tests.
//
// Lock step by default: one physics tick per new SYNC tick. --free-run steps the physics
// on its own clock at loop.rate_hz instead and answers SYNCs with the latest sample.
// Stops on SIGINT/SIGTERM (or after --ticks physics ticks) and prints FIGURE lines.

#include <poll.h>
#include <time.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "legd/common/cli.hpp"
#include "legd/common/paths.hpp"
#include "legd/config/config.hpp"
#include "legd/drivers/protocol/messages.hpp"
#include "legd/drivers/socket_can_bus.hpp"
#include "legd/sim/sim_robot.hpp"
#include "legd/sim_can/sim_can_robot.hpp"


namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

struct Options {
  std::string config = legd::paths::default_config().string();
  std::vector<std::string> ifaces;  // BUS=IFACE
  std::string prefix;               // bus index i -> prefix + i
  std::uint64_t seed = 1;
  bool lying = false;
  bool free_run = false;
  std::uint64_t ticks = 0;  // 0: until a signal
  std::vector<std::string> silent_specs;                                // JOINT@TICK
  std::vector<std::pair<unsigned long long, unsigned long long>> silent;  // joint, from tick
};

/// Parses the command line (docs/cli.md); nullopt with `status` set when the program
/// should exit now (help, version, usage error).
std::optional<Options> parse(int argc, char** argv, int& status) {
  Options o;
  CLI::App app;
  legd::cli::setup(app, "legd-sim",
                   "The simulated robot (MuJoCo, series-elastic drives, IMU) on SocketCAN interfaces, "
                   "answering a host's SYNCs as the drives and the IMU would, in lock step with the host's "
                   "ticks. Says 'legd-sim: ready' on stderr once listening; prints FIGURE lines at the end. "
                   "docs/simulation.md.",
                   "  0  stopped (SIGINT/SIGTERM or --ticks)\n"
                   "  1  the config or a socket failed\n"
                   "  2  usage error\n");
  legd::cli::add_config(app, o.config);
  legd::cli::add_iface_prefix(app, o.prefix);
  legd::cli::add_iface(app, o.ifaces);
  app.add_option("--seed", o.seed, "noise seed (default 1)")
      ->type_name("N")
      ->check(legd::cli::whole(0, UINT64_MAX));
  std::string start = "standing";
  app.add_option("--start", start, "start posture (default standing, drives off: it falls)")
      ->type_name("lying|standing")
      ->check(CLI::IsMember({"lying", "standing"}).description(""));
  app.add_flag("--free-run", o.free_run, "step the physics on its own clock at loop.rate_hz, not on SYNCs");
  legd::cli::add_ticks(app, o.ticks, "stop after N physics ticks");
  app.add_option("--silent", o.silent_specs,
                 "drive JOINT (joint order index) answers no SYNC from tick TICK on (repeatable)")
      ->type_name("JOINT@TICK")
      ->check(legd::cli::mapping('@', "JOINT@TICK"));
  if (const auto done = legd::cli::parse(app, argc, argv)) {
    status = *done;
    return std::nullopt;
  }
  o.lying = start == "lying";
  for (const std::string& spec : o.silent_specs) {
    const auto at = spec.find('@');
    try {
      o.silent.emplace_back(legd::cli::parse_whole(spec.substr(0, at), 0, 1023),
                            legd::cli::parse_whole(spec.substr(at + 1), 0, UINT32_MAX));
    } catch (const std::invalid_argument& e) {
      throw legd::cli::UsageError("--silent " + spec + ": " + e.what());
    }
  }
  return o;
}

void figure(const char* name, unsigned long long value) {
  std::printf("FIGURE sim_can.%s %llu\n", name, value);
}

int run(const Options& o) {
  const legd::config::Config config = legd::config::load_config(o.config);
  const auto ifaces = legd::cli::iface_pairs(o.ifaces);
  for (const auto& [name, iface] : ifaces) {
    bool known = false;
    for (const auto& bus : config.can.buses) known = known || bus.name == name;
    if (!known) {
      throw legd::cli::UsageError("--iface " + name + "=" + iface + ": " + o.config + " has no bus " + name);
    }
  }
  legd::sim::SimConfig sim_config = legd::sim::sim_config_from(config);
  sim_config.seed = o.seed;
  legd::sim::SimRobot robot(sim_config);
  robot.reset(o.lying ? robot.lying_state() : robot.standing_state());

  legd::drivers::SocketCanOptions socket_options;
  socket_options.fd = true;
  socket_options.receive_buffer_bytes = 1 << 20;
  std::vector<legd::drivers::SocketCanBus> sockets(config.can.buses.size());
  std::vector<legd::drivers::CanBus*> buses;
  std::vector<pollfd> fds;
  std::string names;
  for (std::size_t b = 0; b < config.can.buses.size(); ++b) {
    const auto& bus = config.can.buses[b];
    std::string iface = bus.interface;
    if (!o.prefix.empty()) iface = o.prefix + std::to_string(b);
    for (const auto& [name, given] : ifaces) {
      if (name == bus.name) iface = given;
    }
    sockets[b].open(iface, socket_options);
    buses.push_back(&sockets[b]);
    fds.push_back({sockets[b].native_handle(), POLLIN, 0});
    names += " " + bus.name + "=" + iface;
  }
  legd::sim_can::SimCanOptions sim_options;
  sim_options.max_ticks = o.ticks;
  legd::sim_can::SimCanRobot sim(config, robot, buses, sim_options);
  sim.set_lock_step(!o.free_run);
  for (const auto& [joint, from] : o.silent) {
    if (joint >= config.num_joints()) {
      throw legd::cli::UsageError("--silent: joint " + std::to_string(joint) + " does not exist");
    }
    legd::sim_can::NodeFaults faults;
    faults.silent_from_tick = static_cast<std::uint32_t>(from);
    sim.set_drive_faults(joint, faults);
  }

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::fprintf(stderr, "legd-sim: ready (%s, start %s, seed %llu):%s\n",
               o.free_run ? "free running" : "lock step", o.lying ? "lying" : "standing", static_cast<unsigned long long>(o.seed),
               names.c_str());
  std::fflush(stderr);

  const long long period_ns = config.loop.period().count();
  timespec next{};
  clock_gettime(CLOCK_MONOTONIC, &next);
  const auto ns_until = [&](const timespec& t) {
    timespec now{};
    clock_gettime(CLOCK_MONOTONIC, &now);
    return (t.tv_sec - now.tv_sec) * 1'000'000'000LL + (t.tv_nsec - now.tv_nsec);
  };
  // With --ticks: after the last tick, serve what is still coming for it (the other
  // buses' SYNCs, the last commands) until a SYNC of a further tick or 200 ms of quiet.
  bool quiet = false;
  const auto finished = [&] {
    return o.ticks != 0 && sim.counters().ticks >= o.ticks &&
           (sim.counters().syncs_ignored > 0 || quiet);
  };
  while (!g_stop.load() && !finished()) {
    int timeout_ms = 100;
    if (o.free_run) {
      const long long left = ns_until(next);
      if (left <= 0) {
        sim.advance();
        next.tv_nsec += period_ns;
        while (next.tv_nsec >= 1'000'000'000L) { next.tv_nsec -= 1'000'000'000L; ++next.tv_sec; }
        continue;
      }
      timeout_ms = static_cast<int>(left / 1'000'000);
    }
    if (o.ticks != 0 && sim.counters().ticks >= o.ticks) timeout_ms = 200;
    if (::poll(fds.data(), fds.size(), timeout_ms) > 0) {
      sim.serve();
    } else if (o.ticks != 0 && sim.counters().ticks >= o.ticks) {
      quiet = true;
    }
  }

  namespace protocol = legd::drivers::protocol;
  const auto& c = sim.counters();
  figure("ticks", c.ticks);
  figure("syncs_served", c.syncs_served);
  figure("replies_sent", c.replies_sent);
  figure("commands_applied", c.drives.applied);
  figure("commands_rejected.stale_counter", c.drives.stale);
  figure("commands_rejected.not_armed", c.drives.not_armed);
  figure("commands_rejected.bad_checksum", c.drives.rejected(protocol::DecodeStatus::kBadChecksum));
  figure("commands_rejected.wrong_length", c.drives.rejected(protocol::DecodeStatus::kWrongLength));
  figure("commands_rejected.wrong_format", c.drives.rejected(protocol::DecodeStatus::kWrongFormat));
  figure("commands_rejected.unknown_mode", c.drives.rejected(protocol::DecodeStatus::kUnknownMode));
  figure("commands_rejected.reserved_not_zero", c.drives.rejected(protocol::DecodeStatus::kReservedNotZero));
  figure("commands_rejected.unknown_id", c.unknown_id);
  figure("bad_syncs", c.bad_syncs);
  figure("syncs_ignored", c.syncs_ignored);
  std::fflush(stdout);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return legd::cli::run("legd-sim", [&] {
    int status = 0;
    const auto options = parse(argc, argv, status);
    return options ? run(*options) : status;
  });
}
