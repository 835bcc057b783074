# payload_walk (issue 11 item 4, the paper's Fig. 6 as printed): a 10 kg payload (unknown
# to the controller) on the torso at 1 s, the crawl at 0.1 m/s from 2 s uncompensated
# (sagging, but walking), compensation (eq. 29) switched on at 9.2 s while walking, with
# load_walk_controller.yaml's one re-latch. Estimated state, model error on: the estimate
# F_hat then carries the payload and the model error together, so its target is the
# unknown weight -(true mass - URDF mass) g (the payload alone: -98.1 N; with seed 1's
# model error: -100.4 N).
# Pass: no fall, after compensation (17.8 s-end) mean |e_z| < 5 mm and F_hat_z within 10 %
# of the unknown weight. Sagged 102 mm by 10 kg, more than the walk's max_sag (0.07 m), the
# walk holds on four feet until the compensation lifts the torso (it walks sagged up to
# about 6 kg: docs/results.md), then walks on.
name: payload_walk
duration: 37.8        # 20 s walking after compensation (17.8 to 37.8 s)
short_duration: 23.4  # 5.6 s (two cycles) after compensation
seed: 1
state: estimated
model_error: {mass: 0.10, com: 0.02, inertia: 0.10}
stop_on_fall: true
controller_config: tools/scenario/scenarios/load_walk_controller.yaml
commands:
  - {t: 0.0, mode: stand}
  - {t: 2.0, mode: walk, vx: 0.1}
disturbances:
  - {t: 1.0, type: payload, mass: 10.0, p_B: [0, 0, 0.1]}
compensation:
  - {t: 0.0, enabled: false}
  - {t: 9.2, enabled: true}
metrics:
  - {name: walk.ez_before, kind: mean, of: e_z, from: 4.4, to: 9.2}
  - {name: walk.fhat_z_before, kind: mean, of: fhat_z, from: 4.4, to: 9.2}
  - {name: walk.ez_after, kind: mean, of: e_z, from: 17.8, to: end}
  - {name: walk.ez_abs_mean_after, kind: abs_mean, of: e_z, from: 17.8, to: end}
  - {name: walk.fhat_z_after, kind: mean, of: fhat_z, from: 17.8, to: end}
  - {name: unknown_weight, kind: unknown_weight, from: 17.8, to: end}
  - {name: walk.speed, kind: speed_along_command, from: 2.0, to: end}
  - {name: stance_lost, kind: stance_lost, from: 1.0}
  - {name: fall, kind: fall}
  - {name: fall_time, kind: fall_time}
  - {name: qp_failures, kind: qp_failures}
criteria:
  - {metric: fall, max: 0}
  - {metric: walk.ez_abs_mean_after, max: 5.0}
  - {metric: walk.fhat_z_after, target_metric: unknown_weight, rel_tol: 0.10}
