// hold_fault: a test controller plugin for the daemon's tests. It holds the posture it
// was activated in with joint impedance (kp 200 Nm/rad, kd 5 Nm s/rad) on top of the
// joint torques measured at activation as feed-forward (so the hand-over from STAND_UP
// is continuous and the standing robot keeps standing for a few seconds), and on request
// breaks its output the ways the daemon must catch:
//   parameter fault = 0  healthy
//                     1  tau of joint 4 is NaN
//                     2  tau of joint 7 is 1000 Nm (over the torque limit)
//                     3  update returns LEGD_STATUS_FAILED
// It declares a command envelope as the convention has it (docs/plugin-api.md,
// "Envelope"): read-only envelope.vx_forward 0.25, vx_backward 0.15, vy 0.15 m/s,
// yaw_rate 0.6 rad/s, for the daemon's clamp tests.
// No configuration file (configure accepts "" or any path and reads nothing).
#include <array>
#include <cmath>
#include <limits>
#include <span>

#include "legd/controller/plugin.hpp"

namespace {

using legd::controller::Status;

class HoldFault {
 public:
  void configure(std::string_view, const legd_robot_info& info) {
    n_ = info.joint_count;
    params_[0] = legd::controller::make_param_desc("fault", "-", "0 healthy, 1 NaN, 2 over limit, 3 fail",
                                                   0.0, 3.0, 0.0, LEGD_PARAM_INTEGER);
    for (std::size_t i = 0; i < kEnvelope.size(); ++i) {
      params_[1 + i] = legd::controller::make_param_desc(kEnvelope[i].name, kEnvelope[i].unit, "declared envelope",
                                                         0.0, 10.0, kEnvelope[i].value, LEGD_PARAM_READ_ONLY);
    }
  }
  Status activate(const legd_robot_state& state) noexcept {
    for (std::uint32_t i = 0; i < n_; ++i) {
      hold_[i] = state.q[i];
      tau_[i] = state.tau[i];
    }
    return LEGD_STATUS_OK;
  }
  Status update(const legd_robot_state& /*state*/, legd_controller_output& out) noexcept {
    if (fault_ == 3) return LEGD_STATUS_FAILED;
    for (std::uint32_t i = 0; i < n_; ++i) {
      out.joint_mode[i] = LEGD_JOINT_MODE_IMPEDANCE;
      out.tau[i] = tau_[i];
      out.q_des[i] = hold_[i];
      out.kp[i] = 200.0;
      out.kd[i] = 5.0;
    }
    if (fault_ == 1) out.tau[4] = std::numeric_limits<double>::quiet_NaN();
    if (fault_ == 2) out.tau[7] = 1000.0;
    for (int f = 0; f < LEGD_NUM_FEET; ++f) out.status.contact[f] = 1;
    return LEGD_STATUS_OK;
  }
  Status deactivate() noexcept { return LEGD_STATUS_OK; }
  std::span<const legd_param_desc> params() const noexcept { return params_; }
  Status param_get(std::uint32_t i, double& value) const noexcept {
    value = i == 0 ? fault_ : kEnvelope[i - 1].value;
    return LEGD_STATUS_OK;
  }
  Status param_set(std::uint32_t, double value) noexcept {
    fault_ = static_cast<int>(value);
    return LEGD_STATUS_OK;
  }

 private:
  std::uint32_t n_ = 0;
  int fault_ = 0;
  std::array<double, LEGD_MAX_JOINTS> hold_{};
  std::array<double, LEGD_MAX_JOINTS> tau_{};
  struct EnvelopeParam {
    const char* name;
    const char* unit;
    double value;
  };
  static constexpr std::array<EnvelopeParam, 4> kEnvelope = {{{"envelope.vx_forward", "m/s", 0.25},
                                                             {"envelope.vx_backward", "m/s", 0.15},
                                                             {"envelope.vy", "m/s", 0.15},
                                                             {"envelope.yaw_rate", "rad/s", 0.6}}};
  std::array<legd_param_desc, 5> params_{};
};

}  // namespace

LEGD_DEFINE_CONTROLLER_PLUGIN(HoldFault, "hold_fault", "1.0.0")
