# stand (issue 4): stand still for 10 s. Torso position error RMS < 5 mm, orientation
# error RMS < 0.5 deg, measured after a 1 s settle.
name: stand
duration: 10.0
short_duration: 4.0
seed: 1
initial_state: standing
robot_config: config/legd.yaml
controller_config: controllers/impedance_qp/impedance_qp.yaml
commands:
  - {t: 0.0, mode: stand}
compensation:
  - {t: 0.0, enabled: false}
metrics:
  - {name: position_error_rms, kind: position_error_rms, from: 1.0, to: end}
  - {name: orientation_error_rms, kind: orientation_error_rms, from: 1.0, to: end}
  - {name: ez_abs_mean, kind: abs_ez_mean, from: 1.0, to: end}
  - {name: fall, kind: fall, from: 0.0, to: end}
  - {name: qp_failures, kind: qp_failures, from: 0.0, to: end}
criteria:
  - {metric: position_error_rms, max: 5.0}
  - {metric: orientation_error_rms, max: 0.5}
  - {metric: fall, max: 0}
