/* abi_layout.h: every struct size and field offset of plugin_api.h, as an X-macro list
 * expanded once by a C11 translation unit (abi_layout.c) and once by C++ (the test), so
 * the test proves both languages lay the exchanged structs out identically. */
#ifndef LEGD_TEST_ABI_LAYOUT_H
#define LEGD_TEST_ABI_LAYOUT_H

#include <stddef.h>

#include "legd/controller/plugin_api.h"

#define LEGD_TEST_LAYOUT(X) \
  X(sizeof(legd_robot_info)) \
  X(offsetof(legd_robot_info, urdf_path)) \
  X(offsetof(legd_robot_info, joint_names)) \
  X(offsetof(legd_robot_info, joint_count)) \
  X(offsetof(legd_robot_info, period)) \
  X(offsetof(legd_robot_info, torque_limit)) \
  X(offsetof(legd_robot_info, velocity_limit)) \
  X(offsetof(legd_robot_info, position_lower)) \
  X(offsetof(legd_robot_info, position_upper)) \
  X(sizeof(legd_imu_state)) \
  X(offsetof(legd_imu_state, q_WI)) \
  X(offsetof(legd_imu_state, omega_I)) \
  X(offsetof(legd_imu_state, a_I)) \
  X(offsetof(legd_imu_state, age_ticks)) \
  X(offsetof(legd_imu_state, valid)) \
  X(sizeof(legd_base_state)) \
  X(offsetof(legd_base_state, p_WB)) \
  X(offsetof(legd_base_state, q_WB)) \
  X(offsetof(legd_base_state, v_WB)) \
  X(offsetof(legd_base_state, omega_B)) \
  X(offsetof(legd_base_state, valid)) \
  X(sizeof(legd_contact_state)) \
  X(offsetof(legd_contact_state, gait_phase)) \
  X(offsetof(legd_contact_state, measured)) \
  X(offsetof(legd_contact_state, desired_stance)) \
  X(offsetof(legd_contact_state, measured_valid)) \
  X(offsetof(legd_contact_state, schedule_valid)) \
  X(sizeof(legd_command)) \
  X(offsetof(legd_command, v_x)) \
  X(offsetof(legd_command, v_y)) \
  X(offsetof(legd_command, yaw_rate)) \
  X(offsetof(legd_command, height_offset)) \
  X(offsetof(legd_command, mode)) \
  X(sizeof(legd_robot_state)) \
  X(offsetof(legd_robot_state, tick)) \
  X(offsetof(legd_robot_state, period)) \
  X(offsetof(legd_robot_state, joint_count)) \
  X(offsetof(legd_robot_state, q)) \
  X(offsetof(legd_robot_state, dq)) \
  X(offsetof(legd_robot_state, tau)) \
  X(offsetof(legd_robot_state, joint_age_ticks)) \
  X(offsetof(legd_robot_state, joint_valid)) \
  X(offsetof(legd_robot_state, imu)) \
  X(offsetof(legd_robot_state, base)) \
  X(offsetof(legd_robot_state, contact)) \
  X(offsetof(legd_robot_state, command)) \
  X(sizeof(legd_controller_status)) \
  X(offsetof(legd_controller_status, qp_cost)) \
  X(offsetof(legd_controller_status, disturbance_wrench)) \
  X(offsetof(legd_controller_status, torso_position_error)) \
  X(offsetof(legd_controller_status, torso_orientation_error)) \
  X(offsetof(legd_controller_status, torso_velocity_error)) \
  X(offsetof(legd_controller_status, swing_foot_error)) \
  X(offsetof(legd_controller_status, host_update_time_us)) \
  X(offsetof(legd_controller_status, part_time_us)) \
  X(offsetof(legd_controller_status, active_set)) \
  X(offsetof(legd_controller_status, qp_status)) \
  X(offsetof(legd_controller_status, qp_iterations)) \
  X(offsetof(legd_controller_status, active_constraint_count)) \
  X(offsetof(legd_controller_status, plugin_status)) \
  X(offsetof(legd_controller_status, contact)) \
  X(offsetof(legd_controller_status, compensation_enabled)) \
  X(sizeof(legd_controller_output)) \
  X(offsetof(legd_controller_output, joint_count)) \
  X(offsetof(legd_controller_output, tau)) \
  X(offsetof(legd_controller_output, q_des)) \
  X(offsetof(legd_controller_output, dq_des)) \
  X(offsetof(legd_controller_output, kp)) \
  X(offsetof(legd_controller_output, kd)) \
  X(offsetof(legd_controller_output, joint_mode)) \
  X(offsetof(legd_controller_output, status)) \
  X(sizeof(legd_param_desc)) \
  X(offsetof(legd_param_desc, name)) \
  X(offsetof(legd_param_desc, unit)) \
  X(offsetof(legd_param_desc, description)) \
  X(offsetof(legd_param_desc, min)) \
  X(offsetof(legd_param_desc, max)) \
  X(offsetof(legd_param_desc, default_value)) \
  X(offsetof(legd_param_desc, flags)) \
  X(sizeof(legd_controller_api)) \
  X(offsetof(legd_controller_api, abi_version)) \
  X(offsetof(legd_controller_api, sizeof_api)) \
  X(offsetof(legd_controller_api, sizeof_robot_info)) \
  X(offsetof(legd_controller_api, sizeof_robot_state)) \
  X(offsetof(legd_controller_api, sizeof_controller_output)) \
  X(offsetof(legd_controller_api, sizeof_param_desc)) \
  X(offsetof(legd_controller_api, name)) \
  X(offsetof(legd_controller_api, version)) \
  X(offsetof(legd_controller_api, create)) \
  X(offsetof(legd_controller_api, configure)) \
  X(offsetof(legd_controller_api, activate)) \
  X(offsetof(legd_controller_api, update)) \
  X(offsetof(legd_controller_api, deactivate)) \
  X(offsetof(legd_controller_api, destroy)) \
  X(offsetof(legd_controller_api, param_count)) \
  X(offsetof(legd_controller_api, param_describe)) \
  X(offsetof(legd_controller_api, param_get)) \
  X(offsetof(legd_controller_api, param_set))

#ifdef __cplusplus
extern "C" {
#endif
/** Writes the list, as compiled by C, into out[0..capacity); returns its length. */
size_t legd_test_c_layout(size_t* out, size_t capacity);
/** The layout strings, for messages. */
const char* legd_test_c_layout_name(size_t index);
#ifdef __cplusplus
}
#endif

#endif
