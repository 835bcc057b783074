# walk_long (issue 11): the crawl at 0.1 m/s for 120 s, estimated state, model error on.
# Pass: no fall, heading drift < 10 deg over the walk. --short: 20 s.
name: walk_long
duration: 121.0
short_duration: 21.0
seed: 1
state: estimated
model_error: {mass: 0.10, com: 0.02, inertia: 0.10}
stop_on_fall: true
commands:
  - {t: 0.0, mode: stand}
  - {t: 1.0, mode: walk, vx: 0.1}
metrics:
  - {name: fall, kind: fall}
  - {name: fall_time, kind: fall_time}
  - {name: qp_failures, kind: qp_failures}
  - {name: heading_drift, kind: heading_drift, from: 1.0}
  - {name: heading_drift_rate, kind: heading_drift_rate, from: 1.0}
  - {name: distance, kind: distance, along: command, from: 1.0}
  - {name: stance_lost, kind: stance_lost, from: 1.0}
  - {name: speed_ratio, kind: speed_ratio, from: 3.8}
  - {name: height_rms, kind: rms, of: e_z, from: 1.0}
  - {name: estimate_velocity_error_rms, kind: estimate_velocity_error_rms, from: 1.0}
criteria:
  - {metric: fall, max: 0}
  - {metric: heading_drift, max: 10.0}
