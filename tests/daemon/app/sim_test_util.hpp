#pragma once
// What the daemon's simulated-robot tests share: the config, the plugins under test, the
// tick arithmetic. Needs LEGD_TEST_IMPEDANCE_QP / LEGD_TEST_HOLD_FAULT (the CMake
// function legd_daemon_sim_test defines them).
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "legd/config/config.hpp"
#include "legd/testing/paths.hpp"

namespace legd::testing {

/// config/legd.yaml, or LEGD_TEST_CONFIG from the environment (e.g. to try other limits).
inline const config::Config& sim_config() {
  static const config::Config c = config::load_config(
      std::getenv("LEGD_TEST_CONFIG") != nullptr ? std::filesystem::path(std::getenv("LEGD_TEST_CONFIG"))
                                                 : source_path("config/legd.yaml"));
  return c;
}

/// The impedance_qp plugin of this build, or LEGD_TEST_IMPEDANCE_QP (another build of it).
inline std::string impedance_qp_plugin() {
  const char* p = std::getenv("LEGD_TEST_IMPEDANCE_QP");
  return p != nullptr ? p : LEGD_TEST_IMPEDANCE_QP;
}
/// Its YAML: the default, or LEGD_TEST_IMPEDANCE_QP_CONFIG.
inline std::string impedance_qp_config() {
  if (const char* p = std::getenv("LEGD_TEST_IMPEDANCE_QP_CONFIG")) return p;
  return source_path("controllers/impedance_qp/impedance_qp.yaml").string();
}
/// The test plugin hold_fault (tests/daemon/app/plugins).
inline std::string hold_fault_plugin() { return LEGD_TEST_HOLD_FAULT; }

/// Ticks of the 400 Hz loop in `s` seconds.
inline int ticks_of(double s) { return static_cast<int>(std::lround(s / 0.0025)); }

}  // namespace legd::testing
