// legd: the daemon. Reads the drives and the IMU over SocketCAN, runs the controller
// plugin in a fixed-rate loop on absolute CLOCK_MONOTONIC deadlines, sends the torques
// back and streams telemetry over LCM (docs/daemon.md, "The program").
//
//   legd [--config FILE] [--plugin FILE] [--plugin-config FILE]
//        [--iface-prefix PREFIX | --iface BUS=IFACE ...] [--duration S] [--ticks N]
//        [--requests FILE] [--lockstep MS] [--development-run] [--journal] [--allow-root]
//
// (docs/cli.md: the options, help, version and exit statuses all programs share.)
//
// --lockstep MS paces the loop by the robot instead of the clock: each tick waits for
// every reply (at most MS milliseconds), then the next tick starts at once. For the
// simulated robot where the machine cannot keep a real-time loop (inside user-mode
// Linux a system call costs ~50 us and wake-ups are milliseconds late): the tick's code
// is the same, the controller's clock is still the tick, nothing else changes. Never
// on a robot: its figures say nothing about real-time behaviour.
//
// SIGHUP (systemctl reload legd) reloads the controller: the same plugin file and YAML,
// read again, loaded and configured on the main thread, switched in by the real-time
// thread at a tick boundary where the robot stands (DaemonCore::offer_controller); a
// reload that fails (bad YAML, another parameter table, a plugin file replaced since it
// was loaded) leaves the running controller alone and says why, in the log and on
// LEGD_EVENT (docs/daemon.md, "Reloading the controller").
//
// Stops on SIGINT/SIGTERM: DAMPING for 0.1 s, then exit (the drives' own watchdogs take
// over from there). Prints the run's figures (FIGURE lines) on exit. Exit status 0 after
// a clean stop, 1 on a start-up error (the message names the file, key or field), 2 on
// bad usage.
#include <poll.h>
#include <sys/stat.h>
#include <unistd.h>
#include <pthread.h>
#include <systemd/sd-daemon.h>

#include <legd_msgs/event_t.hpp>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <exception>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "legd/common/cli.hpp"
#include "legd/common/paths.hpp"
#include "legd/common/logging.hpp"
#include "legd/config/config.hpp"
#include "legd/controller/loader.hpp"
#include "legd/daemon/app/daemon.hpp"
#include "legd/daemon/app/lcm_bridge.hpp"
#include "legd/daemon/app/loop_watchdog.hpp"
#include "legd/daemon/app/request_script.hpp"
#include "legd/daemon/histogram.hpp"
#include "legd/daemon/loop_clock.hpp"
#include "legd/daemon/rt_setup.hpp"
#include "legd/drivers/bus_budget.hpp"
#include "legd/drivers/robot_interface.hpp"
#include "legd/drivers/socket_can_bus.hpp"
#include "legd/dynamics/urdf.hpp"

