# slope_up (issue 12, the paper's Fig. 8): climb a 30 degree slope. The ground rises
# towards +x (slope -30 deg about +y; the robot starts standing on it, aligned with it);
# the controller is given the slope's contact normal (slope_up_controller.yaml: the walk
# on that plane, docs/controller.md "Slopes") and the estimator does not assume flat
# ground (use_foot_height off). impratio 10: MuJoCo's soft friction would otherwise let
# the stance feet creep downhill at about the crawl's speed (docs/simulation.md). Crawl at 0.1 m/s up from
# 1 s, estimated state, model error on. Pass: no fall, 2 m up the slope (distance along
# the command in the ground's plane; full run only). --short: 10 s.
name: slope_up
duration: 24.0
short_duration: 10.0
seed: 1
state: estimated
model_error: {mass: 0.10, com: 0.02, inertia: 0.10}
ground: {slope_deg: -30, slope_axis: [0, 1, 0], friction: 1.0, impratio: 10}
estimator: {use_foot_height: false}
controller_config: tools/scenario/scenarios/slope_up_controller.yaml
stop_on_fall: true
commands:
  - {t: 0.0, mode: stand}
  - {t: 1.0, mode: walk, vx: 0.1}
metrics:
  - {name: fall, kind: fall}
  - {name: fall_time, kind: fall_time}
  - {name: qp_failures, kind: qp_failures}
  - {name: distance, kind: distance, along: command, from: 1.0}
  - {name: slip, kind: slip}
  - {name: stance_lost, kind: stance_lost, from: 1.0}
  - {name: height_rms, kind: rms, of: e_z, from: 1.0}
  - {name: pitch_error_rms, kind: rms, of: e_pitch, from: 1.0}
criteria:
  - {metric: fall, max: 0}
  - {metric: distance, min: 2.0, full_only: true}
