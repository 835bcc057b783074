# impedance_qp configuration of load_walk.yaml: the defaults (impedance_qp.yaml; every key
# is optional, an absent key has its default) with one re-latch of the compensation
# (docs/controller.md, "Disturbance estimation and compensation"): switched on while
# walking, the estimate of the sagged crawl is latched first, then averaged and latched
# again over one gait cycle at the compensated height. The re-latch waits 3 s after the
# first ramp: a torso that was held sagged (payload_walk's 10 kg) walks its first steps
# meanwhile, and averaging them (1 s, the default) latched 5 N too much (e_z +6 mm after).
compensation:
  relatch: 1
  relatch_delay: 3.0
