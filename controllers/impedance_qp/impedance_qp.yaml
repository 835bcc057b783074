# impedance_qp: default configuration (docs/controller.md). Every key is optional; the
# values below are the defaults. Units in brackets; ranges are checked at configure.
torso:
  # Table 3 of the paper (carrying-weight experiment); Table 2 has z 500 / 90.
  stiffness: [1000, 800, 1000, 200, 200, 200]  # K_d [N/m x3 (world x, y, z), Nm/rad x3], [0, 1e5]
  damping: [250, 250, 250, 10, 10, 10]         # D_d [N s/m x3, Nm s/rad x3], [0, 1e4]
  height: 0.45                                 # [m] base origin above the mean foot height, [0.2, 0.7]
swing:
  stiffness: [250, 250, 250]                   # K_d of a swing foot [N/m], Table 3
  damping: [20, 20, 20]                        # D_d [N s/m], Table 3
contact:
  mu: 0.6                     # friction coefficient of the QP's pyramid, [0.01, 2]
  normal: [0, 0, 1]           # contact normal, world (unit, z > 0): tilt it for slopes; a tilted
                              #   normal also makes the walk run on that plane (terrain below)
  min_normal_force: 10.0      # [N] unilateral constraint n.lambda >= this, [0, 200]
  inscribed_pyramid: false    # true: pyramid edges at mu/sqrt(2) (inside the cone)
  friction_reserve: 10.0      # [N] friction only from the normal force beyond this: |f_t| <= mu (f_n - this); 0: plain pyramid, [0, 200]
  hold_stiffness: 0.0         # [N/m] internal forces drive a stance foot that slid back to its foothold (target +k slide); 0: off, [0, 1e5]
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
terrain:
  # Used only when contact.normal is tilted: the walk then runs in a ground frame on the
  # plane through the feet at activation, normal contact.normal (docs/controller.md,
  # "Slopes"); with the level normal these keys change nothing.
  torso_alignment: 1.0        # of the slope the torso's orientation target follows (1: parallel to the plane), [0, 1]
  com_shift: 1.0              # the walk balances the COM's projection along the normal (0) ... its gravity projection (1), [0, 1]
  shift_time: 1.0             # [s] after activation the shift is blended in over this (minimum jerk), [0, 20]
gait:
  # The closed-loop static walk (controllers/locomotion, docs/controller.md "Static walk").
  # These defaults are the ones the envelope sweep validates (docs/results.md); a change
  # of timing, strides or envelope should be swept again (tools/scenario/scenarios/walk_grid.yaml).
  # ---- timing ----
  period: 2.8                 # [s] longest cycle (four swings): slow walking, [min_period, 20]
  min_period: 1.6             # [s] shortest cycle, [0.4, period]
  stride: 0.24                # [m] largest foot travel per cycle forward/backward; the period shrinks with speed to keep it
  stride_lateral: 0.13        # [m] ... sideways (an ellipse with stride)
  four_feet_fraction: 0.5     # of each leg's slot with all four feet down, [0.05, 0.9]
  step_height: 0.08           # [m] swing apex
  # ---- balance (ZMP preview of the COM, lift-off gating) ----
  zmp_margin: 0.06            # [m] ZMP reference inset in each support triangle
  zmp_lead: 0.25              # of a four-feet phase: the ZMP reference is on the next triangle this early
  zmp_delay: 0.0              # of a four-feet phase: ... and leaves the last one this late
  zmp_about_reference: true   # ZMP points nearest the reference centroid (false: the feet's centroid)
  zmp_smoothing: 3            # passes moving each ZMP point toward its neighbours, [0, 10]
  lift_zmp_margin: 0.015      # [m] the plan's ZMP to the triangle edge before a lift-off
  min_margin: 0.02            # [m] measured COM to support-triangle edge before a leg may lift
  capture_margin: 0.0         # [m] the same for the measured capture point c + c'/omega
  plan_tolerance: 0.02        # [m] where the plan's own margins are smaller, the measured ones may lag them by this
  hold_dwell: 0.3             # [s] while a lift-off is held, the plan expects it this far ahead
  max_sag: 0.07               # [m] no lift-off while the torso is this far below its height target (an unknown load)
  emergency_margin: 0.025     # [m] measured capture point's margin in the swing's triangle this far below the plan's: the swing lands now
  plan_follow: 0.08           # [m] the COM plan is kept within this of the measured COM
  com_height: 0.44            # [m] COM above the feet in the preview's cart-table model
  start_time: 0.6             # [s] least four-feet phase when a walk starts from a stand
  preview: {dt: 0.01, horizon: 1.6, q: 1.0, r: 1.0e-6}   # ZMP preview control [s, s, 1/m^2, s^6/m^2]
  # ---- footholds ----
  capture_gain: 1.0           # foothold shift per metre of capture-point error (measured - planned) ...
  capture_deadband: 0.02      # [m] ... beyond this deadband
  max_correction: 0.12        # [m] largest such shift
  retarget_until: 0.7         # of a swing: the foothold is fixed from here on
  max_lead: 0.1               # [m] reference centroid (integral of the command) to the feet's centroid
  foot_offset: [0.40, 0.246]  # [m] |x|, |y| of the nominal footholds about the centroid, heading frame
  order: [LH, LF, RH, RF]     # swing order
  square_up_threshold: 0.03   # [m] a walk from a stance this far off nominal steps in place first
  # ---- contact ----
  touchdown_after: 0.5        # of a swing: a measured contact from here on ends it
  touchdown_height: 0.03      # [m] a measured contact counts within this of the expected ground
  touchdown_depth: 0.02       # [m] with contact sensing, a swing aims this far below the expected ground
  touchdown_speed: 0.15       # [m/s] a touch-down counts once the foot moves slower than this
  approach_height: 0.0        # [m] a swing ends straight down from this high above the ground (horizontal motion done); 0: none, [0, 0.1]
  approach_speed: 0.0         # [m/s] ... at this speed (its time at most a quarter of the swing); 0: none, [0, 2]
  touchdown_margin: 0.05      # [s] a late swing: the plan expects the foot down this long after its trajectory ends
  blocked_gap: 0.01           # [m] a descending swing foot held this far above its trajectory has met the ground
  reach_depth: 0.06           # [m] a swing that finds no ground reaches this far below its foothold
  reach_speed: 0.2            # [m/s] ... at this speed
  land_time: 0.12             # [s] an early (emergency) landing
  contact_loss_ticks: 400     # a stance foot without measured contact this many ticks ...
  loss_distance: 0.03         # [m] ... and this far off its foothold is re-placed
  unload_time: 0.1            # [s] a foot is unloaded over this before its lift-off
  load_time: 0.05             # [s] ... and loaded over this after its touch-down
  # Declared command envelope (read-only parameters envelope.*; docs/plugin-api.md): a
  # command (vx, vy, w) with sqrt((vx/Vx)^2 + (vy/Vy)^2 + (w/W)^2) > 1 is scaled into it
  # (Vx = vx_forward or vx_backward by the sign of vx).
  envelope: {vx_forward: 0.15, vx_backward: 0.10, vy: 0.08, yaw_rate: 0.2}   # [m/s, m/s, m/s, rad/s]
