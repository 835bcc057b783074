// joint_pd: a small but real controller plugin for the tests of controllers/api.
//
// Holds a configured posture q* with joint PD, either computed here as torque,
//   tau_i = clamp(kp (q*_i - q_i) - kd dq_i, +-torque_limit_i)      (output: torque)
// or handed to the drives as joint impedance set points            (output: impedance).
// After activate, q* blends linearly from the posture at activation to the configured
// one over `ramp_ticks` ticks, timed by the state's tick counter (its only clock).
//
// Config (YAML):
//   kp: 80.0            # [Nm/rad] required, [0, 500]
//   kd: 2.0             # [Nm s/rad] optional (2.0), [0, 20]
//   ramp_ticks: 0       # [ticks] optional (0), integer [0, 100000]
//   output: torque      # optional (torque): torque | impedance
//   posture: [...]      # [rad] required, one per joint in joint order, within the bounds
// Parameters: kp, kd, ramp_ticks (same ranges), defaults = the configured values.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <string_view>

#include "legd/controller/plugin.hpp"

// Not part of the plugin interface: the visibility test checks that dlsym cannot see it.
extern "C" int legd_test_joint_pd_internal_symbol(void) { return 42; }

namespace {

using legd::controller::Status;

struct Range {
  double min;
  double max;
  const char* unit;
};
constexpr Range kKp{0.0, 500.0, "Nm/rad"};
constexpr Range kKd{0.0, 20.0, "Nm s/rad"};
constexpr Range kRamp{0.0, 100000.0, "ticks"};

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", v);
  return buf;
}

// Errors read "<file>:<line>:<col>: <key>: <reason>" (line and column 1-based).
[[noreturn]] void fail(const std::string& file, const YAML::Mark& mark, const std::string& key,
                       const std::string& reason) {
  std::string where = file;
  if (!mark.is_null())
    where += ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
  throw std::runtime_error(where + ": " + key + ": " + reason);
}

double read_number(const std::string& file, const YAML::Node& node, const std::string& key,
                   const Range& range) {
  if (!node.IsScalar()) fail(file, node.Mark(), key, "expected a number");
  double v = 0.0;
  try {
    v = node.as<double>();
  } catch (const YAML::BadConversion&) {
    fail(file, node.Mark(), key, "expected a number, got '" + node.Scalar() + "'");
  }
  if (!std::isfinite(v) || v < range.min || v > range.max) {
    fail(
        file, node.Mark(), key,
        num(v) + " is out of range [" + num(range.min) + ", " + num(range.max) + "] " + range.unit);
  }
  return v;
}

class JointPd {
 public:
  void configure(std::string_view yaml_path, const legd_robot_info& info) {
    const std::string file(yaml_path);
    if (file.empty()) throw std::runtime_error("joint_pd: a config file is required");
    YAML::Node root;
    try {
      root = YAML::LoadFile(file);
    } catch (const YAML::BadFile&) {
      throw std::runtime_error(file + ": cannot open the file");
    } catch (const YAML::ParserException& e) {
      fail(file, e.mark, "(syntax)", e.msg);
    }
    if (!root.IsMap()) fail(file, root.Mark(), "(top level)", "expected a map");
    for (const auto& kv : root) {
      const std::string key = kv.first.Scalar();
      if (key != "kp" && key != "kd" && key != "ramp_ticks" && key != "output" &&
          key != "posture") {
        fail(file, kv.first.Mark(), key,
             "unknown key (known: kp, kd, ramp_ticks, output, posture)");
      }
    }
    if (!root["kp"]) fail(file, root.Mark(), "kp", "missing (required, [Nm/rad])");
    if (!root["posture"]) fail(file, root.Mark(), "posture", "missing (required, [rad] per joint)");

    kp_ = read_number(file, root["kp"], "kp", kKp);
    kd_ = root["kd"] ? read_number(file, root["kd"], "kd", kKd) : 2.0;
    ramp_ticks_ = 0.0;
    if (root["ramp_ticks"]) {
      ramp_ticks_ = read_number(file, root["ramp_ticks"], "ramp_ticks", kRamp);
      if (std::floor(ramp_ticks_) != ramp_ticks_) {
        fail(file, root["ramp_ticks"].Mark(), "ramp_ticks",
             num(ramp_ticks_) + " is not an integer");
      }
    }
    impedance_ = false;
    if (const YAML::Node out = root["output"]) {
      const std::string v = out.IsScalar() ? out.Scalar() : "";
      if (v != "torque" && v != "impedance")
        fail(file, out.Mark(), "output", "expected torque or impedance");
      impedance_ = v == "impedance";
    }

    n_ = info.joint_count;
    const YAML::Node posture = root["posture"];
    if (!posture.IsSequence())
      fail(file, posture.Mark(), "posture", "expected a list of angles [rad]");
    if (posture.size() != n_) {
      fail(file, posture.Mark(), "posture",
           "has " + std::to_string(posture.size()) + " entries, the robot has " +
               std::to_string(n_) + " joints");
    }
    for (std::uint32_t i = 0; i < n_; ++i) {
      const std::string key = "posture[" + std::to_string(i) + "] (" + info.joint_names[i] + ")";
      posture_[i] = read_number(file, posture[i], key,
                                Range{info.position_lower[i], info.position_upper[i], "rad"});
      torque_limit_[i] = info.torque_limit[i];
    }

    params_[0] =
        legd::controller::make_param_desc("kp", "Nm/rad", "joint stiffness", kKp.min, kKp.max, kp_);
    params_[1] =
        legd::controller::make_param_desc("kd", "Nm s/rad", "joint damping", kKd.min, kKd.max, kd_);
    params_[2] = legd::controller::make_param_desc("ramp_ticks", "ticks",
                                                   "blend to the posture after activate", kRamp.min,
                                                   kRamp.max, ramp_ticks_, LEGD_PARAM_INTEGER);
    configured_ = true;
  }

