# controller_common: what every plugin of a floating-base robot does with the host's data:
# its URDF as a legd::dynamics model in the host's joint order, and the generalized state
# (q, v) of a tick. Used by hqp; impedance_qp's plugin does the same in its own lines.
legd_add_library(controller_common STATIC
  SOURCES src/robot_state.cpp
  DEPS legd::dynamics legd::controller_api Eigen3::Eigen
  PRIVATE_DEPS legd::dynamics_urdf)
