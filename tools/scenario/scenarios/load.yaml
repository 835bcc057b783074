# load (issue 4, paper Fig. 5-6): 10 kg added to the torso (unknown to the controller),
# compensation switched on later through the plugin parameter; then walk with it.
# Reported: e_z before and after compensation, standing and walking. After compensation
# mean |e_z| < 5 mm and the estimate F_hat_z within 10 % of the added weight
# (-10 kg * 9.81 m/s^2 = -98.1 N, world z; negative because the load pushes down).
name: load
duration: 26.0        # walking 20 s with the payload (6 to 26 s)
short_duration: 12.0  # walking 6 s
seed: 1
initial_state: standing
robot_config: config/legd.yaml
controller_config: controllers/impedance_qp/impedance_qp.yaml
commands:
  - {t: 0.0, mode: stand}
  - {t: 6.0, mode: walk, vx: 0.1}
disturbances:
  - {t: 1.0, type: payload, mass: 10.0, p_B: [0, 0, 0.1]}
compensation:
  - {t: 0.0, enabled: false}
  - {t: 3.0, enabled: true}
metrics:
  - {name: ez_before, kind: ez_mean, from: 2.0, to: 3.0}
  - {name: fhat_z_before, kind: fhat_z_mean, from: 2.0, to: 3.0}
  - {name: stand.ez_after, kind: ez_mean, from: 4.5, to: 6.0}
  - {name: stand.ez_abs_mean_after, kind: abs_ez_mean, from: 4.5, to: 6.0}
  - {name: stand.fhat_z_after, kind: fhat_z_mean, from: 4.5, to: 6.0}
  - {name: walk.ez_abs_mean_after, kind: abs_ez_mean, from: 7.0, to: end}
  - {name: walk.fhat_z_after, kind: fhat_z_mean, from: 7.0, to: end}
  - {name: walk.speed, kind: speed, from: 6.0, to: end}
  - {name: fall, kind: fall, from: 0.0, to: end}
criteria:
  - {metric: stand.ez_abs_mean_after, max: 5.0}
  - {metric: stand.fhat_z_after, target: -98.1, rel_tol: 0.10}
  - {metric: walk.ez_abs_mean_after, max: 5.0}
  - {metric: walk.fhat_z_after, target: -98.1, rel_tol: 0.10}
  - {metric: fall, max: 0}
