# legd-scenario: scenario files (scenarios/*.yaml) run on legd::sim with a controller
# plugin loaded through legd::controller_loader. docs/scenarios.md describes them.
# Needs the controllers component (the plugin and its loader).
if(NOT TARGET impedance_qp OR NOT TARGET legd::controller_loader)
  return()
endif()
find_package(yaml-cpp REQUIRED)

legd_add_executable(legd-scenario SOURCES src/main.cpp src/scenario.cpp
  DEPS legd::sim legd::config legd::controller_loader yaml-cpp Eigen3::Eigen)
target_compile_definitions(legd-scenario PRIVATE
  LEGD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  LEGD_SCENARIO_DEFAULT_PLUGIN="$<TARGET_FILE:impedance_qp>")
add_dependencies(legd-scenario impedance_qp)
