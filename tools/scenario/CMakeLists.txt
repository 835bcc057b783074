# legd-scenario: scenario files (scenarios/*.yaml) run on legd::sim with a controller
# plugin loaded through legd::controller_loader. docs/scenarios.md describes them.
# Needs the controllers component (the plugin and its loader) and the estimator.
if(NOT TARGET impedance_qp OR NOT TARGET legd::controller_loader OR NOT TARGET legd::estimator)
  return()
endif()
find_package(yaml-cpp REQUIRED)

# The runner as a library (the tests use its loader, triggers, metrics and sweeps).
add_library(legd_scenario_runner STATIC
  src/scenario.cpp src/events.cpp src/envelope.cpp src/metrics.cpp src/host.cpp src/output.cpp
  src/report.cpp src/sweep.cpp)
add_library(legd::scenario_runner ALIAS legd_scenario_runner)
legd_target_defaults(legd_scenario_runner)
target_include_directories(legd_scenario_runner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(legd_scenario_runner PUBLIC legd::sim legd::config legd::controller_loader
  legd::estimator legd::dynamics_urdf yaml-cpp Eigen3::Eigen)

legd_add_executable(legd-scenario SOURCES src/main.cpp DEPS legd::scenario_runner legd::cli legd::paths)
target_compile_definitions(legd-scenario PRIVATE
  LEGD_SCENARIO_DEFAULT_PLUGIN="$<TARGET_FILE:impedance_qp>")
add_dependencies(legd-scenario impedance_qp)
