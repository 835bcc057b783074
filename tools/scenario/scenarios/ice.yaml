# ice (issue 12, the paper's Fig. 7): walking on synthetic ice. The floor's friction is
# 0.22 (PTFE sheets in the paper); the controller's QP is told mu 0.2 (the paper: it needs
# <= 0.2 not to slip). Crawl at 0.1 m/s from 1 s for 3 m (32 s), estimated state, model
# error on. Pass: no fall, 3 m covered along the command (full run only), total
# stance-foot slip < 20 mm (simulator truth: for each contact of each foot, the net slide
# of its contact point from touch-down to lift-off, rolling excluded, summed; slip_path,
# reported, is the path length, with the soft contacts' back-and-forth creep).
# ice_mu03.yaml is the same walk with controller mu 0.3 (reported: the slipping the paper
# warns of). --short: 10 s. The controller's touch-down for the slippery floor (each
# swing ends straight down onto its foothold, a lower step) is ice_controller.yaml's.
name: ice
duration: 33.0
short_duration: 10.0
seed: 1
state: estimated
model_error: {mass: 0.10, com: 0.02, inertia: 0.10}
stop_on_fall: true
controller_config: tools/scenario/scenarios/ice_controller.yaml
ground: {friction: 0.22}
controller_params:
  - {name: contact.mu, value: 0.2}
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
criteria:
  - {metric: fall, max: 0}
  - {metric: distance, min: 3.0, full_only: true}
  - {metric: slip, max: 20.0}
