/*
 * plugin_api.h: the stable C ABI between legd hosts (the daemon, the simulator) and
 * whole-body controller plugins. Valid C (C11) and C++; plain old data only.
 *
 * A plugin is a shared object that exports exactly one symbol, the entry point
 *
 *     LEGD_PLUGIN_EXPORT const legd_controller_api* legd_controller_entry(void);
 *
 * returning a table of function pointers that carries the ABI version and the sizes of
 * the structs the two sides exchange. The host refuses a plugin whose version or sizes
 * differ from its own (docs/plugin-api.md has the versioning policy, the lifecycle and
 * the real-time rules). Every other symbol of a plugin is hidden.
 *
 * Conventions (docs/conventions.md): SI units; quaternions (w, x, y, z); joint order
 * LF, RF, LH, RH and within a leg HAA, HFE, KFE; foot order LF, RF, LH, RH; names carry
 * frames (W world, z up; B base; I IMU). The exchanged structs hold no pointers, have
 * fixed-size arrays with an actual count, and explicit padding, so C and C++ agree on
 * their layout (asserted at the end of this file).
 *
 * Status: every function returning int32_t returns a LEGD_STATUS_* value (0 = success).
 */
#ifndef LEGD_CONTROLLER_PLUGIN_API_H
#define LEGD_CONTROLLER_PLUGIN_API_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---- Versioning and capacities --------------------------------------------------- */

/** ABI version. Any change to a struct, a constant's meaning, a function signature or a
 *  documented contract in this file increments it; hosts accept only an exact match. */
#define LEGD_CONTROLLER_ABI_VERSION 1u

/** Name of the one exported symbol of a plugin. */
#define LEGD_CONTROLLER_ENTRY_SYMBOL "legd_controller_entry"

#define LEGD_MAX_JOINTS 16      /**< capacity of every per-joint array (12 used on ANYmal) */
#define LEGD_NUM_FEET 4         /**< feet, in the order LF, RF, LH, RH */
#define LEGD_NAME_MAX 48        /**< joint/parameter name capacity, NUL included */
#define LEGD_UNIT_MAX 16        /**< unit string capacity, NUL included */
#define LEGD_DESCRIPTION_MAX 96 /**< parameter description capacity, NUL included */
#define LEGD_PATH_MAX 1024      /**< path capacity, NUL included */

/* ---- Status codes (int32_t) ------------------------------------------------------- */

#define LEGD_STATUS_OK 0               /**< success */
#define LEGD_STATUS_INVALID_ARGUMENT 1 /**< null pointer, index out of bounds, bad count */
#define LEGD_STATUS_OUT_OF_RANGE 2     /**< parameter value outside [min, max] or not integral */
#define LEGD_STATUS_BAD_STATE 3        /**< call not allowed in the current lifecycle state */
#define LEGD_STATUS_CONFIG_ERROR 4     /**< configure failed; error_buf says key and reason */
#define LEGD_STATUS_BAD_INPUT 5        /**< robot state unusable (invalid joint, NaN, ...) */
#define LEGD_STATUS_FAILED 6           /**< no valid output this tick (e.g. QP infeasible) */
#define LEGD_STATUS_READ_ONLY 7        /**< parameter cannot be set at run time */
#define LEGD_STATUS_INTERNAL 8         /**< broken invariant inside the plugin */

/* ---- Enumerations (stored in explicit-width integers) ---------------------------- */

/* legd_command.mode */
#define LEGD_MODE_STAND 0 /**< hold the stance; velocities are ignored */
#define LEGD_MODE_WALK 1  /**< walk with the commanded velocities */

/* legd_controller_output.joint_mode[i] */
#define LEGD_JOINT_MODE_TORQUE 0    /**< drive tracks tau[i]; q_des/dq_des/kp/kd ignored */
#define LEGD_JOINT_MODE_IMPEDANCE 1 /**< drive applies tau + kp (q_des - q) + kd (dq_des - dq) */

/* legd_controller_status.qp_status (the order of legd::qp::Status) */
#define LEGD_QP_NOT_RUN (-1)
#define LEGD_QP_OPTIMAL 0
#define LEGD_QP_INFEASIBLE 1
#define LEGD_QP_MAX_ITERATIONS 2
#define LEGD_QP_NOT_CONVEX 3
#define LEGD_QP_INVALID_INPUT 4
#define LEGD_QP_NUMERICAL_FAILURE 5

