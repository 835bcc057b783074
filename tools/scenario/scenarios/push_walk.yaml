# push_walk (issue 11, "takes pushes"): pushes while walking at 0.1 m/s, at 16 start times
# across one gait cycle (2.8 s today) counted from the third lift-off of LH (the first leg
# of the crawl's order; a gait-phase trigger, so the start times follow the plan of any
# plugin), for each of: 60 N for 0.3 s in +x, -x, +y, -y, and 40 N for 1 s in +y, -y
# (96 cases). Estimated state, model error on. Pass = no fall; the sweep passes at 95 %
# survived (issue 11's bar; goal 100 %). Every falling case is listed with why.
# --short: 4 start times a quarter cycle apart x the six pushes (24 cases).
#   legd-scenario tools/scenario/scenarios/push_walk.yaml --jobs 2 --output-dir /tmp/push
name: push_walk
duration: 14.0        # the latest push ends at 6.95 + 2.625 + 1 s = 10.6 s; 3.4 s to recover
short_duration: 14.0
seed: 1
state: estimated
model_error: {mass: 0.10, com: 0.02, inertia: 0.10}
stop_on_fall: true
commands:
  - {t: 0.0, mode: stand}
  - {t: 1.0, mode: walk, vx: 0.1}
disturbances:
  - {at: {foot: LH, event: lift_off, nth: 3}, delay: 0.0, type: push, force: [60, 0, 0], duration: 0.3}
metrics:
  - {name: fall, kind: fall}
  - {name: fall_time, kind: fall_time}
  - {name: qp_failures, kind: qp_failures}
  - {name: ez_max, kind: max, of: e_z, from: 1.0}
  - {name: ez_min, kind: min, of: e_z, from: 1.0}
  - {name: slip, kind: slip, from: 1.0}
  - {name: stance_lost, kind: stance_lost, from: 1.0}
criteria:
  - {metric: fall, max: 0}
sweep:
  grid:
    - name: push
      set: ['disturbances[0].force', 'disturbances[0].duration']
      values: [[[60, 0, 0], 0.3], [[-60, 0, 0], 0.3], [[0, 60, 0], 0.3], [[0, -60, 0], 0.3],
               [[0, 40, 0], 1.0], [[0, -40, 0], 1.0]]
      labels: [+x60N0.3s, -x60N0.3s, +y60N0.3s, -y60N0.3s, +y40N1s, -y40N1s]
    - name: start
      set: 'disturbances[0].delay'
      range: {from: 0.0, step: 0.175, count: 16}
      short_range: {from: 0.0, step: 0.7, count: 4}
  min_pass_rate: 95
