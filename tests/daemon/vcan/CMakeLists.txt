# The daemon end to end over vcan (label vcan): the real binaries, inside tools/vcan-run
# (user-mode Linux where the kernel has no CAN; the daemon then runs --lockstep). They
# take the lock legd_daemon_uml: two such guests at once starve each other's lock step.
if(NOT TARGET legd OR NOT TARGET legd-sim OR NOT TARGET legd-ctl OR NOT TARGET legd-can-replay)
  return()
endif()
set(vcan_run ${PROJECT_SOURCE_DIR}/tools/vcan-run)

# legd_daemon_vcan_test(NAME COMMAND...): inside tools/vcan-run -n 4, label vcan, the lock.
function(legd_daemon_vcan_test name)
  add_test(NAME ${name} COMMAND ${vcan_run} -n 4 --timeout 900 -- ${ARGN})
  set_tests_properties(${name} PROPERTIES LABELS "vcan;daemon" TIMEOUT 1000 RESOURCE_LOCK legd_daemon_uml)
endfunction()

# The main job as `./legd.sh sim` runs it (tools/sim-main.sh, which starts its own
# vcan-run): stand up from lying, walk 0.2 m, refused parameter requests, sit down
# (legd-ctl and legd-tune over LCM, the estimator in the loop); its output stamped as it
# arrives: never silent for more than 10 s; the summary's outputs exist.
if(TARGET legd-plot AND TARGET legd-spy AND TARGET legd-tune)
  add_test(NAME test_daemon_mission_vcan
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/main_job_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} 0.2)
  set_tests_properties(test_daemon_mission_vcan PROPERTIES LABELS "vcan;daemon" TIMEOUT 1000
                       RESOURCE_LOCK legd_daemon_uml)
endif()

# A recorded run replayed: the daemon sends exactly the recorded commands.
legd_daemon_vcan_test(test_daemon_replay_vcan ${CMAKE_CURRENT_SOURCE_DIR}/replay_test.sh ${PROJECT_BINARY_DIR}
                      ${PROJECT_SOURCE_DIR})

# Faults over vcan: a silent drive damps within 10 ms; a NaN plugin output never reaches the bus.
if(TARGET test_plugin_hold_fault)
  legd_daemon_vcan_test(test_daemon_faults_vcan ${CMAKE_CURRENT_SOURCE_DIR}/faults_test.sh ${PROJECT_BINARY_DIR}
                        ${PROJECT_SOURCE_DIR})
endif()

# Bad LCM requests and controller reloads (SIGHUP) against the running daemon.
if(TARGET legd::lcm_tools AND TARGET legd-tune)
  legd_add_executable(legd-test-bad-requests SOURCES bad_requests.cpp DEPS legd::lcm_tools)
  legd_daemon_vcan_test(test_daemon_requests_vcan ${CMAKE_CURRENT_SOURCE_DIR}/requests_test.sh ${PROJECT_BINARY_DIR}
                        ${PROJECT_SOURCE_DIR})
endif()

# Issue 14 over vcan: the watchdog through a stalled log and an LCM flood, bus-off and
# ENOBUFS through the kernel, a hung and a crashed plugin ended by SIGTERM.
if(TARGET test_plugin_misbehave AND TARGET legd-spy AND TARGET legd-tune)
  legd_add_executable(legd-test-safety-helper SOURCES safety_helper.cpp DEPS legd::lcmtypes)
  legd_daemon_vcan_test(test_daemon_safety_vcan ${CMAKE_CURRENT_SOURCE_DIR}/safety_test.sh ${PROJECT_BINARY_DIR}
                        ${PROJECT_SOURCE_DIR})
endif()

# Issue 15 over vcan: the daemon SIGSTOPped and SIGKILLed while standing: the drives damp
# within the watchdog's time and stay so until re-armed; a restart comes back only through
# DAMPING and STAND_UP. legd-test-dead-host plays the drives' time that goes on.
legd_add_executable(legd-test-dead-host SOURCES dead_host.cpp DEPS legd::drivers legd::config)
legd_daemon_vcan_test(test_daemon_kill_vcan ${CMAKE_CURRENT_SOURCE_DIR}/kill_test.sh ${PROJECT_BINARY_DIR}
                      ${PROJECT_SOURCE_DIR})
