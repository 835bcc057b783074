# impedance_qp configuration of fig4_push.yaml: the paper's Table 2 gains (stiffness
# comparison with the HQP): torso K_d = diag(1000, 800, 500, 200, 200, 200),
# D_d = diag(250, 250, 90, 10, 10, 10); everything else the defaults (impedance_qp.yaml).
torso:
  stiffness: [1000, 800, 500, 200, 200, 200]
  damping: [250, 250, 90, 10, 10, 10]
