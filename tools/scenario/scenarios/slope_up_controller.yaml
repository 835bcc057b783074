# impedance_qp on slope_up.yaml's 30 degree incline (rising towards +x), given by configuration as in the paper (no perception):
# - contact.normal: the slope's, R_y(-30 deg) z = (-sin 30, 0, cos 30); the QP's friction pyramid is
#   about it and the walk runs on the plane it defines (docs/controller.md, "Slopes");
# - contact.mu 0.8 for the floor's 1.0;
# - the torso 0.34 m above the plane (the default 0.45 puts the hind legs near full
#   extension once the COM is over the support), the preview's COM height with it;
# - terrain.com_shift 0.7: the walk balances the point 70 % of the way from the COM's
#   normal projection to its gravity projection; blended in over the first 2 s;
# - qp.tangential_weight 0: the least-tangential-force term would spread the slope's
#   tangential load evenly over lightly and heavily loaded feet (the uphill feet then sit
#   on their pyramid edge from the first tick and the torso rears up);
# - gait.foot_offset x 0.45: the stance the robot starts in (no square-up cycle).
# One file for 10, 20 and 30 degrees up and down (docs/results.md, "Terrain").
contact:
  mu: 0.8
  normal: [-0.5, 0.0, 0.8660254037844386]
torso:
  height: 0.34
qp:
  tangential_weight: 0.0
terrain:
  com_shift: 0.7
  shift_time: 2.0
gait:
  com_height: 0.33
  foot_offset: [0.45, 0.246]
