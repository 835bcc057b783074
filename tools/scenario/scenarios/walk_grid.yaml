# walk_grid (issue 11, "the whole envelope"): the crawl commanded over a 5 x 5 x 5 grid of
# (vx, vy, yaw rate) spanning the envelope the gait is to declare: vx in [-0.15, 0.25] m/s,
# vy in [-0.15, 0.15] m/s, yaw rate in [-0.6, 0.6] rad/s (the box's corners lie outside
# the envelope's ellipsoid: the runner clamps them into the plugin's declared envelope,
# as the daemon does, and reports it). 60 s each, walking from 1 s, with the estimator on
# the simulator's noisy sensors and a perturbed robot (model error, seeded).
# Pass per case: no fall, no failed QP, speed along the commanded direction within 20 % of
# the (clamped) command, heading drift below 10 deg/min, both measured from 5 s (after the
# first cycle and a half). A tumble is not travel: distance counts only while not fallen.
# The sweep passes at 100 % (issue 11). Full: 125 cases; --short: 3 x 3 x 3, 30 s each (12 s
# left too short a window for the speed and heading metrics: 81 % with no fall).
#   legd-scenario tools/scenario/scenarios/walk_grid.yaml --jobs 2 --output-dir /tmp/grid
name: walk_grid
duration: 60.0
short_duration: 30.0
seed: 1
state: estimated
model_error: {mass: 0.10, com: 0.02, inertia: 0.10}
stop_on_fall: true
commands:
  - {t: 0.0, mode: stand}
  - {t: 1.0, mode: walk, vx: 0.0, vy: 0.0, yaw_rate: 0.0}
metrics:
  - {name: fall, kind: fall}
  - {name: fall_time, kind: fall_time}
  - {name: qp_failures, kind: qp_failures}
  - {name: speed_ratio, kind: speed_ratio, from: 5.0}
  - {name: speed_along_command, kind: speed_along_command, from: 5.0}
  - {name: command_speed, kind: command_speed, from: 5.0}
  - {name: heading_drift_rate, kind: heading_drift_rate, from: 5.0}
  - {name: height_rms, kind: rms, of: e_z, from: 1.0}
  - {name: ez_max, kind: max, of: e_z, from: 1.0}
  - {name: slip, kind: slip, from: 1.0}
  - {name: stance_lost, kind: stance_lost, from: 1.0}
  - {name: estimate_velocity_error_rms, kind: estimate_velocity_error_rms, from: 1.0}
criteria:
  - {metric: fall, max: 0}
  - {metric: qp_failures, max: 0}
  - {metric: speed_ratio, min: 0.8, max: 1.2}
  - {metric: heading_drift_rate, max: 10.0}
sweep:
  grid:
    - {name: vx, set: 'commands[1].vx', values: [-0.15, -0.075, 0.0, 0.125, 0.25], short_values: [-0.15, 0.0, 0.25]}
    - {name: vy, set: 'commands[1].vy', values: [-0.15, -0.075, 0.0, 0.075, 0.15], short_values: [-0.15, 0.0, 0.15]}
    - {name: yaw, set: 'commands[1].yaw_rate', values: [-0.6, -0.3, 0.0, 0.3, 0.6], short_values: [-0.6, 0.0, 0.6]}
  min_pass_rate: 100
