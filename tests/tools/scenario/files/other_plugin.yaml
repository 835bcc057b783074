# legd-scenario hosting a plugin other than impedance_qp (tests/tools/scenario,
# other_plugin): test_plugin_joint_pd stands on a joint-impedance hold with the
# estimator's state. It has no torso.kp_z: K_d,z e_z cannot be computed, and the runner
# must say so (its criterion fails) while everything else is measured. Compensation
# switched off, as the paper's scenarios do, is skipped with a note (nothing to switch off).
name: other_plugin
duration: 2.0
state: estimated
model_error: {mass: 0.1, com: 0.02, inertia: 0.1}
controller_config: tests/tools/scenario/files/joint_pd.yaml
commands:
  - {t: 0.0, mode: stand}
compensation:
  - {t: 0.0, enabled: false}
metrics:
  - {name: fall, kind: fall}
  - {name: qp_failures, kind: qp_failures}
  - {name: kz_ez, kind: kz_ez_mean, from: 1.0}
  - {name: slip, kind: slip}
  - {name: estimate_error, kind: estimate_velocity_error_rms, from: 0.5}
criteria:
  - {metric: fall, max: 0}
  - {metric: qp_failures, max: 0}
  - {metric: kz_ez, min: -100}
  - {metric: estimate_error, max: 0.05}