/* legd_param_desc.flags */
#define LEGD_PARAM_READ_ONLY 0x1u /**< param_set refuses it (reported for telemetry only) */
#define LEGD_PARAM_INTEGER 0x2u   /**< value must be integral */
#define LEGD_PARAM_BOOLEAN 0x4u   /**< value must be 0 or 1 (min 0, max 1) */

/* ---- Robot description, given once to configure ---------------------------------- */

/** The robot as the host configured it. Strings are NUL-terminated. Valid only during
 *  the configure call: a plugin copies what it keeps. */
typedef struct legd_robot_info {
  char urdf_path[LEGD_PATH_MAX];                    /**< absolute path of the URDF */
  char joint_names[LEGD_MAX_JOINTS][LEGD_NAME_MAX]; /**< in joint order, e.g. "LF_HAA" */
  uint32_t joint_count;                             /**< joints used, <= LEGD_MAX_JOINTS */
  uint32_t reserved0;
  double period;                          /**< [s] nominal tick period (0.0025) */
  double torque_limit[LEGD_MAX_JOINTS];   /**< [Nm] |tau| the host will allow */
  double velocity_limit[LEGD_MAX_JOINTS]; /**< [rad/s] |dq| above which it stops */
  double position_lower[LEGD_MAX_JOINTS]; /**< [rad] joint position bounds */
  double position_upper[LEGD_MAX_JOINTS]; /**< [rad] */
} legd_robot_info;

/* ---- Robot state, given to every update ------------------------------------------- */

/** The IMU's measurement. */
typedef struct legd_imu_state {
  double q_WI[4];     /**< orientation (w, x, y, z) of the IMU frame in world */
  double omega_I[3];  /**< [rad/s] angular velocity, IMU frame */
  double a_I[3];      /**< [m/s^2] specific force, IMU frame: (0, 0, +9.81) at rest, level */
  uint32_t age_ticks; /**< ticks since the sample was taken (0: this tick) */
  uint8_t valid;      /**< 1: fields hold a real sample; 0: ignore them */
  uint8_t reserved[3];
} legd_imu_state;

/** The host's estimate of the floating base (from an estimator, or the simulator). */
typedef struct legd_base_state {
  double p_WB[3];    /**< [m] position of the base origin in world */
  double q_WB[4];    /**< orientation (w, x, y, z), base -> world */
  double v_WB[3];    /**< [m/s] linear velocity of the base origin, world frame */
  double omega_B[3]; /**< [rad/s] angular velocity, base frame (MuJoCo's qvel[3:6]) */
  uint8_t valid;     /**< 1: estimate usable; 0: estimator not converged or lost */
  uint8_t reserved[7];
} legd_base_state;

/** Contact per foot (LF, RF, LH, RH), measured and scheduled. The schedule is an
 *  optional input: a plugin that runs its own gait (impedance_qp does) may ignore it,
 *  and hosts that have no gait generator set schedule_valid = 0. */
typedef struct legd_contact_state {
  double gait_phase;                     /**< [0, 1) phase in the host's gait cycle */
  uint8_t measured[LEGD_NUM_FEET];       /**< 1: foot estimated in contact */
  uint8_t desired_stance[LEGD_NUM_FEET]; /**< 1: schedule wants this foot on the ground */
  uint8_t measured_valid;                /**< 1: measured[] is meaningful */
  uint8_t schedule_valid;                /**< 1: desired_stance[] and gait_phase are set */
  uint8_t reserved[6];
} legd_contact_state;

/** The operator's command, as last validated by the host. */
typedef struct legd_command {
  double v_x;           /**< [m/s] forward velocity, heading frame (base yaw only) */
  double v_y;           /**< [m/s] lateral velocity (left positive), heading frame */
  double yaw_rate;      /**< [rad/s] about world z */
  double height_offset; /**< [m] added to the plugin's nominal torso height, up positive */
  int32_t mode;         /**< LEGD_MODE_STAND or LEGD_MODE_WALK */
  uint32_t reserved;
} legd_command;

