// Fuzz target: the YAML configuration loader (legd::config::load_config), which also
// reads and checks the URDF the file names. The input is written as legd.yaml into a
// scratch directory in which robot/ is config/robot of the source tree, so the default
// file (the seed) loads as it does from config/.
// Properties, beyond "no crash, no UB":
//   - bad input is a ConfigError (no other exception escapes: config.hpp promises it)
//     whose what() starts with the file and has a reason;
//   - an accepted configuration is usable: a positive rate, joints on buses, per-joint
//     limits finite with lower <= upper, finite gains, a stand posture per joint.
#include <cmath>
#include <filesystem>

#include "fuzz_support.hpp"
#include "legd/config/config.hpp"

namespace {

const std::filesystem::path& config_dir() {
  static const std::filesystem::path dir = [] {
    const std::filesystem::path d = legd::fuzz::scratch_dir();
    std::filesystem::create_directory_symlink(legd::fuzz::source_dir() / "config/robot", d / "robot");
    return d;
  }();
  return dir;
}

bool finite_all(const std::vector<double>& v) {
  for (double x : v) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)config_dir();
  const std::filesystem::path file = legd::fuzz::write_scratch("legd.yaml", data, size);
  legd::config::Config c;
  try {
    c = legd::config::load_config(file);
  } catch (const legd::config::ConfigError& e) {
    LEGD_FUZZ_CHECK(!e.reason().empty());
    LEGD_FUZZ_CHECK(std::string(e.what()).rfind(e.file(), 0) == 0);
    return 0;
  }
  const std::size_t n = c.num_joints();
  LEGD_FUZZ_CHECK(n >= 1);
  LEGD_FUZZ_CHECK(c.loop.rate_hz > 0 && c.loop.period().count() > 0);
  LEGD_FUZZ_CHECK(c.can.joints.size() == n && c.drives.limits.size() == n);
  LEGD_FUZZ_CHECK(c.gains.stand_up.kp.size() == n && c.gains.stand_up.kd.size() == n);
  LEGD_FUZZ_CHECK(c.gains.damping.kd.size() == n && c.daemon.stand_posture.size() == n);
  LEGD_FUZZ_CHECK(finite_all(c.gains.stand_up.kp) && finite_all(c.gains.stand_up.kd));
  LEGD_FUZZ_CHECK(finite_all(c.gains.damping.kd) && finite_all(c.daemon.stand_posture));
  for (const legd::config::JointLimits& l : c.drives.limits) {
    LEGD_FUZZ_CHECK(std::isfinite(l.torque) && l.torque > 0.0 && std::isfinite(l.velocity));
    LEGD_FUZZ_CHECK(std::isfinite(l.position_lower) && std::isfinite(l.position_upper) &&
                    l.position_lower <= l.position_upper);
  }
  for (const legd::config::CanNode& node : c.can.joints) {
    LEGD_FUZZ_CHECK(node.bus < c.can.buses.size() && node.node_id >= 1 && node.node_id <= 127);
  }
  LEGD_FUZZ_CHECK(std::isfinite(c.daemon.stand_up_duration) && c.daemon.stand_up_duration > 0.0);
  LEGD_FUZZ_CHECK(std::isfinite(c.daemon.sit_down_duration) && c.daemon.sit_down_duration > 0.0);
  LEGD_FUZZ_CHECK(std::isfinite(c.daemon.command_timeout) && c.daemon.command_timeout > 0.0);
  LEGD_FUZZ_CHECK(std::isfinite(c.drives.torque_rate_limit) && c.drives.torque_rate_limit > 0.0);
  return 0;
}
