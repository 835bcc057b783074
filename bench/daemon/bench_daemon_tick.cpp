// bench_daemon_tick: the daemon's whole tick with the controller in the loop, on the host
// (issue 6: not inside user-mode Linux), over the in-memory bus pair with the simulated
// robot answering in the same thread (tests/daemon/app/sim_harness.hpp).
//
//   1. Tick time: from SYNC sent to commands sent (DaemonCore::begin_tick, then collect and
//      end_tick; the simulated robot's physics in between is not the daemon's and is not
//      counted), per tick, while standing and while walking in CONTROL with impedance_qp
//      and the estimator: p50, p99, p99.9 over every tick.
//   2. Period jitter: the same ticks driven by PeriodicLoop at the configured rate on
//      CLOCK_MONOTONIC, simulated robot included in the tick: wake-up latency and period
//      p50, p99, p99.9, overruns.
// Both after setup_realtime (SCHED_FIFO etc. as far as it can), as legd's RT thread; part
// 1 walks once more with the plugin called inline (no worker) for the hand-off's cost.
//
//   bench_daemon_tick [SECONDS [PLUGIN_YAML]]
//     SECONDS: of walking in part 1, and of part 2 (default 20); PLUGIN_YAML: the
//     controller's configuration (default: controller.config of config/legd.yaml)
// Prints `FIGURE daemon.tick.<phase>.<stat> <x> us` and `FIGURE daemon.loop.<stat> <x> us`.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "legd/daemon/histogram.hpp"
#include "legd/daemon/loop_clock.hpp"
#include "legd/daemon/rt_setup.hpp"
#include "sim_harness.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double us(Clock::duration d) { return std::chrono::duration<double, std::micro>(d).count(); }

void figures(const char* name, std::vector<double> v) {
  if (v.empty()) return;
  std::sort(v.begin(), v.end());
  auto q = [&](double p) { return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())))]; };
  std::printf("FIGURE daemon.tick.%s.p50 %.2f us\n", name, q(0.50));
  std::printf("FIGURE daemon.tick.%s.p99 %.2f us\n", name, q(0.99));
  std::printf("FIGURE daemon.tick.%s.p999 %.2f us\n", name, q(0.999));
  std::printf("# %s: %zu ticks, max %.2f us\n", name, v.size(), v.back());
}

