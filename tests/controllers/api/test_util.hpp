#pragma once
// Shared by the tests of controllers/api: the test plugins' paths, an ANYmal robot info,
// a standing robot state, and temporary YAML files.

#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "legd/controller/loader.hpp"

namespace legd::controller::test {

inline const char* const kJointPd = LEGD_TEST_PLUGIN_JOINT_PD;
inline const std::filesystem::path kDataDir = LEGD_TEST_API_DATA_DIR;
inline const std::filesystem::path kJointPdYaml = kDataDir / "joint_pd.yaml";

inline constexpr std::size_t kJoints = 12;
// The nominal stance of config/README.md, which data/joint_pd.yaml holds.
inline constexpr std::array<double, kJoints> kStance = {0.0, 0.4,  -0.8, 0.0, 0.4,  -0.8,
                                                        0.0, -0.4, 0.8,  0.0, -0.4, 0.8};
inline constexpr double kTorqueLimit = 40.0;

inline legd_robot_info anymal_info() {
  const std::vector<std::string> names = {"LF_HAA", "LF_HFE", "LF_KFE", "RF_HAA",
                                          "RF_HFE", "RF_KFE", "LH_HAA", "LH_HFE",
                                          "LH_KFE", "RH_HAA", "RH_HFE", "RH_KFE"};
  const std::vector<double> torque(kJoints, kTorqueLimit), velocity(kJoints, 15.0),
      lower(kJoints, -9.42), upper(kJoints, 9.42);
  return make_robot_info("/nonexistent/anymal_b.urdf", names, torque, velocity, lower, upper,
                         0.0025);
}

/// All joints valid, at `q`, at rest; IMU and base level at 0.5 m; four feet in contact.
inline legd_robot_state standing_state(const std::array<double, kJoints>& q,
                                       std::uint64_t tick = 1000) {
  legd_robot_state s;
  std::memset(&s, 0, sizeof(s));
  s.tick = tick;
  s.period = 0.0025;
  s.joint_count = kJoints;
  for (std::size_t i = 0; i < kJoints; ++i) {
    s.q[i] = q[i];
    s.joint_valid[i] = 1;
  }
  s.imu.q_WI[0] = 1.0;
  s.imu.a_I[2] = 9.81;
  s.imu.valid = 1;
  s.base.p_WB[2] = 0.5;
  s.base.q_WB[0] = 1.0;
  s.base.valid = 1;
  for (int f = 0; f < LEGD_NUM_FEET; ++f) s.contact.measured[f] = 1;
  s.contact.measured_valid = 1;
  s.command.mode = LEGD_MODE_STAND;
  return s;
}

/// A YAML file in a fresh temporary directory, removed with the object.
class TempYaml {
 public:
  explicit TempYaml(const std::string& text) {
    static int counter = 0;
    dir_ = std::filesystem::temp_directory_path() /
           ("legd_api_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    std::filesystem::create_directories(dir_);
    path_ = dir_ / "joint_pd.yaml";
    std::ofstream(path_) << text;
  }
  ~TempYaml() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  TempYaml(const TempYaml&) = delete;
  TempYaml& operator=(const TempYaml&) = delete;
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path dir_;
  std::filesystem::path path_;
};

/// The joint_pd plugin, configured from data/joint_pd.yaml (or `yaml`).
inline std::unique_ptr<ControllerInstance> configured_joint_pd(
    const std::filesystem::path& yaml = kJointPdYaml) {
  return make_controller(kJointPd, yaml, anymal_info());
}

/// Runs `f` and returns the PluginError's message ("" and a test failure if none).
template <class F>
std::string plugin_error(F&& f) {
  try {
    f();
  } catch (const PluginError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a PluginError";
  return "";
}

}  // namespace legd::controller::test
