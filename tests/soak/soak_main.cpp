// legd-soak: the daemon's tick and the simulated robot in one process over in-memory
// buses (tests/daemon/app/sim_harness.hpp), faster than real time, with faults injected
// (faults.hpp), a random operator (operator.hpp) and every invariant of check.hpp checked
// on every tick. docs/testing.md, "The soak".
//
//   legd-soak [--ticks N] [--seed S|random] [--plugin FILE] [--plugin-config FILE] [--fault-rate X] [--quiet] [--events]
//
// Seeded and reproducible: the same seed and tick count give the same run. Exit status 0
// when no invariant was violated, the run exercised what it claims (every fault kind,
// CONTROL, stand-ups) and memory stayed flat; 1 otherwise, with the seed and the command
// that reproduces the run; 2 for bad arguments. Ends with FIGURE lines.
#include <unistd.h>

#include <chrono>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "check.hpp"
#include "faults.hpp"
#include "legd/drivers/protocol/messages.hpp"
#include "operator.hpp"
#include "sim_harness.hpp"
#include "sim_test_util.hpp"

namespace {

using namespace legd;

struct Options {
  std::uint64_t ticks = 100'000;
  std::uint64_t seed = 1;
  std::string plugin, plugin_config;
  bool quiet = false;
  bool events = false;  ///< print every event of the run (--events)
  double fault_rate = 1.0;  ///< --fault-rate: scales every fault kind's rate (0: none)
};

[[noreturn]] void usage(const char* why) {
  std::fprintf(stderr,
               "legd-soak: %s\n"
               "usage: legd-soak [--ticks N] [--seed S|random] [--plugin FILE] [--plugin-config FILE] [--fault-rate X] [--quiet] [--events]\n",
               why);
  std::exit(2);
}

Options parse(int argc, char** argv) {
  Options o;
  o.plugin = testing::impedance_qp_plugin();
  o.plugin_config = testing::impedance_qp_config();
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(("missing value for " + a).c_str());
      return argv[++i];
    };
    if (a == "--ticks") {
      const std::string v = value();
      char* end = nullptr;
      const double t = std::strtod(v.c_str(), &end);  // 1e6 is fine
      if (end == v.c_str() || *end != '\0' || !(t >= 1) || t > 1e10) usage("--ticks wants a count >= 1");
      o.ticks = static_cast<std::uint64_t>(t);
    } else if (a == "--seed") {
      const std::string v = value();
      if (v == "random") {
        o.seed = static_cast<std::uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count()) ^
                 static_cast<std::uint64_t>(getpid());
      } else {
        char* end = nullptr;
        o.seed = std::strtoull(v.c_str(), &end, 10);
        if (end == v.c_str() || *end != '\0') usage("--seed wants a number or 'random'");
      }
    } else if (a == "--plugin") {
      o.plugin = value();
    } else if (a == "--plugin-config") {
      o.plugin_config = value();
    } else if (a == "--quiet") {
      o.quiet = true;
    } else if (a == "--events") {
      o.events = true;
    } else if (a == "--fault-rate") {
      const std::string v = value();
      char* end = nullptr;
      o.fault_rate = std::strtod(v.c_str(), &end);
      if (end == v.c_str() || *end != '\0' || !(o.fault_rate >= 0.0) || o.fault_rate > 100.0) {
        usage("--fault-rate wants a factor in [0, 100]");
      }
    } else if (a == "-h" || a == "--help") {
      std::printf("usage: legd-soak [--ticks N] [--seed S|random] [--plugin FILE] [--plugin-config FILE] [--fault-rate X] [--quiet] [--events]\n");
      std::exit(0);
    } else {
      usage(("unknown argument " + a).c_str());
    }
  }
  return o;
}

// Resident set size [bytes] (/proc/self/statm).
std::uint64_t rss_bytes() {
  std::ifstream statm("/proc/self/statm");
  std::uint64_t size = 0, resident = 0;
  statm >> size >> resident;
  return resident * static_cast<std::uint64_t>(sysconf(_SC_PAGESIZE));
}

}  // namespace

