# impedance_qp: default configuration (docs/controller.md). Every key is optional; the
# values below are the defaults. Units in brackets; ranges are checked at configure.
torso:
  # Table 3 of the paper (carrying-weight experiment); Table 2 has z 500 / 90.
  stiffness: [1000, 800, 1000, 200, 200, 200]  # K_d [N/m x3 (world x, y, z), Nm/rad x3], [0, 1e5]
  damping: [250, 250, 250, 10, 10, 10]         # D_d [N s/m x3, Nm s/rad x3], [0, 1e4]
  height: 0.47                                 # [m] base origin above the mean foot height, [0.2, 0.7]
swing:
  stiffness: [250, 250, 250]                   # K_d of a swing foot [N/m], Table 3
  damping: [20, 20, 20]                        # D_d [N s/m], Table 3
contact:
  mu: 0.6                     # friction coefficient of the QP's pyramid, [0.01, 2]
  normal: [0, 0, 1]           # contact normal, world (unit, z > 0): tilt it for slopes
  min_normal_force: 10.0      # [N] unilateral constraint n.lambda >= this, [0, 200]
  inscribed_pyramid: false    # true: pyramid edges at mu/sqrt(2) (inside the cone)
  foot_radius: 0.031          # [m] foot sphere radius (URDF collision sphere)
  foot_sphere_offset: 0.02325 # [m] sphere centre above the foot frame, along its z
qp:
  regularization: 1.0e-4      # epsilon of the torque-norm term (Hessian of eq. 37 is only PSD)
  tangential_weight: 1.0e-2   # [Nm^2/N^2] least tangential contact force among motion-equivalent torques (0: off)
  swing_null_space: false     # true: the swing-leg null-space QP of eq. (38)-(39)
  torque_limit: 40.0          # [Nm] |tau| per joint (the lower of this and the host's limit)
  lambda_damping: 1.0e-4      # relative damping of the singularity-robust inverse (Lambda_c)
compensation:
  enabled: false              # model-error compensation, eq. (29); a run-time parameter too
  time_constant: 0.05         # [s] low-pass of the estimate F_hat = K_d e
  ramp: 0.5                   # [s] blend-in of the latched estimate (after the latch window)
  # latch_window: [s] walking: F_hat is averaged over this window after switch-on and the
  #   mean latched (eq. 29); default gait.period (one crawl cycle, as configured); 0: the
  #   instantaneous F_hat of the switch-on tick; [0, 20]
  latch_window_stand: 0.1     # [s] the same while standing (gait in its stand phase), [0, 20]
  relatch: 0                  # re-latches after the first (0: latched once, eq. 29 as printed), [0, 10]
  relatch_delay: 1.0          # [s] after a ramp, wait this long before a re-latch window, [0, 20]
gait:
  period: 2.8                 # [s] one crawl cycle (four swings)
  shift_fraction: 0.5         # of each leg's slot spent moving the COM before the swing
  step_height: 0.08           # [m] swing apex
  min_margin: 0.03            # [m] least COM-to-edge distance of a support triangle to lift a leg
  shift_margin: 0.04          # [m] COM-to-edge distance the COM shift aims for
  swing_com_motion: true      # during a swing, move the COM (inside the triangle) toward the next target
  reference_centroid: true    # footholds about the integral of the commanded velocity (no start-up lag)
  max_catch_up: 0.25          # catching up may lengthen a step to (1 + this) v period, [0, 1]
  max_speed: 0.15             # [m/s] commanded planar speed is clamped to this
  max_yaw_rate: 0.5           # [rad/s]
  foot_offset: [0.46, 0.246]  # [m] |x|, |y| of the nominal footholds, heading frame
  order: [LH, LF, RH, RF]     # swing order
