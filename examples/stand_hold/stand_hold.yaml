# stand_hold's configuration (legd --plugin-config, or controller.config in legd.yaml).
# One "key: value" per line, '#' comments; both keys optional.
kp: 300.0   # [Nm/rad] joint stiffness, [0, 500]
kd: 2.0     # [Nm s/rad] joint damping, [0, 20]
