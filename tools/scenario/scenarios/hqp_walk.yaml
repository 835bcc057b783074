# hqp_walk (issue 12): the HQP baseline (controllers/hqp, docs/hqp.md) walks the static walk
# of walk.yaml: 0.1 m/s forward for 20 s on flat ground, the same walk and criteria, plus no
# failed QP. Run with the hqp plugin:
#   legd-scenario hqp_walk.yaml --plugin <build>/controllers/hqp/libhqp.so
# In ctest (label scenario, tests/controllers/hqp) with --short: 3 crawl cycles. As the
# terrain scenarios: the estimator on the simulator's noisy sensors, the robot perturbed.
name: hqp_walk
duration: 21.0        # walk from 1 s to 21 s
short_duration: 12.4  # the square-up cycle and three walking cycles (walk.yaml's)
seed: 1
state: estimated
model_error: {mass: 0.10, com: 0.02, inertia: 0.10}
initial_state: standing
robot_config: config/legd.yaml
controller_config: controllers/hqp/hqp.yaml
commands:
  - {t: 0.0, mode: stand}
  - {t: 1.0, mode: walk, vx: 0.1}
metrics:
  - {name: fall, kind: fall, from: 0.0, to: end}
  - {name: height_rms, kind: ez_rms, from: 1.0, to: end}
  - {name: heading_drift, kind: heading_drift, from: 1.0, to: end}
  - {name: speed, kind: speed, from: 1.0, to: end}          # square-up included: reported only
  - {name: speed_after_first_cycle, kind: speed, from: 5.0, to: end}
  - {name: position_error_rms, kind: position_error_rms, from: 1.0, to: end}
  - {name: qp_failures, kind: qp_failures, from: 0.0, to: end}
criteria:
  - {metric: fall, max: 0}
  - {metric: height_rms, max: 10.0}
  - {metric: heading_drift, max: 5.0}
  - {metric: speed_after_first_cycle, min: 0.095}
  - {metric: qp_failures, max: 0}
