# legd::estimator: the base state estimator (IMU orientation, linear Kalman filter of base
# position and velocity with stance-leg kinematics, contact detector; the wiring a host's loop uses, HostEstimator). docs/estimator.md.
legd_add_library(estimator STATIC
  SOURCES src/base_kf.cpp src/leg_kinematics.cpp src/state_estimator.cpp src/contact_detector.cpp
          src/error_stats.cpp src/host_estimator.cpp
  DEPS legd::dynamics legd::controller_api Eigen3::Eigen)
