// Fuzz target: the scenario file loader (tools/scenario, load_scenario). The input is
// written to a scratch file; relative paths in it resolve against the source tree.
// Properties, beyond "no crash, no UB":
//   - bad input is a std::runtime_error whose what() starts with the file's path (the
//     loader's promise: "naming the file and the problem"), nothing else;
//   - an accepted scenario can be run: finite, positive durations; finite event times
//     and values; every criterion names a metric.
#include <cmath>

#include "fuzz_support.hpp"
#include "scenario.hpp"

namespace {
bool finite3(const Eigen::Vector3d& v) { return v.allFinite(); }
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path file = legd::fuzz::write_scratch("scenario.yaml", data, size);
  legd::scenario::Scenario s;
  try {
    s = legd::scenario::load_scenario(file, legd::fuzz::source_dir());
  } catch (const std::runtime_error& e) {
    LEGD_FUZZ_CHECK(std::string(e.what()).rfind(file.string(), 0) == 0);
    return 0;
  }
  LEGD_FUZZ_CHECK(std::isfinite(s.duration) && s.duration > 0.0);
  LEGD_FUZZ_CHECK(std::isfinite(s.short_duration) && s.short_duration > 0.0);
  LEGD_FUZZ_CHECK(!s.commands.empty());
  for (const auto& c : s.commands) {
    LEGD_FUZZ_CHECK(std::isfinite(c.t) && std::isfinite(c.vx) && std::isfinite(c.vy) && std::isfinite(c.yaw_rate));
  }
  for (const auto& p : s.pushes) {
    LEGD_FUZZ_CHECK(std::isfinite(p.t) && std::isfinite(p.duration) && p.duration >= 0.0);
    LEGD_FUZZ_CHECK(finite3(p.force) && finite3(p.torque));
  }
  for (const auto& p : s.payloads) {
    LEGD_FUZZ_CHECK(std::isfinite(p.t) && std::isfinite(p.mass) && finite3(p.p_B));
  }
  for (const auto& c : s.compensation) LEGD_FUZZ_CHECK(std::isfinite(c.t));
  for (const auto& m : s.metrics) LEGD_FUZZ_CHECK(std::isfinite(m.from) && !std::isnan(m.to));
  for (const auto& c : s.criteria) {
    bool known = false;
    for (const auto& m : s.metrics) known = known || m.name == c.metric;
    LEGD_FUZZ_CHECK(known);
  }
  return 0;
}
