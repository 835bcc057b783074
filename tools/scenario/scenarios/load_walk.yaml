# load while walking (issue 4, paper Fig. 5-6, walking part): 5 kg added to the torso at
# 1 s (unknown to the controller), crawl 0.1 m/s from 2 s without compensation, then
# compensation switched on through the plugin parameter while walking (at 9.2 s). The
# estimate is averaged over one gait cycle (latch_window = gait.period) and latched
# (12.0 s), ramped in (12.5 s), and, with the one re-latch of load_walk_controller.yaml,
# averaged again over a cycle at the compensated height 1 s later and latched (16.3 s,
# ramped in by 16.8 s). Reported: e_z and F_hat_z before (4.4-9.2 s) and after (17.8 s-end).
# After: mean |e_z| < 5 mm and F_hat_z within 10 % of the added weight (-5 kg * 9.81 m/s^2 =
# -49.05 N), no fall.
# Why 5 kg and not the 10 kg of load.yaml (docs/results.md, "Scenarios"): with 10 kg
# uncompensated the torso sags 10-14 cm (K_d,z = 1000 N/m), the knee torque bounds (40 Nm)
# bind in every swing and a leg touches the ground at 2.7 s, 0.7 s into the walk, long
# before compensation; 7 kg walks uncompensated but falls about 1 s after the compensation
# has ramped in (the torso rises ~9 cm in mid-crawl); 4-6 kg pass (6 kg needs two
# re-latches). 10 kg is carried when compensation is switched on while standing (load.yaml).
name: load_walk
duration: 37.8        # 20 s walking after compensation (17.8 to 37.8 s)
short_duration: 23.4  # 5.6 s (two cycles) after compensation
seed: 1
initial_state: standing
robot_config: config/legd.yaml
controller_config: tools/scenario/scenarios/load_walk_controller.yaml
commands:
  - {t: 0.0, mode: stand}
  - {t: 2.0, mode: walk, vx: 0.1}
disturbances:
  - {t: 1.0, type: payload, mass: 5.0, p_B: [0, 0, 0.1]}
compensation:
  - {t: 0.0, enabled: false}
  - {t: 9.2, enabled: true}
metrics:
  - {name: walk.ez_before, kind: ez_mean, from: 4.4, to: 9.2}
  - {name: walk.ez_abs_mean_before, kind: abs_ez_mean, from: 4.4, to: 9.2}
  - {name: walk.fhat_z_before, kind: fhat_z_mean, from: 4.4, to: 9.2}
  - {name: walk.ez_after_first_latch, kind: ez_mean, from: 13.5, to: 16.3}
  - {name: walk.fhat_z_after_first_latch, kind: fhat_z_mean, from: 13.5, to: 16.3}
  - {name: walk.ez_after, kind: ez_mean, from: 17.8, to: end}
  - {name: walk.ez_abs_mean_after, kind: abs_ez_mean, from: 17.8, to: end}
  - {name: walk.ez_rms_after, kind: ez_rms, from: 17.8, to: end}
  - {name: walk.fhat_z_after, kind: fhat_z_mean, from: 17.8, to: end}
  - {name: walk.speed, kind: speed, from: 2.0, to: end}
  - {name: fall, kind: fall, from: 0.0, to: end}
  - {name: qp_failures, kind: qp_failures, from: 0.0, to: end}
criteria:
  - {metric: walk.ez_abs_mean_after, max: 5.0}
  - {metric: walk.fhat_z_after, target: -49.05, rel_tol: 0.10}
  - {metric: fall, max: 0}