int main(int argc, char** argv) {
  const Options opt = parse(argc, argv);
  const config::Config& config = testing::sim_config();
  std::printf("legd-soak: seed %" PRIu64 ", %" PRIu64 " ticks (%.0f s of robot time), plugin %s\n", opt.seed, opt.ticks,
              static_cast<double>(opt.ticks) / config.loop.rate_hz, opt.plugin.c_str());
  std::fflush(stdout);

  // Devices per bus, for the injector.
  std::vector<std::vector<std::uint8_t>> nodes(config.can.buses.size());
  for (std::size_t j = 0; j < config.num_joints(); ++j) nodes[config.can.joints[j].bus].push_back(config.can.joints[j].node_id);
  nodes[config.can.imu.bus].push_back(config.can.imu.node_id);
  soak::FaultInjector injector(nodes, opt.seed, opt.fault_rate);

  std::vector<std::unique_ptr<soak::FaultyBus>> faulty;
  std::vector<soak::FaultyBus*> faulty_ptrs;
  testing::DaemonSim sim(config, opt.plugin, opt.plugin_config, /*lying=*/true, daemon::CoreOptions{10'000'000, 0},
                         /*worker=*/true, [&](drivers::InMemoryBusSet& set) {
    std::vector<drivers::CanBus*> host;
    for (std::size_t b = 0; b < set.host.size(); ++b) {
      faulty.push_back(std::make_unique<soak::FaultyBus>(set.host[b], injector, b));
      faulty_ptrs.push_back(faulty.back().get());
      host.push_back(faulty.back().get());
    }
    return host;
  });
  soak::Checker checker(config, sim.robot_interface(), sim.core(), faulty_ptrs);
  soak::Operator op(config, sim.core(), opt.seed ^ 0x5eed5eed5eedULL, opt.events);

  // Drive status bits: the configured fault bits, and warnings (bits that are not).
  std::vector<std::uint16_t> fault_bits, warning_bits;
  for (int b = 0; b < 8; ++b) {
    const auto bit = static_cast<std::uint16_t>(1U << b);
    if ((config.daemon.fault_status_bits & bit) != 0) {
      fault_bits.push_back(bit);
    } else if (bit == drivers::protocol::drive_status::kPositionLimit || bit == drivers::protocol::drive_status::kSaturated) {
      warning_bits.push_back(bit);
    }
  }
  std::vector<std::uint64_t> bits_until(config.num_joints(), 0);
  std::uint32_t overrun_run = 0, overruns = 0;

  const std::uint64_t warmup = std::min<std::uint64_t>(opt.ticks / 10, 20'000);
  std::uint64_t rss_warm = 0;
  std::array<std::uint64_t, daemon::kStateCount> state_ticks{};
  std::uint64_t stand_ups = 0, total_allocations = 0, robot_resets = 0;
  int failed_activations = 0;  // CONTROL entries the plugin refused in a row
  const auto start = std::chrono::steady_clock::now();

  for (std::uint64_t tick = 1; tick <= opt.ticks; ++tick) {
    injector.plan_tick(tick);
    // Status bits reported by the simulated drives (a fault bit, or a warning bit).
    for (std::size_t j = 0; j < bits_until.size(); ++j) {
      if (bits_until[j] != 0 && tick >= bits_until[j]) {
        sim.sim().set_drive_faults(j, {});
        bits_until[j] = 0;
      }
    }
    for (const soak::FaultKind kind : {soak::FaultKind::kDriveFaultBit, soak::FaultKind::kDriveWarningBit}) {
      const std::vector<std::uint16_t>& bits = kind == soak::FaultKind::kDriveFaultBit ? fault_bits : warning_bits;
      if (bits.empty() || !injector.starts(kind)) continue;
      injector.count(kind);
      const std::size_t j = std::uniform_int_distribution<std::size_t>(0, bits_until.size() - 1)(injector.rng());
      sim_can::NodeFaults f;
      f.status_bits = bits[std::uniform_int_distribution<std::size_t>(0, bits.size() - 1)(injector.rng())];
      sim.sim().set_drive_faults(j, f);
      bits_until[j] = tick + injector.length(kind);
    }
    // A run of overruns as the loop would report it (1, 2, 3, ... in a row).
    if (overrun_run == 0 && injector.starts(soak::FaultKind::kOverruns)) {
      injector.count(soak::FaultKind::kOverruns);
      overrun_run = injector.length(soak::FaultKind::kOverruns);
      overruns = 0;
    }
    if (overrun_run > 0) {
      ++overruns;
      --overrun_run;
    } else {
      overruns = 0;
    }

    const bool clear_estop = op.step(tick);
    const daemon::State before = sim.core().safety().state();
    std::size_t allocations = 0;
    sim.overruns_ = overruns;
    sim.tick(&allocations);
    const std::vector<daemon::EventRecord> events = sim.drain();
    sim.acks().clear();
    if (opt.events) {
      for (const daemon::EventRecord& e : events) {
        std::printf("tick %" PRIu64 ": %s\n", tick, daemon::describe(e).c_str());
        if (e.code == daemon::EventCode::kFaultPluginError) {  // what the plugin was given
          const legd_robot_state& in = sim.core().plugin_input();
          std::printf("  plugin input: base valid %u p_WB (%.3f %.3f %.3f) q_WB (%.3f %.3f %.3f %.3f) joints valid",
                      in.base.valid, in.base.p_WB[0], in.base.p_WB[1], in.base.p_WB[2], in.base.q_WB[0],
                      in.base.q_WB[1], in.base.q_WB[2], in.base.q_WB[3]);
          for (std::size_t j = 0; j < config.num_joints(); ++j) std::printf(" %u", in.joint_valid[j]);
          std::printf("\n");
        }
      }
    }
    checker.check({tick, before, overruns, clear_estop, allocations, events});
    total_allocations += allocations;

    const daemon::State after = sim.core().safety().state();
    ++state_ticks[static_cast<std::size_t>(after)];
    if (before == daemon::State::kStandUp && after == daemon::State::kControl) ++stand_ups;
    // A robot that collapsed on its side does not stand up by joint interpolation, and the
    // controller then (rightly) refuses to start from an invalid estimate. After two such
    // refusals in a row the soak's lab assistant lays it down flat again, while it is
    // damped or off, and the run goes on.
    for (const daemon::EventRecord& e : events) {
      if (e.code == daemon::EventCode::kFaultPluginError && before == daemon::State::kStandUp) ++failed_activations;
    }
    if (after == daemon::State::kControl && sim.core().last_record().controller_ran) failed_activations = 0;
    if (failed_activations >= 2 && (after == daemon::State::kDamping || after == daemon::State::kIdle)) {
      sim.robot().reset(sim.robot().lying_state());
      failed_activations = 0;
      ++robot_resets;
      if (opt.events) std::printf("tick %" PRIu64 ": the robot is laid down flat again\n", tick);
    }
    if (tick == warmup) rss_warm = rss_bytes();
    if (!opt.quiet && tick % 100'000 == 0) {
      std::printf("legd-soak: tick %" PRIu64 ": %" PRIu64 " violations, %" PRIu64 " stand-ups, state %s\n", tick,
                  checker.violations(), stand_ups, daemon::state_name(after));
      std::fflush(stdout);
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::uint64_t rss_end = rss_bytes();
  const double rss_growth = rss_warm > 0 ? 100.0 * (static_cast<double>(rss_end) - static_cast<double>(rss_warm)) /
                                               static_cast<double>(rss_warm)
                                         : 0.0;

  // What the run exercised: a long enough run must have seen every fault kind, CONTROL
  // for a good part of the time and several stand-ups, or it proves little.
  std::vector<std::string> missing;
  const double control_share = static_cast<double>(state_ticks[static_cast<std::size_t>(daemon::State::kControl)]) /
                               static_cast<double>(opt.ticks);
  if (opt.ticks >= 100'000 && opt.fault_rate > 0.0) {
    for (const soak::FaultKindInfo& k : soak::kFaultKinds) {
      if (injector.episodes(k.kind) == 0) missing.push_back(std::string("fault kind ") + k.name);
    }
    if (control_share < 0.2) missing.push_back("20 % of the ticks in CONTROL");
    if (stand_ups < 5) missing.push_back("5 stand-ups");
  }
  const soak::OperatorCounts& oc = op.counts();
  if (oc.bad_accepted != 0) missing.push_back("every bad request refused");

  for (const std::string& v : checker.first()) std::printf("violation: %s\n", v.c_str());
  for (const auto& [name, count] : checker.by_invariant()) {
    std::printf("FIGURE soak.violations.%s %" PRIu64 " count\n", name.c_str(), count);
  }
  std::printf("FIGURE soak.ticks %" PRIu64 " ticks\n", opt.ticks);
  std::printf("FIGURE soak.seed %" PRIu64 " -\n", opt.seed);
  std::printf("FIGURE soak.violations %" PRIu64 " count\n", checker.violations());
  for (std::size_t s = 0; s < daemon::kStateCount; ++s) {
    std::printf("FIGURE soak.state_ticks.%s %" PRIu64 " ticks\n", daemon::state_name(static_cast<daemon::State>(s)),
                state_ticks[s]);
  }
  std::printf("FIGURE soak.stand_ups %" PRIu64 " count\n", stand_ups);
  std::printf("FIGURE soak.robot_resets %" PRIu64 " count\n", robot_resets);
  for (const soak::FaultKindInfo& k : soak::kFaultKinds) {
    std::printf("FIGURE soak.faults.%s %" PRIu64 " episodes\n", k.name, injector.episodes(k.kind));
    if (injector.frames_affected(k.kind) > 0) {
      std::printf("FIGURE soak.frames.%s %" PRIu64 " frames\n", k.name, injector.frames_affected(k.kind));
    }
  }
  std::printf("FIGURE soak.fault_ticks %" PRIu64 " ticks\n", checker.fault_ticks());
  std::printf("FIGURE soak.fault_events %" PRIu64 " count\n", checker.fault_events());
  std::printf("FIGURE soak.plugin_failures %" PRIu64 " count\n", sim.core().totals().plugin_failures);
  std::printf("FIGURE soak.validation_failures %" PRIu64 " count\n", sim.core().totals().validation_failures);
  std::printf("FIGURE soak.commands_checked %" PRIu64 " commands\n", checker.commands_checked());
  std::printf("FIGURE soak.replies_checked %" PRIu64 " replies\n", checker.replies_checked());
  std::printf("FIGURE soak.requests.mode %" PRIu64 " count\n", oc.mode_requests);
  std::printf("FIGURE soak.requests.param_sets %" PRIu64 " count\n", oc.param_sets);
  std::printf("FIGURE soak.requests.bad %" PRIu64 " count\n", oc.bad_requests);
  std::printf("FIGURE soak.requests.refused %" PRIu64 " count\n", oc.refused);
  std::printf("FIGURE soak.walk_segments %" PRIu64 " count\n", oc.walk_segments);
  std::printf("FIGURE soak.allocations %" PRIu64 " count\n", total_allocations);
  std::printf("FIGURE soak.rss_after_warmup %.1f MiB\n", static_cast<double>(rss_warm) / 1048576.0);
  std::printf("FIGURE soak.rss_end %.1f MiB\n", static_cast<double>(rss_end) / 1048576.0);
  std::printf("FIGURE soak.rss_growth %.3f %%\n", rss_growth);
  std::printf("FIGURE soak.seconds %.1f s\n", seconds);
  std::printf("FIGURE soak.ticks_per_second %.0f ticks/s\n", static_cast<double>(opt.ticks) / seconds);
  std::printf("FIGURE soak.real_time_factor %.1f x\n",
              static_cast<double>(opt.ticks) / config.loop.rate_hz / seconds);

  bool ok = checker.violations() == 0 && missing.empty();
  if (rss_growth > 1.0) {
    std::printf("legd-soak: RSS grew %.3f %% after warm-up (limit 1 %%)\n", rss_growth);
    ok = false;
  }
  for (const std::string& m : missing) std::printf("legd-soak: the run did not exercise %s\n", m.c_str());
  if (!ok) {
    std::printf("legd-soak: FAILED with seed %" PRIu64 "; reproduce: legd-soak --seed %" PRIu64 " --ticks %" PRIu64 "\n",
                opt.seed, opt.seed, opt.ticks);
    return 1;
  }
  std::printf("legd-soak: ok (seed %" PRIu64 ")\n", opt.seed);
  return 0;
}
