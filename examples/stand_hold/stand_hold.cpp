// stand_hold: an example legd controller plugin. It holds every joint at the angle it had
// when the daemon handed it the robot (activate: after the daemon's own stand-up), with
// joint impedance set points the drives track (kp, kd), so the robot keeps standing.
//
// It shows what a plugin needs and nothing else: the class legd::controller's adapter
// (legd/controller/plugin.hpp) turns into the C table, a configuration file with
// errors naming file, line and key, tunable parameters (legd-tune set controller/kp 250),
// and a real-time update that neither allocates nor throws. Built against the installed
// SDK: find_package(legd) and legd_add_controller_plugin() (CMakeLists.txt here).
#include <legd/controller/plugin.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

namespace {

using legd::controller::Status;

constexpr double kKpMax = 500.0;  // [Nm/rad]
constexpr double kKdMax = 20.0;   // [Nm s/rad]

class StandHold {
 public:
  // Not real-time: may allocate and throw. `yaml_path` may be empty (defaults then).
  void configure(std::string_view yaml_path, const legd_robot_info& info) {
    joints_ = info.joint_count;
    if (!yaml_path.empty()) read_config(std::string(yaml_path));
    params_[0] = legd::controller::make_param_desc("kp", "Nm/rad", "joint stiffness", 0.0, kKpMax, kp_);
    params_[1] = legd::controller::make_param_desc("kd", "Nm s/rad", "joint damping", 0.0, kKdMax, kd_);
  }

  // Real-time from here on: no allocation, no exception, no system call.
  Status activate(const legd_robot_state& state) noexcept {
    for (std::uint32_t i = 0; i < joints_; ++i) {
      if (!state.joint_valid[i] || !std::isfinite(state.q[i])) return LEGD_STATUS_BAD_INPUT;
      hold_[i] = state.q[i];
    }
    return LEGD_STATUS_OK;
  }

  Status update(const legd_robot_state& state, legd_controller_output& out) noexcept {
    for (std::uint32_t i = 0; i < joints_; ++i) {
      out.joint_mode[i] = LEGD_JOINT_MODE_IMPEDANCE;
      out.q_des[i] = hold_[i];
      out.dq_des[i] = 0.0;
      out.kp[i] = kp_;
      out.kd[i] = kd_;
      out.tau[i] = 0.0;
    }
    // Standing: every foot is a stance foot (the daemon's estimator uses this).
    for (int f = 0; f < LEGD_NUM_FEET; ++f) out.status.contact[f] = 1;
    (void)state;
    return LEGD_STATUS_OK;
  }

  Status deactivate() noexcept { return LEGD_STATUS_OK; }

  std::span<const legd_param_desc> params() const noexcept { return params_; }

  Status param_get(std::uint32_t index, double& value) const noexcept {
    value = index == 0 ? kp_ : kd_;
    return LEGD_STATUS_OK;
  }

  // Called with an index and value the adapter has checked against params().
  Status param_set(std::uint32_t index, double value) noexcept {
    (index == 0 ? kp_ : kd_) = value;
    return LEGD_STATUS_OK;
  }

 private:
  // "key: value" lines; '#' starts a comment. Errors: "<file>:<line>: <key>: <reason>".
  void read_config(const std::string& file) {
    std::ifstream in(file);
    if (!in) throw std::runtime_error(file + ": cannot open the file");
    std::string line;
    for (int number = 1; std::getline(in, line); ++number) {
      line = line.substr(0, line.find('#'));
      const auto colon = line.find(':');
      const auto first = line.find_first_not_of(" \t");
      if (first == std::string::npos) continue;
      const std::string where = file + ":" + std::to_string(number) + ": ";
      if (colon == std::string::npos) throw std::runtime_error(where + "expected 'key: value'");
      const std::string key = trim(line.substr(0, colon));
      const std::string text = trim(line.substr(colon + 1));
      const double max = key == "kp" ? kKpMax : key == "kd" ? kKdMax : -1.0;
      if (max < 0.0) throw std::runtime_error(where + key + ": unknown key (known: kp, kd)");
      char* end = nullptr;
      const double value = std::strtod(text.c_str(), &end);
      if (text.empty() || *end != '\0' || !std::isfinite(value) || value < 0.0 || value > max) {
        throw std::runtime_error(where + key + ": '" + text + "' is not a number in [0, " +
                                 std::to_string(static_cast<int>(max)) + "]");
      }
      (key == "kp" ? kp_ : kd_) = value;
    }
  }

  static std::string trim(const std::string& s) {
    const auto a = s.find_first_not_of(" \t\r");
    const auto b = s.find_last_not_of(" \t\r");
    return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
  }

  std::uint32_t joints_ = 0;
  double kp_ = 300.0;
  double kd_ = 2.0;
  std::array<double, LEGD_MAX_JOINTS> hold_{};
  std::array<legd_param_desc, 2> params_{};
};

}  // namespace

LEGD_DEFINE_CONTROLLER_PLUGIN(StandHold, "stand_hold", "0.1.0")
