# joint_pd test plugin: hold the nominal ANYmal stance (config/README.md) with joint PD.
kp: 80.0          # [Nm/rad]
kd: 2.0           # [Nm s/rad]
ramp_ticks: 0     # [ticks] no blend: hold the posture from the first tick
output: torque    # torque | impedance
posture: [0.0,  0.4, -0.8,    # LF HAA, HFE, KFE [rad]
          0.0,  0.4, -0.8,    # RF
          0.0, -0.4,  0.8,    # LH
          0.0, -0.4,  0.8]    # RH
