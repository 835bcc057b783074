# impedance_qp: the whole-body controller of Xin et al. 2020 (Cartesian impedance in the
# motion space of projected inverse dynamics + one QP) and its plugin. docs/controller.md.
find_package(yaml-cpp REQUIRED)

# The blocks (projection, impedance, QP, controller), testable on their own; the gait is
# legd::locomotion (controllers/locomotion).
legd_add_library(impedance_qp_core STATIC
  SOURCES src/projection.cpp src/impedance.cpp src/contact_qp.cpp
          src/controller.cpp src/config.cpp src/ground.cpp
  DEPS legd::dynamics legd::qp legd::locomotion legd::controller_api Eigen3::Eigen
  PRIVATE_DEPS yaml-cpp)

# The plugin the daemon and the simulator load (libimpedance_qp.so).
legd_add_controller_plugin(impedance_qp SOURCES src/plugin.cpp
  DEPS legd::impedance_qp_core legd::dynamics_urdf yaml-cpp)
