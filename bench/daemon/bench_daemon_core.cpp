// Per-tick cost of the daemon core's real-time parts, on the host:
//
//   validator:  OutputValidator::validate of a valid 12-joint torque output
//   safety:     SafetyMachine::begin_tick + output() in CONTROL (the plugin's ticks)
//   stand_up:   the same in STAND_UP (interpolation of 12 joints)
//   ring:       push + pop of a 1 KiB telemetry record (legd_controller_output) through
//               an SpscRing, on one thread (the cost of the copies and the atomics)
//   tick:       all of the above plus an event-ring drain and three histogram records,
//               as one core tick of the daemon would do them (no CAN, no plugin)
//
// Google Benchmark reports means; then each part is timed in batches of 64 calls
// (steady_clock around a batch, divided by 64, 2,000 batches) and the median and 99th
// percentile of the per-call time are printed as FIGURE lines. Timing on a shared VM is
// noisy: compare within one run.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <vector>

#include "legd/daemon/events.hpp"
#include "legd/daemon/histogram.hpp"
#include "legd/daemon/safety.hpp"
#include "legd/daemon/spsc_ring.hpp"
#include "legd/daemon/validator.hpp"

namespace {

using namespace legd::daemon;
constexpr std::uint32_t kJoints = 12;
constexpr std::array<double, kJoints> kLying = {0.0, 1.6,  -2.8, 0.0, 1.6,  -2.8,
                                                0.0, -1.6, 2.8,  0.0, -1.6, 2.8};
constexpr std::array<double, kJoints> kStand = {0.0, 0.4,  -0.8, 0.0, 0.4,  -0.8,
                                                0.0, -0.4, 0.8,  0.0, -0.4, 0.8};

SafetyConfig safety_config() {
  SafetyConfig c;
  c.joint_count = kJoints;
  c.period = 0.0025;
  for (std::uint32_t i = 0; i < kJoints; ++i) {
    c.stand_posture[i] = kStand[i];
    c.stand_kp[i] = 80.0;
    c.stand_kd[i] = 2.0;
    c.damping_kd[i] = 1.0;
  }
  c.stand_up_ticks = 1'000'000'000;  // STAND_UP never ends in the stand_up case
  c.sit_down_ticks = 800;
  return c;
}

ValidatorLimits validator_limits() {
  ValidatorLimits l;
  l.joint_count = kJoints;
  for (std::uint32_t i = 0; i < kJoints; ++i) {
    l.torque_limit[i] = 40.0;
    l.rate_limit[i] = 10.0;
  }
  return l;
}

legd_controller_output output_at(std::uint64_t n) {
  legd_controller_output out{};
  out.joint_count = kJoints;
  for (std::uint32_t i = 0; i < kJoints; ++i) {
    out.tau[i] = 5.0 * std::sin(0.001 * static_cast<double>(n) + i);
  }
  return out;
}

// Everything one benchmark case needs, built at "configure time".
struct Rig {
  std::unique_ptr<EventRing> events = std::make_unique<EventRing>();
  std::unique_ptr<SafetyMachine> sm;
  OutputValidator validator{validator_limits()};
  std::unique_ptr<SpscRing<legd_controller_output, 16>> telemetry =
      std::make_unique<SpscRing<legd_controller_output, 16>>();
  std::unique_ptr<LatencyHistogram> hist = std::make_unique<LatencyHistogram>();
  std::array<double, kJoints> q = kLying;
  legd_controller_output out = output_at(0);
  legd_controller_output popped{};
  std::uint64_t tick = 0;

  explicit Rig(State target) {
    sm = std::make_unique<SafetyMachine>(safety_config(), events.get());
    sm->begin_tick(++tick, q, 0);
    sm->request(Request::kDamping);
    if (target != State::kDamping) sm->request(Request::kStandUp);
    if (target == State::kControl) {
      sm->begin_tick(tick += 2'000'000'000, q, 0);  // past the end of STAND_UP
    }
    drain();
  }
  void drain() {
    EventRecord e;
    while (events->try_pop(e)) benchmark::DoNotOptimize(e);
  }
  void safety() {
    sm->begin_tick(++tick, q, 0);
    benchmark::DoNotOptimize(sm->output());
  }
  void validate() {
    out.tau[0] = 5.0 * std::sin(0.001 * static_cast<double>(++tick));
    benchmark::DoNotOptimize(validator.validate(out));
  }
  void ring() {
    telemetry->try_push(out);
    telemetry->try_pop(popped);
    benchmark::DoNotOptimize(popped);
  }
  void whole_tick() {
    safety();
    validate();
    ring();
    drain();
    hist->record(55'000);
    hist->record(2'500'000);
    hist->record(30'000);
  }
};

void BM_Validator(benchmark::State& state) {
  Rig rig(State::kControl);
  for (auto _ : state) rig.validate();
}
BENCHMARK(BM_Validator);

void BM_SafetyControl(benchmark::State& state) {
  Rig rig(State::kControl);
  for (auto _ : state) rig.safety();
}
BENCHMARK(BM_SafetyControl);

void BM_SafetyStandUp(benchmark::State& state) {
  Rig rig(State::kStandUp);
  for (auto _ : state) rig.safety();
}
BENCHMARK(BM_SafetyStandUp);

void BM_RingTelemetryRecord(benchmark::State& state) {
  Rig rig(State::kControl);
  for (auto _ : state) rig.ring();
}
BENCHMARK(BM_RingTelemetryRecord);

void BM_CoreTick(benchmark::State& state) {
  Rig rig(State::kControl);
  for (auto _ : state) rig.whole_tick();
}
BENCHMARK(BM_CoreTick);

struct Stats {
  double median_ns;
  double p99_ns;
};

Stats measure(const std::function<void(Rig&)>& part, State in) {
  using Clock = std::chrono::steady_clock;
  constexpr int kBatch = 64;
  constexpr int kBatches = 2000;
  Rig rig(in);
  for (int k = 0; k < 200 * kBatch; ++k) part(rig);  // warm up
  std::vector<double> per_call;
  per_call.reserve(kBatches);
  for (int b = 0; b < kBatches; ++b) {
    const auto t0 = Clock::now();
    for (int k = 0; k < kBatch; ++k) part(rig);
    const auto t1 = Clock::now();
    per_call.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / kBatch);
  }
  std::sort(per_call.begin(), per_call.end());
  return {per_call[per_call.size() / 2], per_call[per_call.size() * 99 / 100]};
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();

  struct Case {
    const char* name;
    State state;
    void (Rig::*part)();
  };
  const Case cases[] = {{"validator", State::kControl, &Rig::validate},
                        {"safety", State::kControl, &Rig::safety},
                        {"stand_up", State::kStandUp, &Rig::safety},
                        {"ring", State::kControl, &Rig::ring},
                        {"tick", State::kControl, &Rig::whole_tick}};
  for (const Case& c : cases) {
    const Stats s = measure([&](Rig& r) { (r.*c.part)(); }, c.state);
    std::printf("FIGURE daemon.core.%s.median %.1f ns\n", c.name, s.median_ns);
    std::printf("FIGURE daemon.core.%s.p99 %.1f ns\n", c.name, s.p99_ns);
  }
  return 0;
}
