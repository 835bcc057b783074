name: minimal
duration: 1.0
commands:
  - {t: 0.0, mode: stand}
  - {t: 0.5, mode: walk, vx: 0.1, vy: -0.05, yaw_rate: 0.2}
disturbances:
  - {type: push, t: 0.2, duration: 0.1, force: [10, 0, 0], torque: [0, 0, 1]}
  - {type: payload, t: 0.3, mass: 2.0, p_B: [0.1, 0, 0.05]}
compensation:
  - {t: 0.0, enabled: true}
metrics:
  - {name: fall, kind: fall}
  - {name: speed, kind: speed, from: 0.5, to: end}
criteria:
  - {metric: fall, max: 0}
  - {metric: speed, target: 0.1, rel_tol: 0.5}
