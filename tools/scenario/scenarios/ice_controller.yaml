# impedance_qp configuration of ice.yaml and ice_mu03.yaml (the paper's Fig. 7): the
# defaults (impedance_qp.yaml; every key is optional, an absent key has its default) with
# the slow crawl's touch-down made for a slippery floor (docs/results.md "### Terrain" has
# the measurements): each swing ends straight down from 1 cm above its foothold at
# 0.2 m/s, the horizontal motion done (approach_height, approach_speed), aims 5 mm below
# the expected ground instead of 20 mm, and lifts 5 cm instead of 8 cm, so the foot meets
# the ice at about 0.2 m/s down and not sideways. The approach takes time from the
# horizontal motion: the walk_grid envelope falls with it (faster swings) and it is not a
# default. The scenarios give the QP's mu (controller_params).
gait:
  step_height: 0.05
  touchdown_depth: 0.005
  approach_height: 0.01
  approach_speed: 0.2