/** Everything update sees. `tick` is the controller's only clock: it counts host loop
 *  periods since the host started and advances by the number of periods elapsed (1
 *  normally, more after an overrun), so tick * period is time since start [s]. */
typedef struct legd_robot_state {
  uint64_t tick;        /**< [ticks] the clock; see above */
  double period;        /**< [s] nominal tick period */
  uint32_t joint_count; /**< equals legd_robot_info.joint_count */
  uint32_t reserved0;
  double q[LEGD_MAX_JOINTS];                 /**< [rad] joint positions, joint order */
  double dq[LEGD_MAX_JOINTS];                /**< [rad/s] joint velocities */
  double tau[LEGD_MAX_JOINTS];               /**< [Nm] measured joint torques */
  uint32_t joint_age_ticks[LEGD_MAX_JOINTS]; /**< ticks since the drive last replied */
  uint8_t joint_valid[LEGD_MAX_JOINTS];      /**< 1: q, dq, tau of this joint usable */
  legd_imu_state imu;
  legd_base_state base;
  legd_contact_state contact;
  legd_command command;
} legd_robot_state;

/* ---- Controller output ------------------------------------------------------------ */

/** Telemetry of one update. Fields a plugin does not compute stay as the host preset
 *  them (zero; qp_status LEGD_QP_NOT_RUN). Errors are desired minus actual.
 *  part_time_us: update may not read clocks, so a production plugin leaves these zero;
 *  an instrumented build (benchmarks) may fill them. host_update_time_us is always
 *  written by the host after update returns. */
typedef struct legd_controller_status {
  double qp_cost;                            /**< objective value at the QP solution */
  double disturbance_wrench[6];              /**< [N, N, N, Nm, Nm, Nm] F_hat on the torso, world */
  double torso_position_error[3];            /**< [m] world */
  double torso_orientation_error[3];         /**< [rad] rotation vector of R_WBd R_WB^T, world */
  double torso_velocity_error[6];            /**< [m/s] linear, world; [rad/s] angular, base */
  double swing_foot_error[LEGD_NUM_FEET][3]; /**< [m] world; zero for stance feet */
  double host_update_time_us;                /**< [us] the update call, measured by the host */
  double part_time_us[4];                    /**< [us] plugin-defined parts; see below */
  uint64_t active_set[2];                    /**< bit k (word k / 64): QP constraint k active */
  int32_t qp_status;                         /**< LEGD_QP_* */
  uint32_t qp_iterations;                    /**< active-set changes of the last solve */
  uint32_t active_constraint_count;          /**< number of bits set in active_set */
  int32_t plugin_status;                     /**< plugin-defined code (e.g. gait state) */
  uint8_t contact[LEGD_NUM_FEET];            /**< 1: the controller treated the foot as stance */
  uint8_t compensation_enabled;              /**< 1: disturbance compensation (eq. 29) on */
  uint8_t reserved[3];
} legd_controller_status;

/** What update returns. Before each update the host zeroes the whole struct, sets
 *  joint_count and status.qp_status = LEGD_QP_NOT_RUN, so a plugin writes only what it
 *  uses; every joint defaults to torque mode with zero torque. */
typedef struct legd_controller_output {
  uint32_t joint_count; /**< set by the host; equals the state's */
  uint32_t reserved0;
  double tau[LEGD_MAX_JOINTS];         /**< [Nm] (feed-forward) joint torque */
  double q_des[LEGD_MAX_JOINTS];       /**< [rad] impedance set point */
  double dq_des[LEGD_MAX_JOINTS];      /**< [rad/s] impedance set point */
  double kp[LEGD_MAX_JOINTS];          /**< [Nm/rad] impedance stiffness, >= 0 */
  double kd[LEGD_MAX_JOINTS];          /**< [Nm s/rad] impedance damping, >= 0 */
  uint8_t joint_mode[LEGD_MAX_JOINTS]; /**< LEGD_JOINT_MODE_* */
  legd_controller_status status;
} legd_controller_output;

/* ---- Parameters ------------------------------------------------------------------- */

/** One tunable parameter. Strings are NUL-terminated. The set of parameters and their
 *  indices are fixed from a successful configure until destroy. */
