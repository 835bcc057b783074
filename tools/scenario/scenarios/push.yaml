# push (issue 4, paper Fig. 4): 30 N down on the standing torso, compensation off. The
# spring force K_d,z e_z must be within +-10 % of the push (-30 N: e = x - x_d is negative
# when pushed down), averaged over the last part of the push once settled.
name: push
duration: 8.0
short_duration: 4.0
seed: 1
initial_state: standing
robot_config: config/legd.yaml
controller_config: controllers/impedance_qp/impedance_qp.yaml
commands:
  - {t: 0.0, mode: stand}
disturbances:
  - {t: 1.0, type: push, force: [0, 0, -30], torque: [0, 0, 0], duration: 2.5}
compensation:
  - {t: 0.0, enabled: false}
metrics:
  - {name: kz_ez_before, kind: kz_ez_mean, from: 0.5, to: 1.0}
  - {name: kz_ez_push, kind: kz_ez_mean, from: 2.5, to: 3.5}
  - {name: ez_push, kind: ez_mean, from: 2.5, to: 3.5}
  - {name: fhat_z_push, kind: fhat_z_mean, from: 2.5, to: 3.5}
  - {name: fall, kind: fall, from: 0.0, to: end}
criteria:
  - {metric: kz_ez_push, target: -30.0, rel_tol: 0.10}
  - {metric: fall, max: 0}
