# load while walking (issue 4, paper Fig. 5-6, walking part): 10 kg added to the torso at
# 1 s (unknown to the controller), crawl 0.1 m/s from 2 s without compensation, then
# compensation switched on through the plugin parameter while walking (at 9.2 s).
# Reported: e_z and F_hat_z before (4.4-9.2 s) and after (10.4 s-end).
# After: mean |e_z| < 5 mm and F_hat_z within 10 % of the added weight (-98.1 N).
# Not in ctest: it fails, a limitation of the controller (docs/results.md, "Scenarios"): with
# 10 kg uncompensated the torso sags 10-13 cm (K_d,z = 1000 N/m), the knee torque bounds
# (40 Nm) bind in every swing and the robot falls within ~1.8 s of walking; switching the
# once-latched compensation (eq. 29) on while walking latches the instantaneous K_d e,
# which the gait's own torso errors and the payload transient corrupt.
name: load_walk
duration: 30.4        # 20 s walking after compensation (10.4 to 30.4 s)
short_duration: 15.2  # 4.8 s after compensation
seed: 1
initial_state: standing
robot_config: config/legd.yaml
controller_config: controllers/impedance_qp/impedance_qp.yaml
commands:
  - {t: 0.0, mode: stand}
  - {t: 2.0, mode: walk, vx: 0.1}
disturbances:
  - {t: 1.0, type: payload, mass: 10.0, p_B: [0, 0, 0.1]}
compensation:
  - {t: 0.0, enabled: false}
  - {t: 9.2, enabled: true}
metrics:
  - {name: walk.ez_before, kind: ez_mean, from: 4.4, to: 9.2}
  - {name: walk.ez_abs_mean_before, kind: abs_ez_mean, from: 4.4, to: 9.2}
  - {name: walk.fhat_z_before, kind: fhat_z_mean, from: 4.4, to: 9.2}
  - {name: walk.ez_after, kind: ez_mean, from: 10.4, to: end}
  - {name: walk.ez_abs_mean_after, kind: abs_ez_mean, from: 10.4, to: end}
  - {name: walk.fhat_z_after, kind: fhat_z_mean, from: 10.4, to: end}
  - {name: walk.speed, kind: speed, from: 2.0, to: end}
  - {name: fall, kind: fall, from: 0.0, to: end}
  - {name: qp_failures, kind: qp_failures, from: 0.0, to: end}
criteria:
  - {metric: walk.ez_abs_mean_after, max: 5.0}
  - {metric: walk.fhat_z_after, target: -98.1, rel_tol: 0.10}
  - {metric: fall, max: 0}