  Status activate(const legd_robot_state& state) noexcept {
    if (!configured_) return LEGD_STATUS_BAD_STATE;
    if (!usable(state)) return LEGD_STATUS_BAD_INPUT;
    for (std::uint32_t i = 0; i < n_; ++i) start_[i] = state.q[i];
    activation_tick_ = state.tick;
    return LEGD_STATUS_OK;
  }

  Status update(const legd_robot_state& state, legd_controller_output& out) noexcept {
    if (!configured_) return LEGD_STATUS_BAD_STATE;
    if (!usable(state)) return LEGD_STATUS_BAD_INPUT;
    const double elapsed =
        state.tick >= activation_tick_ ? static_cast<double>(state.tick - activation_tick_) : 0.0;
    const double alpha = ramp_ticks_ > 0.0 ? std::min(1.0, elapsed / ramp_ticks_) : 1.0;
    for (std::uint32_t i = 0; i < n_; ++i) {
      const double target = start_[i] + alpha * (posture_[i] - start_[i]);
      if (impedance_) {
        out.joint_mode[i] = LEGD_JOINT_MODE_IMPEDANCE;
        out.q_des[i] = target;
        out.kp[i] = kp_;
        out.kd[i] = kd_;
      } else {
        const double tau = kp_ * (target - state.q[i]) - kd_ * state.dq[i];
        out.tau[i] = std::clamp(tau, -torque_limit_[i], torque_limit_[i]);
      }
    }
    for (int f = 0; f < LEGD_NUM_FEET; ++f) out.status.contact[f] = state.contact.measured[f];
    out.status.plugin_status = alpha < 1.0 ? 1 : 0;  // 1: ramping, 0: holding
    return LEGD_STATUS_OK;
  }

  Status deactivate() noexcept { return LEGD_STATUS_OK; }

  std::span<const legd_param_desc> params() const noexcept {
    return configured_ ? std::span<const legd_param_desc>(params_)
                       : std::span<const legd_param_desc>();
  }

  Status param_get(std::uint32_t index, double& value) const noexcept {
    switch (index) {
      case 0:
        value = kp_;
        return LEGD_STATUS_OK;
      case 1:
        value = kd_;
        return LEGD_STATUS_OK;
      case 2:
        value = ramp_ticks_;
        return LEGD_STATUS_OK;
      default:
        return LEGD_STATUS_INVALID_ARGUMENT;
    }
  }

  // Index and value are already checked against params() by the adapter.
  Status param_set(std::uint32_t index, double value) noexcept {
    switch (index) {
      case 0:
        kp_ = value;
        return LEGD_STATUS_OK;
      case 1:
        kd_ = value;
        return LEGD_STATUS_OK;
      case 2:
        ramp_ticks_ = value;
        return LEGD_STATUS_OK;
      default:
        return LEGD_STATUS_INVALID_ARGUMENT;
    }
  }

 private:
  bool usable(const legd_robot_state& state) const noexcept {
    for (std::uint32_t i = 0; i < n_; ++i) {
      if (state.joint_valid[i] == 0 || !std::isfinite(state.q[i]) || !std::isfinite(state.dq[i]))
        return false;
    }
    return true;
  }

  bool configured_ = false;
  bool impedance_ = false;
  std::uint32_t n_ = 0;
  double kp_ = 0.0;
  double kd_ = 0.0;
  double ramp_ticks_ = 0.0;
  std::uint64_t activation_tick_ = 0;
  std::array<double, LEGD_MAX_JOINTS> posture_{};
  std::array<double, LEGD_MAX_JOINTS> start_{};
  std::array<double, LEGD_MAX_JOINTS> torque_limit_{};
  std::array<legd_param_desc, 3> params_{};
};

}  // namespace

LEGD_DEFINE_CONTROLLER_PLUGIN(JointPd, "joint_pd", "1.0.0")
