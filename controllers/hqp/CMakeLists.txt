# hqp: the HQP baseline of Xin et al. 2020, section 5.1 (De Lasa et al. 2010 with the
# dimension reduction of Herzog et al. 2016) and its plugin. docs/hqp.md.
# It reads its YAML with legd::config's checked reader and shares the dynamics terms, the
# contact points, the task targets and the friction rows with impedance_qp.
if(NOT TARGET legd::config OR NOT TARGET legd::impedance_qp_core)
  message(STATUS "controllers/hqp: needs the config component and impedance_qp; skipped")
  return()
endif()

legd_add_library(hqp_core STATIC
  SOURCES src/hierarchy.cpp src/controller.cpp src/gait_adapter.cpp src/config.cpp
  DEPS legd::impedance_qp_core legd::qp legd::locomotion legd::dynamics legd::controller_api Eigen3::Eigen
  PRIVATE_DEPS legd::config)

# The plugin the daemon and legd-scenario load (libhqp.so).
legd_add_controller_plugin(hqp SOURCES src/plugin.cpp
  DEPS legd::hqp_core legd::controller_common)
