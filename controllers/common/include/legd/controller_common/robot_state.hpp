#pragma once
// The host's data (plugin_api.h) in legd::dynamics terms, for plugins of floating-base
// robots (docs/dynamics.md, docs/plugin-api.md):
//   q = [p_WB, quaternion (w, x, y, z), joints],  v = [v_B, w_B (base axes), joint rates].

#include <Eigen/Core>
#include <array>
#include <string_view>

#include "legd/controller/plugin_api.h"
#include "legd/dynamics/model.hpp"

namespace legd::controller_common {

/// The URDF named by `info` as a model whose joint i (host order) is at v index 6 + i.
/// Throws std::runtime_error "<who>: joint <name> is at v index <k> of <urdf>, expected
/// <6 + i>" (or the URDF loader's error). Not real-time safe.
dynamics::Model load_model_in_host_order(const legd_robot_info& info, std::string_view who);

/// (q, v) of a tick: the base pose and twist of `state.base` (v_WB world -> v_B base axes,
/// the quaternion normalised) and the joints. q has 7 + n entries, v 6 + n, n =
/// state.joint_count. False, with q and v unspecified, if the state is not usable: another
/// joint count, the base or a joint marked invalid, a period that is not positive, a
/// quaternion of norm below 0.5, or anything non-finite. Real-time safe.
bool generalized_state(const legd_robot_state& state, int joints, Eigen::Ref<Eigen::VectorXd> q,
                       Eigen::Ref<Eigen::VectorXd> v) noexcept;

/// The status' task errors in the plugin API's convention (desired minus actual, world; the
/// angular velocity error in base axes) from a controller's errors e = x - x_d (world):
/// torso e = [position; rotation vector], its rate [linear; angular], the base rotation
/// R_WB, each foot's error (zero in stance) and the stance mask (bit f: foot f in contact).
/// Real-time safe.
void write_task_errors(legd_controller_status& status, const Eigen::Matrix<double, 6, 1>& e,
                       const Eigen::Matrix<double, 6, 1>& edot, const Eigen::Matrix3d& R_WB,
                       const std::array<Eigen::Vector3d, 4>& foot_error, unsigned stance) noexcept;

/// The tick's time [s]: tick * period (the plugin's only clock). Real-time safe.
inline double tick_time(const legd_robot_state& state) noexcept {
  return static_cast<double>(state.tick) * state.period;
}

}  // namespace legd::controller_common
