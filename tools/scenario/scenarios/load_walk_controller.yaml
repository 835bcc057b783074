# impedance_qp configuration of load_walk.yaml: the defaults (impedance_qp.yaml; every key
# is optional, an absent key has its default) with one re-latch of the compensation
# (docs/controller.md, "Disturbance estimation and compensation"): switched on while
# walking, the estimate of the sagged crawl is latched first, then averaged and latched
# again over one gait cycle at the compensated height.
compensation:
  relatch: 1
