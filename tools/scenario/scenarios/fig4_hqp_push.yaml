# fig4_hqp_push (issue 12, paper Fig. 4): the push of fig4_push.yaml on the HQP baseline
# with its Table 2 gains (controllers/hqp/hqp.yaml: K_d,z = 40 1/s^2, an acceleration
# gain). Its estimate K_d,z e_z (status.disturbance_wrench, as the paper computes it) is
# reported; the paper's is 1.6 for a 30 N push: the gains do not map to forces. Run with
#   legd-scenario fig4_hqp_push.yaml --plugin <build>/controllers/hqp/libhqp.so
name: fig4_hqp_push
duration: 10.0
short_duration: 10.0  # the same: the soft Table 2 gains settle in seconds
seed: 1
initial_state: standing
robot_config: config/legd.yaml
controller_config: controllers/hqp/hqp.yaml
commands:
  - {t: 0.0, mode: stand}
disturbances:
  - {t: 3.0, type: push, force: [0, 0, -30], torque: [0, 0, 0], duration: 4.0}
metrics:
  - {name: kz_ez_before, kind: kz_ez_mean, from: 2.0, to: 3.0}
  - {name: kz_ez_push, kind: kz_ez_mean, from: 5.5, to: 7.0}
  - {name: ez_push, kind: ez_mean, from: 5.5, to: 7.0}
  - {name: fhat_z_push, kind: fhat_z_mean, from: 5.5, to: 7.0}
  - {name: fall, kind: fall, from: 0.0, to: end}
criteria:
  - {metric: fall, max: 0}
