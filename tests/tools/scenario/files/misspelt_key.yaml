# A scenario with one misspelt key (duratoin, in the push): legd-scenario must refuse it
# with file:line:column and the key path, exit 2 (tests/tools/scenario, misspelt_key).
name: misspelt_key
duration: 2.0
robot_config: config/legd.yaml
controller_config: controllers/impedance_qp/impedance_qp.yaml
commands:
  - {t: 0.0, mode: stand}
metrics:
  - {name: fall, kind: fall}
disturbances:
  - {t: 1.0, type: push, force: [0, 0, -30], duratoin: 0.5}
