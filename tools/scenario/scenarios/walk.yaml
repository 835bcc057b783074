# walk (issue 4): static crawl on flat ground, 0.1 m/s forward for 20 s. No fall, torso
# height RMS error < 1 cm, heading drift < 5 deg; the mean speed over the whole walk
# (start from rest included) >= 0.1 m/s. Default controller configuration (compensation off).
# In ctest (label scenario) with --short: 3 crawl cycles, the same criteria.
name: walk
duration: 21.0        # walk from 1 s to 21 s
short_duration: 9.4   # walk 8.4 s = 3 crawl cycles (period 2.8 s)
seed: 1
initial_state: standing
robot_config: config/legd.yaml
controller_config: controllers/impedance_qp/impedance_qp.yaml
commands:
  - {t: 0.0, mode: stand}
  - {t: 1.0, mode: walk, vx: 0.1}
compensation:
  - {t: 0.0, enabled: false}
metrics:
  - {name: fall, kind: fall, from: 0.0, to: end}
  - {name: height_rms, kind: ez_rms, from: 1.0, to: end}
  - {name: heading_drift, kind: heading_drift, from: 1.0, to: end}
  - {name: speed, kind: speed, from: 1.0, to: end}          # whole walk, start-up included
  - {name: speed_after_first_cycle, kind: speed, from: 3.8, to: end}  # reported only
  - {name: position_error_rms, kind: position_error_rms, from: 1.0, to: end}
  - {name: qp_failures, kind: qp_failures, from: 0.0, to: end}
criteria:
  - {metric: fall, max: 0}
  - {metric: height_rms, max: 10.0}
  - {metric: heading_drift, max: 5.0}
  - {metric: speed, min: 0.1}
