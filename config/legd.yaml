# legd.yaml: the daemon's default configuration for an ANYmal-B-class quadruped.
#
# Everything that is not the robot description (that is the URDF). Loaded and checked by
# legd::config::load_config (config/README.md lists every key, its unit and its range).
# Every key is checked: a key the loader does not know is an error, not silently ignored.
# Relative paths are relative to the directory of this file.

robot:
  urdf: robot/anymal_b.urdf        # path to the URDF (relative to this file)
  # Joint order everywhere (config, dynamics, CAN, LCM): LF, RF, LH, RH; per leg HAA,
  # HFE, KFE. Every movable URDF joint appears here exactly once.
  joint_order: [LF_HAA, LF_HFE, LF_KFE,
                RF_HAA, RF_HFE, RF_KFE,
                LH_HAA, LH_HFE, LH_KFE,
                RH_HAA, RH_HFE, RH_KFE]

can:
  # One bus per leg, CAN FD. The key is legd's name for the bus; `interface` is the
  # SocketCAN network interface (defaults to the key; the simulator uses vcan0..vcan3).
  buses:
    can0:
      fd: true                     # CAN FD frames (false: classic CAN 2.0)
      nominal_bitrate: 1000000     # [bit/s] arbitration phase
      data_bitrate: 5000000        # [bit/s] FD data phase (only with fd: true)
    can1:
      fd: true                     # CAN FD frames
      nominal_bitrate: 1000000     # [bit/s]
      data_bitrate: 5000000        # [bit/s]
    can2:
      fd: true                     # CAN FD frames
      nominal_bitrate: 1000000     # [bit/s]
      data_bitrate: 5000000        # [bit/s]
    can3:
      fd: true                     # CAN FD frames
      nominal_bitrate: 1000000     # [bit/s]
      data_bitrate: 5000000        # [bit/s]
  # Each joint's drive: its bus and node id ([1, 127], unique on its bus, IMU included).
  joints:
    LF_HAA: {bus: can0, node_id: 1}   # node id: dimensionless
    LF_HFE: {bus: can0, node_id: 2}
    LF_KFE: {bus: can0, node_id: 3}
    RF_HAA: {bus: can1, node_id: 1}
    RF_HFE: {bus: can1, node_id: 2}
    RF_KFE: {bus: can1, node_id: 3}
    LH_HAA: {bus: can2, node_id: 1}
    LH_HFE: {bus: can2, node_id: 2}
    LH_KFE: {bus: can2, node_id: 3}
    RH_HAA: {bus: can3, node_id: 1}
    RH_HFE: {bus: can3, node_id: 2}
    RH_KFE: {bus: can3, node_id: 3}
  imu: {bus: can0, node_id: 10}       # the CAN IMU: bus and node id [1, 127]

drives:
  # Limits the daemon enforces on every command, for every joint unless overridden below.
  limits:
    torque: 40.0                   # [Nm] |command torque| <= this (drive's command limit)
    velocity: 15.0                 # [rad/s] |joint velocity| above this stops the robot
    position: {lower: -9.42, upper: 9.42}   # [rad] joint position bounds
  # Per-joint overrides of `limits` (same keys, each optional), e.g.
  #   LF_KFE: {position: {lower: -2.8, upper: 0.2}}
  joints: {}
  watchdog_timeout_ms: 20          # [ms] drive stops itself when commands stop this long
  # [Nm/s] max change of command torque: 30 Nm per tick at 400 Hz. A guard against wild
  # outputs, not a filter: impedance_qp steps up to 23 Nm in one tick when a foot lifts off
  # (measured, test_daemon_sim), which a tighter limit would reject as a fault.
  torque_rate_limit: 12000.0

loop:
  rate_hz: 400                     # [Hz] control loop rate (period 2500 us)
  rt_priority: 80                  # SCHED_FIFO priority of the RT thread [1, 99]
  cpu_affinity: [1]                # CPU indices the RT thread may run on ([] = any)
  development_run: false           # true: run even if mlockall/SCHED_FIFO/affinity fail
  overrun_limit: 10                # [ticks] consecutive overruns before the safe stop
  reply_deadline_us: 1500          # [us] after a tick's start, drive replies must be in