typedef struct legd_param_desc {
  char name[LEGD_NAME_MAX];               /**< unique, [a-z0-9_.], e.g. "torso.kp_z" */
  char unit[LEGD_UNIT_MAX];               /**< e.g. "N/m", "Nm s/rad", "" if none */
  char description[LEGD_DESCRIPTION_MAX]; /**< one line for tools */
  double min;                             /**< smallest accepted value (finite) */
  double max;                             /**< largest accepted value (finite, >= min) */
  double default_value;                   /**< in [min, max] */
  uint32_t flags;                         /**< LEGD_PARAM_* */
  uint32_t reserved;
} legd_param_desc;

/* ---- The function table ------------------------------------------------------------ */

/** A plugin's table. `abi_version` and `sizeof_api` are its first two fields in every ABI
 *  version, so a host can always read them and refuse before touching the rest.
 *
 *  Lifecycle (the host enforces it):
 *    create -> configure -> (activate -> update* -> deactivate)* -> destroy.
 *  configure is called once per instance; a failed configure is followed by destroy.
 *  Not real-time safe (may allocate, read files): create, configure, destroy.
 *  Real-time safe (no allocation, lock, log, throw, system call or clock): activate,
 *  update, deactivate, param_count, param_describe, param_get, param_set. The host calls
 *  these on its real-time thread, param_set only at a tick boundary (between updates).
 *  No function is called concurrently with another on the same instance. No function
 *  may let a C++ exception escape. */
typedef struct legd_controller_api {
  uint32_t abi_version;              /**< LEGD_CONTROLLER_ABI_VERSION of the plugin's build */
  uint32_t sizeof_api;               /**< sizeof(legd_controller_api) */
  uint32_t sizeof_robot_info;        /**< sizeof(legd_robot_info) */
  uint32_t sizeof_robot_state;       /**< sizeof(legd_robot_state) */
  uint32_t sizeof_controller_output; /**< sizeof(legd_controller_output) */
  uint32_t sizeof_param_desc;        /**< sizeof(legd_param_desc) */
  const char* name;                  /**< plugin name, [a-z0-9_], e.g. "impedance_qp" */
  const char* version;               /**< plugin version, e.g. "0.1.0" */

  /** New instance, or NULL when out of memory. Not real-time safe. */
  void* (*create)(void);
  /** Reads the plugin's YAML (config_yaml_path may be NULL or "" if the host has none)
   *  and prepares everything update needs: all allocation happens here. On failure
   *  returns non-zero and writes "<file>:<line>:<col>: <key>: <reason>" (or as much of
   *  it as applies) NUL-terminated into error_buf[error_len]. Not real-time safe. */
  int32_t (*configure)(void* self, const char* config_yaml_path, const legd_robot_info* info,
                       char* error_buf, size_t error_len);
  /** Latches the current state (e.g. the posture to start from). Real-time safe. */
  int32_t (*activate)(void* self, const legd_robot_state* state);
  /** One control step: reads state, writes out. Non-zero: out must not be applied and
   *  the host goes to its safe state. Real-time safe. */
  int32_t (*update)(void* self, const legd_robot_state* state, legd_controller_output* out);
  /** Stops control; the instance can be activated again. Real-time safe. */
  int32_t (*deactivate)(void* self);
  /** Frees the instance (self may be in any state). Not real-time safe. */
  void (*destroy)(void* self);

  /** Number of parameters (valid after configure). Real-time safe. */
  uint32_t (*param_count)(const void* self);
  /** Describes parameter `index` (< param_count). Real-time safe. */
  int32_t (*param_describe)(const void* self, uint32_t index, legd_param_desc* desc);
  /** Current value of parameter `index`. Real-time safe. */
  int32_t (*param_get)(const void* self, uint32_t index, double* value);
  /** Sets parameter `index`, effective from the next update. Refuses a value outside
   *  [min, max] (or non-integral for LEGD_PARAM_INTEGER) with LEGD_STATUS_OUT_OF_RANGE
   *  and a read-only one with LEGD_STATUS_READ_ONLY, changing nothing. Real-time safe. */
  int32_t (*param_set)(void* self, uint32_t index, double value);
} legd_controller_api;

