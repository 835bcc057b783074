// legd-sim: the simulated robot on CAN interfaces (SocketCAN, e.g. vcan0..vcan3), answering
// a host's SYNCs as the real drives and IMU would. docs/simulation.md, "Simulated robot on
// the bus".
//
//   legd-sim [--config config/legd.yaml] [--iface can0=vcan0]... [--iface-prefix vcan]
//            [--seed N] [--start lying|standing] [--free-run] [--ticks N]
//            [--silent JOINT@TICK]...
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
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "legd/config/config.hpp"
#include "legd/drivers/protocol/messages.hpp"
#include "legd/drivers/socket_can_bus.hpp"
#include "legd/sim/sim_robot.hpp"
#include "legd/sim_can/sim_can_robot.hpp"

#ifndef LEGD_SIM_DEFAULT_CONFIG
#define LEGD_SIM_DEFAULT_CONFIG "config/legd.yaml"
#endif

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

struct Options {
  std::string config = LEGD_SIM_DEFAULT_CONFIG;
  std::map<std::string, std::string> iface;  // bus name -> interface
  std::string prefix;                        // bus index i -> prefix + i
  unsigned long long seed = 1;
  bool lying = false;
  bool free_run = false;
  unsigned long long ticks = 0;  // 0: until a signal
  std::vector<std::pair<unsigned long long, unsigned long long>> silent;  // joint, from tick
};

[[noreturn]] void usage(const std::string& why) {
  std::fprintf(stderr,
               "legd-sim: %s\nusage: legd-sim [--config FILE] [--iface BUS=IFACE]... "
               "[--iface-prefix PREFIX] [--seed N] [--start lying|standing] [--free-run] "
               "[--ticks N] [--silent JOINT@TICK]...\n",
               why.c_str());
  std::exit(2);
}

unsigned long long whole(const char* text) {
  char* end = nullptr;
  const unsigned long long v = std::strtoull(text, &end, 10);
  if (end == text || *end != '\0') usage(std::string("not a whole number: ") + text);
  return v;
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg == "-h" || arg == "--help") usage("help");
    if (arg == "--free-run") { o.free_run = true; continue; }
    if (i + 1 >= argc) usage("option " + std::string(arg) + " lacks its value");
    const std::string value = argv[++i];
    if (arg == "--config") o.config = value;
    else if (arg == "--iface") {
      const auto eq = value.find('=');
      if (eq == std::string::npos || eq == 0 || eq + 1 == value.size()) usage("--iface takes BUS=IFACE");
      o.iface[value.substr(0, eq)] = value.substr(eq + 1);
    } else if (arg == "--iface-prefix") o.prefix = value;
    else if (arg == "--seed") o.seed = whole(value.c_str());
    else if (arg == "--ticks") o.ticks = whole(value.c_str());
    else if (arg == "--silent") {
      const auto at = value.find('@');
      if (at == std::string::npos) usage("--silent takes JOINT@TICK, e.g. 5@2000");
      o.silent.emplace_back(whole(value.substr(0, at).c_str()), whole(value.substr(at + 1).c_str()));
    }
    else if (arg == "--start") {
      if (value == "lying") o.lying = true;
      else if (value == "standing") o.lying = false;
      else usage("--start takes lying or standing");
    } else usage("unknown option " + std::string(arg));
  }
  return o;
}

void figure(const char* name, unsigned long long value) {
  std::printf("FIGURE sim_can.%s %llu\n", name, value);
}

int run(const Options& o) {
  const legd::config::Config config = legd::config::load_config(o.config);
  for (const auto& [name, iface] : o.iface) {
    bool known = false;
    for (const auto& bus : config.can.buses) known = known || bus.name == name;
    if (!known) usage("--iface names a bus the config does not have: " + name);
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
    if (auto it = o.iface.find(bus.name); it != o.iface.end()) iface = it->second;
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
    if (joint >= config.num_joints()) usage("--silent: joint " + std::to_string(joint) + " does not exist");
    legd::sim_can::NodeFaults faults;
    faults.silent_from_tick = static_cast<std::uint32_t>(from);
    sim.set_drive_faults(joint, faults);
  }

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::fprintf(stderr, "legd-sim: ready (%s, start %s, seed %llu):%s\n",
               o.free_run ? "free running" : "lock step", o.lying ? "lying" : "standing", o.seed,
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
  const Options options = parse(argc, argv);
  try {
    return run(options);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "legd-sim: %s\n", e.what());
    return 1;
  }
}
