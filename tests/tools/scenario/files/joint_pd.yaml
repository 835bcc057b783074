# test_plugin_joint_pd (tests/controllers/api/plugins/joint_pd.cpp) holding the nominal
# stance with joint impedance at the drives: a plugin with no torso, no QP, no gait.
kp: 300.0
kd: 6.0
output: impedance
posture: [0.0, 0.4, -0.8, 0.0, 0.4, -0.8, 0.0, -0.4, 0.8, 0.0, -0.4, 0.8]
