
robot:
  urdf: robot/anymal_b.urdf
  joint_order: [LF_HAA, LF_HFE, LF_KFE,
                RF_HAA, RF_HFE, RF_KFE,
                LH_HAA, LH_HFE, LH_KFE,
                RH_HAA, RH_HFE, RH_KFE]

can:
  buses:
    can0:
      fd: true
      nominal_bitrate: 1000000
      data_bitrate: 5000000
    can1:
      fd: true
      nominal_bitrate: 1000000
      data_bitrate: 5000000
    can2:
      fd: true
      nominal_bitrate: 1000000
      data_bitrate: 5000000
    can3:
      fd: true
      nominal_bitrate: 1000000
      data_bitrate: 5000000
  joints:
    LF_HAA: {bus: can0, node_id: 1}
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
  imu: {bus: can0, node_id: 10}

drives:
  limits:
    torque: 40.0
    velocity: 15.0
    position: {lower: -9.42, upper: 9.42}
  joints:
    LF_KFE: {position: {lower: -2.8, upper: 0.2}}
    RH_HAA: {torque: 30.0, velocity: 10.0}
  watchdog_timeout_ms: 20
  torque_rate_limit: 12000.0

loop:
  rate_hz: 400
  rt_priority: 80
  cpu_affinity: []
  development_run: false
  overrun_limit: 10
  reply_deadline_us: 1500

controller:
  plugin: libimpedance_qp.so
  config: ../controllers/impedance_qp/impedance_qp.yaml

gains:
  stand_up:
    kp: {HAA: 300.0, HFE: 300.0, KFE: 300.0}
    kd: {HAA: 2.0, HFE: 2.0, KFE: 2.0}
  damping:
    kd: {HAA: 1.0, HFE: 1.0, KFE: 1.0}

lcm:
  url: "udpm://239.255.76.67:7667?ttl=0"
  channels:
    LEGD_STATE: {decimation: 1}
    LEGD_COMMAND: {decimation: 1}
    LEGD_STATUS: {decimation: 40}

daemon:
  stand_posture: [0.0, 0.4, -0.8,
                  0.0, 0.4, -0.8,
                  0.0, -0.4, 0.8,
                  0.0, -0.4, 0.8]
  stand_up_duration: 3.0
  sit_down_duration: 3.0
  max_reply_age_ticks: 2
  fault_status_bits: [over_temperature, over_current, supply_voltage, encoder_fault]
  command_timeout: 0.25
  requests:
    max_age_ms: 500
    max_future_ms: 10
    max_vx: 1.5
    max_vy: 1.0
    max_yaw_rate: 2.0

estimator:
  accel_noise_density: 0.1
  foot_stance_random_walk: 0.01
  kinematic_position_std: 0.005
  kinematic_velocity_std: 0.03
  use_foot_height: true
  foot_height_std: 0.02
  foot_height_in_stance: 0.00775

logging:
  level: debug
