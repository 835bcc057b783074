# The daemon end to end over vcan (label vcan): the real binaries, inside tools/vcan-run
# (user-mode Linux where the kernel has no CAN; the daemon then runs --lockstep). They
# take the lock legd_daemon_uml: two such guests at once starve each other's lock step.
if(NOT TARGET legd OR NOT TARGET legd-sim OR NOT TARGET legd-ctl OR NOT TARGET legd-can-replay)
  return()
endif()
set(vcan_run ${PROJECT_SOURCE_DIR}/tools/vcan-run)

# Stand up from lying, walk 0.2 m, refused parameter requests, sit down: legd-ctl and
# legd-tune over LCM, the estimator in the loop.
add_test(NAME test_daemon_mission_vcan
         COMMAND ${vcan_run} -n 4 --timeout 900 --
                 ${PROJECT_SOURCE_DIR}/tools/sim-mission.sh ${PROJECT_BINARY_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/mission 0.2 0.1)
set_tests_properties(test_daemon_mission_vcan PROPERTIES LABELS "vcan;daemon" TIMEOUT 1000
                     ENVIRONMENT "LEGD_MISSION_CHECKS=1" RESOURCE_LOCK legd_daemon_uml)

# A recorded run replayed: the daemon sends exactly the recorded commands.
add_test(NAME test_daemon_replay_vcan
         COMMAND ${vcan_run} -n 4 --timeout 900 --
                 ${CMAKE_CURRENT_SOURCE_DIR}/replay_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(test_daemon_replay_vcan PROPERTIES LABELS "vcan;daemon" TIMEOUT 1000
                     RESOURCE_LOCK legd_daemon_uml)

# Faults over vcan: a silent drive damps within 10 ms; a NaN plugin output never reaches the bus.
if(TARGET test_plugin_hold_fault)
  add_test(NAME test_daemon_faults_vcan
           COMMAND ${vcan_run} -n 4 --timeout 900 --
                   ${CMAKE_CURRENT_SOURCE_DIR}/faults_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(test_daemon_faults_vcan PROPERTIES LABELS "vcan;daemon" TIMEOUT 1000
                       RESOURCE_LOCK legd_daemon_uml)
endif()
