# A sweep with a known failing case (tests/tools/scenario, sweep_known_failure): standing,
# a 0.3 s sideways push of 0 N (stands) and of 900 N (270 N s: it falls). The sweep must
# report a 50 % pass rate and name case 2 with its failed criterion and why.
name: sweep_known_failure
duration: 2.5
seed: 1
commands:
  - {t: 0.0, mode: stand}
disturbances:
  - {t: 0.5, type: push, force: [0, 0, 0], duration: 0.3}
stop_on_fall: true
metrics:
  - {name: fall, kind: fall}
  - {name: ez_max, kind: abs_max, of: e_z}
criteria:
  - {metric: fall, max: 0}
sweep:
  grid:
    - name: push
      set: 'disturbances[0].force'
      values: [[0, 0, 0], [0, 900, 0]]
      labels: [none, sideways_900N]
