# daemon/app: the legd daemon. legd::daemon_app is its real-time tick (DaemonCore) and
# its LCM threads, as a library so that tests and the tick benchmark run the same code;
# `legd` is the program (docs/daemon.md, "The program").
if(NOT TARGET legd::controller_loader OR NOT TARGET legd::drivers_robot)
  return()
endif()
find_package(PkgConfig REQUIRED)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)

legd_add_library(daemon_app STATIC
  SOURCES src/daemon.cpp src/plugin_runner.cpp src/loop_watchdog.cpp src/telemetry.cpp src/lcm_bridge.cpp src/request_script.cpp
  DEPS legd::daemon_core legd::estimator legd::drivers_robot legd::drivers legd::controller_loader
       legd::lcmtypes legd::config legd::dynamics legd::common Threads::Threads PkgConfig::SYSTEMD)

legd_add_executable(legd SOURCES src/main.cpp
  DEPS legd::daemon_app legd::dynamics_urdf legd::common legd::cli legd::paths PkgConfig::SYSTEMD)
