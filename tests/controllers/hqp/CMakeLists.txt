# Tests of controllers/hqp: each level's constraints, strict priorities against an
# independent lexicographic reference, the controller on the ANYmal model (static
# consistency, an idealised closed loop), zero allocation, and the plugin through the loader.
if(NOT TARGET legd::hqp_core)
  return()
endif()
legd_add_test(test_hqp
  SOURCES hierarchy_test.cpp controller_test.cpp plugin_test.cpp
  LIBS legd::hqp_core legd::dynamics_urdf legd::controller_loader legd::test_support)
target_include_directories(test_hqp PRIVATE ${PROJECT_SOURCE_DIR}/tests/controllers)
target_compile_definitions(test_hqp PRIVATE LEGD_TEST_PLUGIN_HQP="$<TARGET_FILE:hqp>")
add_dependencies(test_hqp hqp)

# The HQP walks the crawl in MuJoCo (tools/scenario/scenarios/hqp_walk.yaml, short form:
# three cycles), through legd-scenario with the hqp plugin. Label `scenario`.
if(TARGET legd-scenario)
  add_test(NAME scenario.hqp_walk
           COMMAND legd-scenario ${PROJECT_SOURCE_DIR}/tools/scenario/scenarios/hqp_walk.yaml
                   --short --plugin $<TARGET_FILE:hqp> --out ${CMAKE_CURRENT_BINARY_DIR}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(scenario.hqp_walk PROPERTIES TIMEOUT 300 LABELS scenario
                       ENVIRONMENT "LEGD_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()