// One tick with the daemon's part timed; returns its microseconds.
double timed_tick(legd::testing::DaemonSim& d, std::uint64_t tick) {
  legd::daemon::LoopTick t;
  t.tick = tick;
  const auto t0 = Clock::now();
  d.core().begin_tick(t, static_cast<std::int64_t>(tick) * 2500);
  const auto t1 = Clock::now();
  d.sim().serve();
  const auto t2 = Clock::now();
  d.core().collect();
  d.core().end_tick(t, 0);
  const auto t3 = Clock::now();
  d.drain();
  return us(t1 - t0) + us(t3 - t2);
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 20.0;
  using namespace legd;
  const config::Config cfg = config::load_config(LEGD_BENCH_SOURCE_DIR "/config/legd.yaml");
  const std::string plugin = LEGD_BENCH_IMPEDANCE_QP;
  const std::string plugin_cfg = argc > 2 ? std::string(argv[2]) : cfg.controller.config.string();
  const auto ticks_of = [&](double s) { return static_cast<std::uint64_t>(s * cfg.loop.rate_hz); };

  // The real-time set-up first, as legd's RT thread does it, so that the plugin workers
  // (made by the DaemonSims below) are what they are in legd: SCHED_FIFO one priority
  // below this thread, on its CPU (docs/daemon.md, "Plugin containment").
  const daemon::RtSetupResult rt = daemon::setup_realtime(daemon::rt_options_from(cfg.loop));
  std::printf("# real-time set-up:\n%s\n", rt.describe().c_str());

  // ---- 1. tick time ----
  testing::DaemonSim d(cfg, plugin, plugin_cfg);
  std::uint64_t tick = 1;
  for (; tick < 40; ++tick) timed_tick(d, tick);
  d.request(daemon::Request::kDamping);
  timed_tick(d, tick++);
  d.request(daemon::Request::kStandUp);
  std::vector<double> standup, stand, walk, other;
  for (std::uint64_t k = 0; k < ticks_of(cfg.daemon.stand_up_duration + 0.5); ++k) standup.push_back(timed_tick(d, tick++));
  if (d.core().safety().state() != daemon::State::kControl) {
    std::fprintf(stderr, "bench_daemon_tick: the robot did not reach CONTROL\n");
    return 1;
  }
  for (std::uint64_t k = 0; k < ticks_of(2.0); ++k) stand.push_back(timed_tick(d, tick++));
  for (std::uint64_t k = 0; k < ticks_of(seconds); ++k) {
    if (k % 20 == 0) d.request(daemon::Request::kControl, 0.1, 0.0, 0.0);
    walk.push_back(timed_tick(d, tick++));
  }
  const bool walked = d.core().safety().state() == daemon::State::kControl;
  figures("stand_up", standup);
  figures("stand", stand);
  figures("walk", walk);
  // The same walk with the plugin called on this thread (no PluginRunner worker, no
  // containment): the worker's hand-off cost is the difference, in the same run.
  {
    testing::DaemonSim di(cfg, plugin, plugin_cfg, true, {10'000'000, 0}, /*worker=*/false);
    std::uint64_t ti = 1;
    for (; ti < 40; ++ti) timed_tick(di, ti);
    di.request(daemon::Request::kDamping);
    timed_tick(di, ti++);
    di.request(daemon::Request::kStandUp);
    for (std::uint64_t k = 0; k < ticks_of(cfg.daemon.stand_up_duration + 0.5); ++k) timed_tick(di, ti++);
    std::vector<double> walk_inline;
    for (std::uint64_t k = 0; k < ticks_of(seconds); ++k) {
      if (k % 20 == 0) di.request(daemon::Request::kControl, 0.1, 0.0, 0.0);
      walk_inline.push_back(timed_tick(di, ti++));
    }
    figures("walk_inline", walk_inline);
  }
  std::printf("# walk ended in %s after %.1f s; controller update (host_update_time_us) inside the tick\n",
              daemon::state_name(d.core().safety().state()), seconds);
  if (!walked) return 1;

  // ---- 2. period jitter on the real clock ----
  testing::DaemonSim d2(cfg, plugin, plugin_cfg);
  daemon::MonotonicClock clock;
  daemon::PeriodicLoop loop(clock, cfg.loop.period());
  daemon::LatencyHistogram latency, period, duration;
  loop.start();
  std::int64_t last_wake = 0;
  std::uint64_t overruns = 0;
  const std::uint64_t total = ticks_of(cfg.daemon.stand_up_duration + 1.0 + seconds);
  for (std::uint64_t k = 0; k < total; ++k) {
    const daemon::LoopTick t = loop.wait();
    if (k == 40) d2.request(daemon::Request::kDamping);
    if (k == 41) d2.request(daemon::Request::kStandUp);
    if (k > ticks_of(cfg.daemon.stand_up_duration + 1.0) && k % 20 == 0) d2.request(daemon::Request::kControl, 0.1, 0.0, 0.0);
    d2.core().begin_tick(t, t.wake_ns / 1000);
    d2.sim().serve();
    d2.core().collect();
    d2.core().end_tick(t, loop.consecutive_overruns());
    d2.drain();
    overruns += loop.finish_tick() ? 1 : 0;
    latency.record(t.latency_ns);
    duration.record(clock.now_ns() - t.wake_ns);
    if (last_wake != 0) period.record(t.wake_ns - last_wake);
    last_wake = t.wake_ns;
  }
  auto p = [](const daemon::LatencyHistogram& h, double q) { return static_cast<double>(h.percentile(q)) * 1e-3; };
  std::printf("FIGURE daemon.loop.wakeup_latency.p50 %.1f us\n", p(latency, 0.5));
  std::printf("FIGURE daemon.loop.wakeup_latency.p99 %.1f us\n", p(latency, 0.99));
  std::printf("FIGURE daemon.loop.wakeup_latency.p999 %.1f us\n", p(latency, 0.999));
  std::printf("FIGURE daemon.loop.period.p50 %.1f us\n", p(period, 0.5));
  std::printf("FIGURE daemon.loop.period.p99 %.1f us\n", p(period, 0.99));
  std::printf("FIGURE daemon.loop.period.p999 %.1f us\n", p(period, 0.999));
  std::printf("FIGURE daemon.loop.tick_with_sim.p99 %.1f us\n", p(duration, 0.99));
  std::printf("FIGURE daemon.loop.overruns %llu count\n", static_cast<unsigned long long>(overruns));
  std::printf("FIGURE daemon.loop.missed_periods %llu count\n", static_cast<unsigned long long>(loop.missed_periods()));
  std::printf("# %llu ticks at %d Hz, ended in %s\n", static_cast<unsigned long long>(total), cfg.loop.rate_hz,
              daemon::state_name(d2.core().safety().state()));
  return 0;
}
