# ice_mu03 (issue 12, the paper's Fig. 7 caveat): ice.yaml with the controller told mu 0.3
# on the 0.22 floor: the QP allows tangential forces the floor cannot carry and the feet
# slip. Reported, not judged (no criteria): the slip and distance against ice.yaml's
# (the same ice_controller.yaml).
name: ice_mu03
duration: 33.0
short_duration: 10.0
seed: 1
state: estimated
model_error: {mass: 0.10, com: 0.02, inertia: 0.10}
stop_on_fall: true
controller_config: tools/scenario/scenarios/ice_controller.yaml
ground: {friction: 0.22}
controller_params:
  - {name: contact.mu, value: 0.3}
commands:
  - {t: 0.0, mode: stand}
  - {t: 1.0, mode: walk, vx: 0.1}
metrics:
  - {name: fall, kind: fall}
  - {name: fall_time, kind: fall_time}
  - {name: qp_failures, kind: qp_failures}
  - {name: distance, kind: distance, along: command, from: 1.0}
  - {name: slip, kind: slip, from: 0.0}
  - {name: stance_lost, kind: stance_lost, from: 1.0}
  - {name: slip_path, kind: slip_path, from: 0.0}
  - {name: slip_LF, kind: slip, foot: LF}
  - {name: slip_RF, kind: slip, foot: RF}
  - {name: slip_LH, kind: slip, foot: LH}
  - {name: slip_RH, kind: slip, foot: RH}
  - {name: height_rms, kind: rms, of: e_z, from: 1.0}
  - {name: qp_cost_mean, kind: mean, of: qp_cost, from: 1.0}
