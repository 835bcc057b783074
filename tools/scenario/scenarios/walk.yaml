# walk (issue 4): static walk on flat ground, 0.1 m/s forward for 20 s. No fall, torso
# height RMS error < 1 cm, heading drift < 5 deg; the mean speed after the first cycle
# >= 0.095 m/s. (The daemon's stand posture puts the feet 6 cm further out than the walk's
# nominal stance, so the walk's first cycle steps in place onto it (square-up, 2.8 s
# from 1.6 s): the whole-walk speed is reported, not judged.) Default controller configuration (compensation off).
# In ctest (label scenario) with --short: 3 crawl cycles, the same criteria.
name: walk
duration: 21.0        # walk from 1 s to 21 s
short_duration: 12.4  # walk 11.4 s: the square-up cycle and three walking cycles (2.4 s at 0.1 m/s)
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
  - {name: speed, kind: speed, from: 1.0, to: end}          # whole walk, square-up included: reported only
  - {name: speed_after_first_cycle, kind: speed, from: 5.0, to: end}
  - {name: position_error_rms, kind: position_error_rms, from: 1.0, to: end}
  - {name: qp_failures, kind: qp_failures, from: 0.0, to: end}
criteria:
  - {metric: fall, max: 0}
  - {metric: height_rms, max: 10.0}
  - {metric: heading_drift, max: 5.0}
  - {metric: speed_after_first_cycle, min: 0.095}
