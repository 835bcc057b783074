# fig4_push (issue 12, paper Fig. 4): 30 N down on the standing torso, impedance_qp with
# the Table 2 gains (fig4_impedance_qp.yaml: K_d,z = 500 N/m), compensation off. The
# estimate K_d,z e_z must be within 10 % of the push (paper: 35 N for 30 N), averaged over
# the last 1.5 s of the 4 s push (the Table 2 gains settle slowly: K_d,z 500 N/m, D_d,z
# 90 N s/m). fig4_hqp_push.yaml is the same push on the HQP baseline; tools/scenario/fig4.sh
# runs both and plots them on one figure.
name: fig4_push
duration: 10.0
short_duration: 10.0  # the same: the soft Table 2 gains settle in seconds
seed: 1
initial_state: standing
robot_config: config/legd.yaml
controller_config: tools/scenario/scenarios/fig4_impedance_qp.yaml
commands:
  - {t: 0.0, mode: stand}
disturbances:
  - {t: 3.0, type: push, force: [0, 0, -30], torque: [0, 0, 0], duration: 4.0}
compensation:
  - {t: 0.0, enabled: false}
metrics:
  - {name: kz_ez_before, kind: kz_ez_mean, from: 2.0, to: 3.0}
  - {name: kz_ez_push, kind: kz_ez_mean, from: 5.5, to: 7.0}
  - {name: ez_push, kind: ez_mean, from: 5.5, to: 7.0}
  - {name: fhat_z_push, kind: fhat_z_mean, from: 5.5, to: 7.0}
  - {name: fall, kind: fall, from: 0.0, to: end}
criteria:
  - {metric: kz_ez_push, target: -30.0, rel_tol: 0.10}
  - {metric: fall, max: 0}
