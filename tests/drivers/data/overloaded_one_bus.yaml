# A configuration the bus budget must refuse (test data for tests/drivers): the default
# config/legd.yaml with every device on one slow CAN FD bus.

robot:
  urdf: ../../../config/robot/anymal_b.urdf       # path to the URDF (relative to this file)
  # Joint order everywhere (config, dynamics, CAN, LCM): LF, RF, LH, RH; per leg HAA,
  # HFE, KFE. Every movable URDF joint appears here exactly once.
  joint_order: [LF_HAA, LF_HFE, LF_KFE,
                RF_HAA, RF_HFE, RF_KFE,
                LH_HAA, LH_HFE, LH_KFE,
                RH_HAA, RH_HFE, RH_KFE]

can:
  # All twelve drives and the IMU on one CAN FD bus at 1 Mbit/s / 2 Mbit/s: over the
  # bus budget's 80 % limit at 400 Hz (tests/drivers/bus_budget_test.cpp).
  buses:
    can0:
      fd: true
      nominal_bitrate: 1000000
      data_bitrate: 2000000
  joints:
    LF_HAA: {bus: can0, node_id: 1}
    LF_HFE: {bus: can0, node_id: 2}
    LF_KFE: {bus: can0, node_id: 3}
    RF_HAA: {bus: can0, node_id: 4}
    RF_HFE: {bus: can0, node_id: 5}
    RF_KFE: {bus: can0, node_id: 6}
    LH_HAA: {bus: can0, node_id: 7}
    LH_HFE: {bus: can0, node_id: 8}
    LH_KFE: {bus: can0, node_id: 9}
    RH_HAA: {bus: can0, node_id: 10}
    RH_HFE: {bus: can0, node_id: 11}
    RH_KFE: {bus: can0, node_id: 12}
  imu: {bus: can0, node_id: 20}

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
  torque_rate_limit: 4000.0        # [Nm/s] max change of command torque (10 Nm per tick at 400 Hz)

loop:
  rate_hz: 400                     # [Hz] control loop rate (period 2500 us)
  rt_priority: 80                  # SCHED_FIFO priority of the RT thread [1, 99]
  cpu_affinity: [1]                # CPU indices the RT thread may run on ([] = any)
  development_run: false           # true: run even if mlockall/SCHED_FIFO/affinity fail
  overrun_limit: 10                # [ticks] consecutive overruns before the safe stop
  reply_deadline_us: 1500          # [us] after a tick's start, drive replies must be in

controller:
  plugin: liblegd_impedance_qp.so  # shared object; a bare name is searched by dlopen
  config: controllers/impedance_qp.yaml   # the plugin's own file (opaque here), optional

gains:
  # Joint PD gains of the daemon's own states, per joint kind (the joint name's suffix).
  stand_up:
    kp: {HAA: 80.0, HFE: 80.0, KFE: 80.0}   # [Nm/rad]
    kd: {HAA: 2.0, HFE: 2.0, KFE: 2.0}      # [Nm s/rad]
  damping:
    kd: {HAA: 1.0, HFE: 1.0, KFE: 1.0}      # [Nm s/rad] (damping has no stiffness)

lcm:
  url: "udpm://239.255.76.67:7667?ttl=0"    # LCM provider URL; ttl=0: this host only
  # Telemetry channels: publish every `decimation`-th tick [ticks, >= 1].
  channels:
    LEGD_STATE: {decimation: 1}             # 400 Hz
    LEGD_COMMAND: {decimation: 1}           # 400 Hz
    LEGD_STATUS: {decimation: 40}           # 10 Hz

daemon:
  stand_posture: [0.0, 0.4, -0.8, 0.0, 0.4, -0.8, 0.0, -0.4, 0.8, 0.0, -0.4, 0.8]  # [rad]
  stand_up_duration: 3.0           # [s]
  sit_down_duration: 3.0           # [s]
  max_reply_age_ticks: 2           # [ticks]
  fault_status_bits: [over_temperature, over_current, supply_voltage, encoder_fault]
  command_timeout: 0.25            # [s]
  requests: {max_age_ms: 500, max_future_ms: 10, max_vx: 1.5, max_vy: 1.0, max_yaw_rate: 2.0}

logging:
  level: info                      # trace, debug, info, warn, error, critical, off