controller:
  plugin: libimpedance_qp.so       # shared object; a bare name: the plugin directories, then dlopen
  config: ../controllers/impedance_qp/impedance_qp.yaml   # the plugin's own file (opaque here), optional
  update_budget_us: 1000           # [us] a plugin call taking longer is a fault (DAMPING at once)

gains:
  # Joint PD gains of the daemon's own states, per joint kind (the joint name's suffix).
  stand_up:
    # Stiff enough that STAND_UP ends at stand_posture under the robot's weight: at 80 the
    # legs sagged 0.2 rad (HFE 0.31, KFE -1.0, HAA +-0.08 splayed) and the feet slid out to
    # x +-0.55, y +-0.28 from the base, 9 cm beyond impedance_qp's nominal footholds
    # (foot_offset [0.46, 0.246]); the crawl started from that stance falls (test_daemon_sim).
    kp: {HAA: 300.0, HFE: 300.0, KFE: 300.0}   # [Nm/rad]
    kd: {HAA: 2.0, HFE: 2.0, KFE: 2.0}      # [Nm s/rad]
  damping:
    kd: {HAA: 1.0, HFE: 1.0, KFE: 1.0}      # [Nm s/rad] (damping has no stiffness)

lcm:
  url: "udpm://239.255.76.67:7667?ttl=0"    # LCM provider URL; ttl=0: this host only
  remote_commands: false           # true: accept commands from other hosts (false: this host only, via lo)
  # Telemetry channels: publish every `decimation`-th tick [ticks, >= 1].
  channels:
    LEGD_STATE: {decimation: 1}             # 400 Hz
    LEGD_COMMAND: {decimation: 1}           # 400 Hz
    LEGD_STATUS: {decimation: 40}           # 10 Hz

daemon:
  # The daemon's built-in states (docs/daemon.md): STAND_UP interpolates in joint space
  # from the lying posture to this one, SIT_DOWN back.
  stand_posture: [0.0, 0.4, -0.8,    # [rad] LF HAA, HFE, KFE (joint order)
                  0.0, 0.4, -0.8,    # [rad] RF
                  0.0, -0.4, 0.8,    # [rad] LH
                  0.0, -0.4, 0.8]    # [rad] RH
  stand_up_duration: 3.0           # [s] STAND_UP interpolation
  sit_down_duration: 3.0           # [s] SIT_DOWN interpolation
  max_reply_age_ticks: 2           # [ticks] older drive replies are a fault (DAMPING 7.5 ms after the last)
  # Drive status bits that are faults (DAMPING): over_temperature, over_current,
  # supply_voltage, encoder_fault, watchdog_tripped, command_rejected, position_limit, saturated.
  fault_status_bits: [over_temperature, over_current, supply_voltage, encoder_fault]
  command_timeout: 0.25            # [s] a velocity command not renewed this long means stand still
  requests:                        # LCM mode commands and parameter changes
    max_age_ms: 500                # [ms] older requests are refused as stale
    max_future_ms: 10              # [ms] requests dated further ahead are refused
    max_vx: 1.5                    # [m/s] |forward velocity| accepted
    max_vy: 1.0                    # [m/s] |lateral velocity| accepted
    max_yaw_rate: 2.0              # [rad/s] |yaw rate| accepted

estimator:
  # Base state estimator (docs/estimator.md); every key optional, units per key there.
  accel_noise_density: 0.1         # [m/s^2/sqrt(Hz)]
  foot_stance_random_walk: 0.01    # [m/sqrt(s)]
  kinematic_position_std: 0.005    # [m]
  kinematic_velocity_std: 0.03     # [m/s]
  use_foot_height: true            # flat ground: stance feet anchor the height
  foot_height_std: 0.02            # [m]
  foot_height_in_stance: 0.00775   # [m] foot frame above the ground: sphere radius 0.031 - centre offset 0.02325 (URDF)

logging:
  level: info                      # trace, debug, info, warn, error, critical, off
