# friction_sweep (issue 12, the paper's Fig. 9): the crawl at 0.1 m/s on flat ground with
# mu 1.0 while the controller's QP is told mu 0.5, 0.3, 0.2, 0.1, 0.08: the lower the
# friction it may use, the more the QP trades torso tracking for its friction pyramid.
# Reported per case: z tracking error and QP cost over time (one PNG, friction_sweep.png,
# one panel each, one line per mu: the shape of Fig. 9), their RMS / max / mean. Pass per
# case: no fall (the goal: down to 0.08). Estimated state, model error on.
#   legd-scenario tools/scenario/scenarios/friction_sweep.yaml --jobs 2 --output-dir /tmp/fig9
name: friction_sweep
duration: 21.0
short_duration: 9.4
seed: 1
state: estimated
model_error: {mass: 0.10, com: 0.02, inertia: 0.10}
stop_on_fall: true          # a fallen case's lines end at its fall (the plot stays readable)
controller_params:
  - {name: contact.mu, value: 0.5}
commands:
  - {t: 0.0, mode: stand}
  - {t: 1.0, mode: walk, vx: 0.1}
metrics:
  - {name: fall, kind: fall}
  - {name: fall_time, kind: fall_time}
  - {name: qp_failures, kind: qp_failures}
  - {name: ez_rms, kind: rms, of: e_z, from: 1.0}
  - {name: ez_abs_max, kind: abs_max, of: e_z, from: 1.0}
  - {name: qp_cost_mean, kind: mean, of: qp_cost, from: 1.0}
  - {name: qp_cost_max, kind: max, of: qp_cost, from: 1.0}
  - {name: slip, kind: slip, from: 1.0}
  - {name: stance_lost, kind: stance_lost, from: 1.0}
  - {name: speed_ratio, kind: speed_ratio, from: 3.8}
criteria:
  - {metric: fall, max: 0}
sweep:
  grid:
    - {name: mu, set: 'controller_params[0].value', values: [0.5, 0.3, 0.2, 0.1, 0.08]}
  figure: [e_z, qp_cost]