/** Type of the entry point. */
typedef const legd_controller_api* (*legd_controller_entry_fn)(void);

/* ---- The entry point --------------------------------------------------------------- */

/** Marks the entry point for export. Plugins are built with hidden visibility (and the
 *  version script of legd_add_controller_plugin), so this is their only dynamic symbol. */
#define LEGD_PLUGIN_EXPORT __attribute__((visibility("default")))

/** The entry point every plugin defines. Returns a pointer to a table with static
 *  storage duration (never NULL for a working plugin). May be called more than once. */
LEGD_PLUGIN_EXPORT const legd_controller_api* legd_controller_entry(void);

#ifdef __cplusplus
} /* extern "C" */
#endif

/* ---- Layout checks: these numbers are part of ABI version 1 ----------------------- */
/* clang-format off */

#if defined(__cplusplus)
#define LEGD_ABI_ASSERT(cond, msg) static_assert(cond, msg)
#define LEGD_ABI_ALIGNOF(type) alignof(type)
#elif defined(__STDC_VERSION__) && __STDC_VERSION__ >= 201112L
#define LEGD_ABI_ASSERT(cond, msg) _Static_assert(cond, msg)
#define LEGD_ABI_ALIGNOF(type) _Alignof(type)
#else /* C99: a negative array size fails to compile */
#define LEGD_ABI_CAT2(a, b) a##b
#define LEGD_ABI_CAT(a, b) LEGD_ABI_CAT2(a, b)
#define LEGD_ABI_ASSERT(cond, msg) \
  typedef char LEGD_ABI_CAT(legd_abi_assert_line_, __LINE__)[(cond) ? 1 : -1]
#define LEGD_ABI_ALIGNOF(type) offsetof(struct { char c; type t; }, t)
#endif

LEGD_ABI_ASSERT(sizeof(double) == 8, "legd ABI needs 64-bit IEEE doubles");
LEGD_ABI_ASSERT(sizeof(legd_imu_state) == 88, "legd_imu_state layout changed");
LEGD_ABI_ASSERT(sizeof(legd_base_state) == 112, "legd_base_state layout changed");
LEGD_ABI_ASSERT(sizeof(legd_contact_state) == 24, "legd_contact_state layout changed");
LEGD_ABI_ASSERT(sizeof(legd_command) == 40, "legd_command layout changed");
LEGD_ABI_ASSERT(sizeof(legd_robot_state) == 752, "legd_robot_state layout changed");
LEGD_ABI_ASSERT(sizeof(legd_controller_status) == 328, "legd_controller_status layout changed");
LEGD_ABI_ASSERT(sizeof(legd_controller_output) == 992, "legd_controller_output layout changed");
LEGD_ABI_ASSERT(sizeof(legd_param_desc) == 192, "legd_param_desc layout changed");
LEGD_ABI_ASSERT(sizeof(legd_robot_info) == 2320, "legd_robot_info layout changed");
LEGD_ABI_ASSERT(LEGD_ABI_ALIGNOF(legd_robot_state) == 8 &&
                    LEGD_ABI_ALIGNOF(legd_controller_output) == 8,
                "legd ABI structs must be 8-byte aligned");
LEGD_ABI_ASSERT(offsetof(legd_robot_state, q) == 24 && offsetof(legd_robot_state, imu) == 488 &&
                    offsetof(legd_robot_state, command) == 712,
                "legd_robot_state field offsets changed");
LEGD_ABI_ASSERT(offsetof(legd_controller_output, tau) == 8 &&
                    offsetof(legd_controller_output, status) == 664,
                "legd_controller_output field offsets changed");
LEGD_ABI_ASSERT(offsetof(legd_controller_api, abi_version) == 0 &&
                    offsetof(legd_controller_api, sizeof_api) == 4,
                "the first two fields of legd_controller_api are frozen");
#if UINTPTR_MAX == 0xFFFFFFFFFFFFFFFFu
LEGD_ABI_ASSERT(sizeof(legd_controller_api) == 120, "legd_controller_api layout changed (LP64)");
#endif

/* clang-format on */

#endif /* LEGD_CONTROLLER_PLUGIN_API_H */
