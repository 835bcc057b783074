// Fuzz target: the scenario file loader of legd-scenario (tools/scenario: load_scenario,
// and load_sweep for a file with a `sweep` section). The input is written to a scratch
// file; relative paths in it resolve against the source tree. As legd-scenario reads a
// file: its sweep if it has one (short or full axes by the input's size being odd or
// even), else the scenario.
// Properties, beyond "no crash, no UB, no hang, no huge allocation":
//   - bad input is a legd::config::ConfigError naming this file (file:line:column: key:
//     reason), nothing else;
//   - an accepted scenario can be run: durations finite and positive; every time, value
//     and vector finite; every criterion names a metric;
//   - an accepted sweep has at least one case, each case a scenario as above, and no more
//     cases than the loader's bound.
#include <cmath>

#include "fuzz_support.hpp"
#include "legd/config/error.hpp"
#include "scenario.hpp"
#include "sweep.hpp"

namespace {

using namespace legd::scenario;

void check_trigger(const Trigger& t) {
  LEGD_FUZZ_CHECK(std::isfinite(t.t) && t.t >= 0.0);
  LEGD_FUZZ_CHECK(std::isfinite(t.after) && std::isfinite(t.delay) && t.delay >= 0.0);
  LEGD_FUZZ_CHECK(t.foot >= -1 && t.foot < kNumFeet && t.nth >= 1);
}

void check(const Scenario& s) {
  LEGD_FUZZ_CHECK(std::isfinite(s.duration) && s.duration > 0.0);
  LEGD_FUZZ_CHECK(std::isfinite(s.short_duration) && s.short_duration > 0.0);
  LEGD_FUZZ_CHECK(!s.commands.empty());
  for (const auto& c : s.commands) {
    check_trigger(c.at);
    LEGD_FUZZ_CHECK(std::isfinite(c.vx) && std::isfinite(c.vy) && std::isfinite(c.yaw_rate));
  }
  for (const auto& p : s.pushes) {
    check_trigger(p.at);
    LEGD_FUZZ_CHECK(std::isfinite(p.duration) && p.duration >= 0.0);
    LEGD_FUZZ_CHECK(p.force.allFinite() && p.torque.allFinite());
  }
  for (const auto& p : s.payloads) {
    check_trigger(p.at);
    LEGD_FUZZ_CHECK(std::isfinite(p.mass) && p.mass >= 0.0 && p.p_B.allFinite());
  }
  for (const auto& p : s.params) {
    check_trigger(p.at);
    LEGD_FUZZ_CHECK(std::isfinite(p.value));
  }
  for (const auto& [name, value] : s.controller_params) LEGD_FUZZ_CHECK(std::isfinite(value));
  for (const auto& [name, value] : s.estimator) LEGD_FUZZ_CHECK(std::isfinite(value));
  LEGD_FUZZ_CHECK(std::isfinite(s.ground.slope) && std::isfinite(s.ground.friction) && s.ground.friction > 0.0);
  LEGD_FUZZ_CHECK(s.ground.slope_axis.allFinite());
  for (const auto& m : s.metrics) LEGD_FUZZ_CHECK(std::isfinite(m.from) && !std::isnan(m.to) && m.to >= m.from);
  for (const auto& c : s.criteria) {
    bool known = false;
    for (const auto& m : s.metrics) known = known || m.name == c.metric;
    LEGD_FUZZ_CHECK(known);
    LEGD_FUZZ_CHECK(c.min || c.max || c.target || !c.target_metric.empty());
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path file = legd::fuzz::write_scratch("scenario.yaml", data, size);
  const bool short_run = (size & 1U) != 0;  // either reading of a sweep's axes
  try {
    if (const auto sweep = load_sweep(file, legd::fuzz::source_dir(), short_run)) {
      LEGD_FUZZ_CHECK(!sweep->cases.empty() && sweep->cases.size() <= kMaxSweepCases);
      for (const Case& c : sweep->cases) check(c.scenario);
    } else {
      check(load_scenario(file, legd::fuzz::source_dir()));
    }
  } catch (const legd::config::ConfigError& e) {
    LEGD_FUZZ_CHECK(e.file() == file.string());
  }
  return 0;
}
