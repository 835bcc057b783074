# hqp: default configuration of the HQP baseline (docs/hqp.md). Every key is optional;
# the values below are the defaults. Units in brackets; ranges are checked at configure.
torso:
  # Table 2 of the paper, HQP column: the gains map errors to accelerations.
  stiffness: [40, 40, 40, 60, 60, 60]  # K_d [1/s^2 x6 (world x, y, z, roll, pitch, yaw)], [0, 1e4]
  damping: [9, 9, 9, 7, 7, 7]          # D_d [1/s x6], [0, 1e3]
  height: 0.45                         # [m] base origin above the mean foot height, [0.2, 0.7]
swing:
  # Not in the paper (Table 2 lists the torso only): ours, critically damped.
  stiffness: [400, 400, 400]           # K_s [1/s^2], [0, 1e4]
  damping: [40, 40, 40]                # D_s [1/s], [0, 1e3]
contact:
  mu: 0.6                     # friction coefficient of the pyramid, [0.01, 2]
  normal: [0, 0, 1]           # contact normal, world (unit, z > 0)
  min_normal_force: 5.0       # [N] unilateral row n.lambda >= this (impedance_qp: 10; 7 or more falls in the crawl, docs/hqp.md), [0, 200]
  inscribed_pyramid: false    # true: pyramid edges at mu/sqrt(2) (inside the cone)
  foot_radius: 0.031          # [m] foot sphere radius
  foot_sphere_offset: 0.02325 # [m] sphere centre above the foot frame, along its z
hqp:
  regularization: 1.0e-9      # relative eps of the task levels' Hessians (A N)'(A N) + eps I, [1e-14, 1e-2]
  tangential_weight: 1.0      # [Nm^2/N^2] w of the last level |tau|^2 + w |tangential forces|^2 (0: least torque alone), [0, 1e4]
  torque_limit: 40.0          # [Nm] |tau| per joint (the lower of this and the host's limit)
estimate:
  time_constant: 0.05         # [s] low-pass of the estimate K_d e (reported, not fed back)
gait:                         # the static walk of impedance_qp.yaml: same keys, same defaults
  period: 2.8
  min_period: 1.6
  stride: 0.24
  stride_lateral: 0.13
  four_feet_fraction: 0.5
  step_height: 0.08
  zmp_margin: 0.06
  min_margin: 0.02
  com_height: 0.44
  square_up_threshold: 0.03
  foot_offset: [0.40, 0.246]
  order: [LH, LF, RH, RF]
  envelope: {vx_forward: 0.15, vx_backward: 0.10, vy: 0.08, yaw_rate: 0.2}
