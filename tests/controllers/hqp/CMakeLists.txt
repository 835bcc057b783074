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

# In the daemon (DaemonCore with the simulated robot, estimator, validator): walks.
if(TARGET legd::daemon_app AND TARGET legd::sim_can)
  legd_add_test(test_hqp_daemon SOURCES daemon_test.cpp
    LIBS legd::daemon_app legd::sim_can legd::sim legd::dynamics_urdf legd::test_support
    LABELS daemon)
  target_include_directories(test_hqp_daemon PRIVATE ${PROJECT_SOURCE_DIR}/tests/daemon/app)
  target_compile_definitions(test_hqp_daemon PRIVATE LEGD_TEST_PLUGIN_HQP="$<TARGET_FILE:hqp>")
  add_dependencies(test_hqp_daemon hqp)
endif()

# In MuJoCo through legd-scenario (label `scenario`): the HQP walks the crawl
# (hqp_walk.yaml, short form: three cycles), and Fig. 4's push on both controllers with the
# Table 2 gains (fig4_push.yaml: impedance_qp's K_d,z e_z within 10 % of 30 N;
# fig4_hqp_push.yaml: the HQP's estimate, reported). tools/scenario/fig4.sh plots the pair.
if(TARGET legd-scenario)
  foreach(run IN ITEMS "hqp_walk|hqp" "fig4_hqp_push|hqp" "fig4_push|impedance_qp")
    string(REPLACE "|" ";" parts "${run}")
    list(GET parts 0 name)
    list(GET parts 1 plugin)
    add_test(NAME scenario.${name}
             COMMAND legd-scenario ${PROJECT_SOURCE_DIR}/tools/scenario/scenarios/${name}.yaml
                     --short --plugin $<TARGET_FILE:${plugin}> --output-dir ${CMAKE_CURRENT_BINARY_DIR}
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(scenario.${name} PROPERTIES TIMEOUT 300 LABELS scenario
                         ENVIRONMENT "LEGD_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  endforeach()
  # The Fig. 4 plot itself: fig4.sh runs both full pushes and writes one PNG; it reads the
  # CSV's columns by name and fails if one is missing (a renamed column shows here).
  add_test(NAME scenario.fig4_plot
           COMMAND ${CMAKE_COMMAND} -DSCRIPT=${PROJECT_SOURCE_DIR}/tools/scenario/fig4.sh
                   -DBUILD=${PROJECT_BINARY_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/fig4
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_fig4.cmake)
  set_tests_properties(scenario.fig4_plot PROPERTIES TIMEOUT 300 LABELS scenario
                       ENVIRONMENT "LEGD_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()