namespace {

std::atomic<bool> g_stop{false};
std::atomic<bool> g_reload{false};
extern "C" void on_signal(int) { g_stop.store(true); }
extern "C" void on_reload(int) { g_reload.store(true); }

// Identity of a plugin file, to tell a rebuilt one: the dynamic loader hands out the
// copy already loaded for a path (the running instance keeps it loaded), not the new build.
struct FileId {
  dev_t dev = 0;
  ino_t ino = 0;
  std::int64_t mtime_ns = 0;
  bool known = false;
  bool operator==(const FileId&) const = default;
};
FileId file_id(const std::string& path) {
  struct stat st{};
  if (path.find('/') == std::string::npos || ::stat(path.c_str(), &st) != 0) return {};
  return {st.st_dev, st.st_ino, static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1'000'000'000 + st.st_mtim.tv_nsec,
          true};
}

struct Options {
  std::string config = legd::paths::default_config().string();
  std::string plugin;
  std::string plugin_config;
  std::string iface_prefix;
  std::vector<std::string> ifaces;
  double duration = 0.0;
  bool development_run = false;
  bool journal = false;
  double lockstep_ms = 0.0;
  std::string requests;
  std::uint64_t ticks = 0;
  bool allow_root = false;
};

struct RunStats {
  legd::daemon::LatencyHistogram latency;   // wake-up minus deadline [ns]
  legd::daemon::LatencyHistogram duration;  // SYNC to commands sent (wake-up to end of tick) [ns]
  legd::daemon::LatencyHistogram period;    // wake-up to wake-up [ns]
  std::uint64_t overruns = 0;
  std::uint64_t missed = 0;
  std::uint64_t incomplete = 0;  // ticks that hit the reply deadline
};

// Flushes and stops the async logger (spdlog::shutdown) on a thread of its own; false
// if that did not finish within `limit` (stderr not read): the caller then _Exits.
bool drain_log(std::chrono::milliseconds limit) {
  auto done = std::make_shared<std::atomic<bool>>(false);
  std::thread([done] {
    spdlog::shutdown();
    done->store(true);
  }).detach();
  const auto end = std::chrono::steady_clock::now() + limit;
  while (!done->load() && std::chrono::steady_clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return done->load();
}

void figure(const char* name, double value, const char* unit) {
  std::printf("FIGURE %s %.6g %s\n", name, value, unit);
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app;
  legd::cli::setup(app, "legd",
                   "The 400 Hz whole-body control daemon: reads the drives and the IMU over SocketCAN, runs the "
                   "controller plugin on absolute deadlines, sends the commands back and streams telemetry over "
                   "LCM. SIGHUP reloads the controller; SIGINT/SIGTERM damp the robot for 0.1 s and stop. "
                   "docs/daemon.md.",
                   "  0  stopped cleanly (after a signal, --duration or --ticks)\n"
                   "  1  start-up failed (the file, key or field and the reason on stderr; run as root\n"
                   "     without --allow-root)\n"
                   "  2  usage error\n");
  legd::cli::add_config(app, o.config);
  app.add_option("--plugin", o.plugin, "controller plugin: a path or a bare name searched in the plugin "
                                       "directories (overrides controller.plugin)")
      ->type_name("FILE");
  app.add_option("--plugin-config", o.plugin_config, "the plugin's YAML (overrides controller.config)")
      ->type_name("FILE")
      ->check(legd::cli::existing_file());
  legd::cli::add_iface_prefix(app, o.iface_prefix);
  legd::cli::add_iface(app, o.ifaces);
  legd::cli::add_duration(app, o.duration, "stop after S seconds (default: at SIGINT/SIGTERM)");
  legd::cli::add_ticks(app, o.ticks, "stop after N ticks");
  app.add_option("--requests", o.requests, "scripted operator requests by tick (docs/daemon.md)")
      ->type_name("FILE")
      ->check(legd::cli::existing_file());
  app.add_option("--lockstep", o.lockstep_ms,
                 "pace by the (simulated) robot: wait up to MS ms for every reply, no clock; never on a robot")
      ->type_name("MS")
      ->check(legd::cli::positive(60'000));
  app.add_flag("--development-run", o.development_run,
               "arm the drives even if the real-time set-up fails (as loop.development_run)");
  app.add_flag("--journal", o.journal, "log for systemd's journal (no timestamps)");
  app.add_flag("--allow-root", o.allow_root,
               "run as root (refused otherwise: the service runs as user legd with CAP_SYS_NICE, CAP_IPC_LOCK "
               "and an rtprio limit); for test machines and user-mode Linux, never on a robot");
  if (const auto status = legd::cli::parse(app, argc, argv)) return *status;

  using namespace legd;
  if (::geteuid() == 0 && !o.allow_root) {
    std::fprintf(stderr,
                 "legd: error: refusing to run as root: a daemon that commands motors runs as its own user "
                 "(systemd/legd.service: User=legd with CAP_SYS_NICE, CAP_IPC_LOCK); --allow-root overrides\n");
    return 1;
  }
  try {
    config::Config cfg = config::load_config(o.config);
    // A configuration whose buses cannot carry a tick is refused before anything moves.
    (void)drivers::check_bus_budget(cfg);
    init_logging("legd", cfg.logging.level, o.journal, /*async=*/true);  // never waits on stderr
    auto log = logger("legd");
    if (!o.plugin.empty()) cfg.controller.plugin = o.plugin;
    if (!o.plugin_config.empty()) cfg.controller.config = o.plugin_config;
    // A bare plugin name is looked for in the plugin directories (docs/plugin-api.md).
    cfg.controller.plugin = paths::resolve_plugin(cfg.controller.plugin);
    const bool development = cfg.loop.development_run || o.development_run;

    // Buses: config names, interfaces from the config or the command line.
    std::map<std::string, std::string> iface;
    for (std::size_t i = 0; i < cfg.can.buses.size(); ++i) {
      iface[cfg.can.buses[i].name] =
          o.iface_prefix.empty() ? cfg.can.buses[i].interface : o.iface_prefix + std::to_string(i);
    }
    for (const auto& [bus, name] : legd::cli::iface_pairs(o.ifaces)) {
      if (iface.count(bus) == 0) {
        throw legd::cli::UsageError("--iface " + bus + "=" + name + ": " + o.config + " has no bus " + bus);
      }
      iface[bus] = name;
    }
    std::vector<drivers::SocketCanBus> buses;
    buses.reserve(cfg.can.buses.size());
    for (const auto& b : cfg.can.buses) {
      drivers::SocketCanOptions so;
      so.fd = b.fd;
      so.error_frames = true;  // bus-off, error-passive, controller overflow: docs/daemon.md
      buses.emplace_back(iface.at(b.name), so);
    }
    std::vector<drivers::CanBus*> bus_ptrs;
    for (auto& b : buses) bus_ptrs.push_back(&b);
    drivers::RobotInterface robot(cfg, bus_ptrs);
    std::vector<pollfd> fds;
    for (const auto& b : buses) fds.push_back(pollfd{b.native_handle(), POLLIN, 0});

    const dynamics::Model model = dynamics::model_from_urdf_file(cfg.robot.urdf.string());
    const legd_robot_info info = daemon::robot_info_from(cfg);
    const FileId plugin_file = file_id(cfg.controller.plugin.string());
    auto ctrl = controller::make_controller(cfg.controller.plugin, cfg.controller.config, info);
    log->info("controller {} {} from {}", ctrl->plugin().name(), ctrl->plugin().version(),
              cfg.controller.plugin.string());

    // Lock step: timing inside user-mode Linux says nothing, the plugin's budget is the wait.
    daemon::CoreOptions core_options;
    if (o.lockstep_ms > 0.0) {
      core_options.plugin_budget_us = static_cast<std::int64_t>(o.lockstep_ms * 1000.0);
    }
    daemon::DaemonCore core(cfg, robot, model, std::move(ctrl), core_options);
    daemon::RequestScript script;
    if (!o.requests.empty()) {
      script = daemon::RequestScript::load(o.requests);
      log->info("{} scripted requests from {}", script.size(), o.requests);
    }
    daemon::LcmBridge bridge(core, cfg);

    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    std::signal(SIGHUP, on_reload);

    RunStats stats;
    std::atomic<bool> rt_ready{false};
    std::atomic<std::uint64_t> loop_progress{0};  // +1 per finished tick: the watchdog's only input
    std::string rt_report;
    bool armed = false;
    daemon::MonotonicClock clock;
    const std::int64_t reply_deadline_ns = std::chrono::nanoseconds(cfg.loop.reply_deadline).count();
    const auto rate = static_cast<std::uint64_t>(cfg.loop.rate_hz);

    std::thread rt([&] {
      const daemon::RtSetupResult r = daemon::setup_realtime(daemon::rt_options_from(cfg.loop));
      rt_report = r.describe();
      armed = r.may_arm(development);
      core.set_armed(armed);
      core.start_plugin_worker();  // this thread's CPUs, one priority below it
      daemon::PeriodicLoop loop(clock, cfg.loop.period());
      rt_ready.store(true);
      std::uint64_t next_window = rate;
      std::uint64_t stop_tick = 0;
      bool stopping = false;
      std::int64_t last_wake = 0;
      const bool lockstep = o.lockstep_ms > 0.0;
      const auto lockstep_wait_ns = static_cast<std::int64_t>(o.lockstep_ms * 1e6);
      std::uint64_t lockstep_tick = 0;
      if (!lockstep) loop.start();
      for (;;) {
        daemon::LoopTick t;
        if (lockstep) {
          t.tick = lockstep_tick++;
          t.wake_ns = clock.now_ns();
          t.deadline_ns = t.wake_ns;
        } else {
          t = loop.wait();
        }
        core.begin_tick(t, t.wake_ns / 1000);
        const std::int64_t deadline = lockstep ? t.wake_ns + lockstep_wait_ns : t.deadline_ns + reply_deadline_ns;
        // Gather replies until all are in or the deadline: ppoll on the buses' sockets
        // sleeps until a frame arrives (the loop's one other blocking call, bounded by
        // the deadline; busy polling would starve the simulated robot on one core).
        for (;;) {
          core.collect();
          if (core.replies_complete()) break;
          const std::int64_t left = deadline - clock.now_ns();
          if (left <= 0) {
            ++stats.incomplete;
            break;
          }
          const timespec ts{static_cast<time_t>(left / 1'000'000'000), static_cast<long>(left % 1'000'000'000)};
          (void)::ppoll(fds.data(), fds.size(), &ts, nullptr);
        }
        core.set_scripted(script.requests_at(t.tick));
        core.end_tick(t, lockstep ? 0 : loop.consecutive_overruns());
        if (!lockstep && loop.finish_tick()) ++stats.overruns;
        stats.latency.record(t.latency_ns);
        stats.duration.record(clock.now_ns() - t.wake_ns);
        loop_progress.fetch_add(1, std::memory_order_relaxed);
        if (last_wake != 0) stats.period.record(t.wake_ns - last_wake);
        last_wake = t.wake_ns;
        if (!lockstep && t.tick >= next_window) {
          (void)core.timing().try_push(loop.take_window());
          next_window = t.tick + rate;
        }
        if (o.ticks != 0 && t.tick + 1 >= o.ticks) g_stop.store(true);
        if (!stopping && g_stop.load(std::memory_order_relaxed)) {
          stopping = true;
          core.request_damping();  // refused in IDLE and ESTOP, which is what we want
          stop_tick = t.tick + rate / 10;
        }
        if (stopping && t.tick >= stop_tick) break;
      }
      stats.missed = loop.missed_periods();
    });
    while (!rt_ready.load()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    for (const auto& line : {rt_report}) log->info("real-time set-up:\n{}", line);
    if (!armed) {
      log->error("real-time set-up incomplete and not a development run: the drives stay off "
                 "(every request but IDLE is refused)");
    }
    bridge.start();
    daemon::LoopWatchdog watchdog(loop_progress);
    if (watchdog.start()) log->info("systemd watchdog: WATCHDOG=1 every {} ms while the loop ticks",
                                    watchdog.interval().count() / 1000);
    sd_notify(0, "READY=1");
    log->info("running at {} Hz on {} buses; LCM {}", cfg.loop.rate_hz, buses.size(), cfg.lcm.url);

    // A reload, on this thread: load and configure, check, offer; the real-time thread
    // switches; the replaced instance comes back here to be destroyed.
    auto reload = [&] {
      const std::string what = cfg.controller.plugin.string() + " with " + cfg.controller.config.string();
      auto refuse = [&](const std::string& why) {
        log->error("reload of {} refused, the running controller stays: {}", what, why);
        bridge.post_event(legd_msgs::event_t::SEVERITY_ERROR, 601, "daemon/controller",
                          "reload refused, the running controller stays: " + why);
      };
      if (core.switch_in_flight()) return refuse("the previous reload has not been switched in yet");
      if (file_id(cfg.controller.plugin.string()) != plugin_file) {
        return refuse(cfg.controller.plugin.string() +
                      " has changed on disk since legd loaded it (a new build): the loaded copy stays "
                      "in use while it runs, so restart legd to run the new build");
      }
      try {
        auto next = controller::make_controller(cfg.controller.plugin, cfg.controller.config, info);
        const std::string name = next->plugin().name() + " " + next->plugin().version();
        if (!core.offer_controller(next)) return refuse("a switch is in flight");
        log->info("reload: {} configured from {}; switching at the next tick boundary where the robot stands",
                  name, cfg.controller.config.string());
        bridge.post_event(legd_msgs::event_t::SEVERITY_INFO, 600, "daemon/controller",
                          "reload: " + name + " configured from " + cfg.controller.config.string() +
                              ", switching where the robot stands");
      } catch (const std::exception& e) {
        refuse(e.what());
      }
    };

    const auto start = std::chrono::steady_clock::now();
    while (!g_stop.load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      if (g_reload.exchange(false)) {
        sd_notify(0, "RELOADING=1");
        reload();
        sd_notify(0, "READY=1");
      }
      if (core.switch_in_flight()) {
        if (auto old = core.take_retired(); old || !core.switch_in_flight()) {
          bridge.set_controller_name(core.controller_name());
          log->info("controller {} switched in; the replaced instance destroyed", core.controller_name());
        }  // `old` is destroyed here, off the real-time thread
      }
      if (o.duration > 0.0 &&
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >= o.duration) {
        g_stop.store(true);
      }
    }
    sd_notify(0, "STOPPING=1");
    rt.join();
    watchdog.stop();
    bridge.stop();

    const daemon::RunTotals& tot = core.totals();
    const double ct = static_cast<double>(std::max<std::uint64_t>(tot.control_ticks, 1));
    figure("daemon.lockstep", o.lockstep_ms > 0.0 ? 1.0 : 0.0, "bool");
    figure("daemon.ticks", static_cast<double>(tot.ticks), "count");
    figure("daemon.control_ticks", static_cast<double>(tot.control_ticks), "count");
    figure("daemon.overruns", static_cast<double>(stats.overruns), "count");
    figure("daemon.missed_periods", static_cast<double>(stats.missed), "count");
    figure("daemon.replies_incomplete_ticks", static_cast<double>(stats.incomplete), "count");
    figure("daemon.period.p50", stats.period.percentile(0.50) * 1e-3, "us");
    figure("daemon.period.p99", stats.period.percentile(0.99) * 1e-3, "us");
    figure("daemon.wakeup_latency.p50", stats.latency.percentile(0.50) * 1e-3, "us");
    figure("daemon.wakeup_latency.p99", stats.latency.percentile(0.99) * 1e-3, "us");
    figure("daemon.wakeup_latency.p999", stats.latency.percentile(0.999) * 1e-3, "us");
    figure("daemon.tick_duration.p50", stats.duration.percentile(0.50) * 1e-3, "us");
    figure("daemon.tick_duration.p99", stats.duration.percentile(0.99) * 1e-3, "us");
    figure("daemon.tick_duration.p999", stats.duration.percentile(0.999) * 1e-3, "us");
    figure("daemon.torso_position_error_rms", std::sqrt(tot.torso_position_error_sq / ct) * 1e3, "mm");
    figure("daemon.torso_height_error_rms", std::sqrt(tot.torso_height_error_sq / ct) * 1e3, "mm");
    for (std::size_t k = 0; k < drivers::kRejectReasonCount; ++k) {
      const auto reason = static_cast<drivers::RejectReason>(k);
      const std::string name = std::string("daemon.replies_rejected.") + drivers::to_string(reason);
      figure(name.c_str(), static_cast<double>(robot.rejected_total(reason)), "count");
    }
    figure("daemon.replies_missing", static_cast<double>(tot.replies_missing), "count");
    for (std::size_t b = 0; b < buses.size(); ++b) {
      const drivers::BusCounters& c = buses[b].counters();
      const std::string p = "daemon.can." + cfg.can.buses[b].name + ".";
      for (const auto& [name, v] : {std::pair{"tx_dropped", c.tx_dropped}, std::pair{"tx_no_buffer", c.tx_no_buffer},
                                    std::pair{"rx_overflow", c.rx_overflow}, std::pair{"rx_error_frames", c.rx_error_frames},
                                    std::pair{"bus_off", c.bus_off}, std::pair{"error_passive", c.error_passive}}) {
        figure((p + name).c_str(), static_cast<double>(v), "count");
      }
    }
    figure("daemon.command_frames_not_sent", static_cast<double>(tot.command_frames_not_sent), "count");
    figure("daemon.plugin_failures", static_cast<double>(tot.plugin_failures), "count");
    figure("daemon.validation_failures", static_cast<double>(tot.validation_failures), "count");
    figure("daemon.telemetry_dropped", static_cast<double>(tot.telemetry_dropped), "count");
    figure("daemon.lcm_published", static_cast<double>(bridge.counters().published.load()), "count");
    figure("daemon.requests_refused", static_cast<double>(bridge.counters().requests_refused.load()), "count");
    figure("daemon.controller_switches", static_cast<double>(tot.controller_switches), "count");
    figure("daemon.plugin_overruns", static_cast<double>(tot.plugin_overruns), "count");
    figure("daemon.plugin_crashes", static_cast<double>(tot.plugin_crashes), "count");
    figure("daemon.plugin_throws", static_cast<double>(tot.plugin_throws), "count");
    figure("daemon.watchdog_pets", static_cast<double>(watchdog.pets()), "count");
    std::fflush(stdout);
    if (core.plugin_unusable()) {
      // A crashed or hung plugin cannot be destroyed (its worker may be in its code):
      // end here, without destructors or unloading. The drives were damped to the end.
      std::fprintf(stderr, "legd: stopped in %s; the controller plugin %s: exiting without destroying it\n",
                   daemon::state_name(core.safety().state()),
                   core.plugin_runner().crash_signal() != 0 ? "crashed" : "did not return from a call");
      std::fflush(stderr);
      std::_Exit(1);
    }
    log->info("stopped in {} after {} ticks", daemon::state_name(core.safety().state()), tot.ticks);
    // The log's queue drains on its own thread; an unread stderr must not keep a stopping
    // daemon alive past systemd's TimeoutStopSec: give it a second.
    if (!drain_log(std::chrono::seconds(1))) std::_Exit(0);
    return 0;
  } catch (const legd::cli::UsageError& e) {
    std::fprintf(stderr, "legd: error: %s\nRun with --help for more information.\n", e.what());
    return legd::cli::kExitUsage;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "legd: error: %s\n", e.what());
    return legd::cli::kExitFailure;
  }
}
