# Tests of tools/canlog: candump's log format, the in-process recorder, the replayer.
if(TARGET legd_canlog)
  legd_add_test(test_canlog_format SOURCES log_format_test.cpp capture_test.cpp
                LIBS legd::canlog legd::test_support)
  if(TARGET legd_sim_can)
    # The replayer against a recorded session of the simulated robot (in-memory buses).
    legd_add_test(test_canlog_replay SOURCES replayer_test.cpp
                  LIBS legd::canlog legd::sim_can legd::drivers_robot legd::config
                       legd::test_support)
  endif()
endif()

# candump interop inside tools/vcan-run (user-mode Linux where the kernel has no CAN):
# legd-can-record's log equals candump -L's and canplayer plays it back; candump -L's log
# of the daemon is replayed by legd-can-replay, the daemon sending the same commands.
if(TARGET legd-can-record AND TARGET legd-can-replay)
  add_test(NAME test_candump_record_vcan
           COMMAND ${PROJECT_SOURCE_DIR}/tools/vcan-run -n 2 --timeout 280 --
                   ${CMAKE_CURRENT_SOURCE_DIR}/candump_record_test.sh ${PROJECT_BINARY_DIR})
  set_tests_properties(test_candump_record_vcan PROPERTIES LABELS "vcan;canlog" TIMEOUT 300)
  if(TARGET legd AND TARGET legd-sim AND TARGET impedance_qp)
    add_test(NAME test_candump_replay_vcan
             COMMAND ${PROJECT_SOURCE_DIR}/tools/vcan-run -n 4 --timeout 580 --
                     ${CMAKE_CURRENT_SOURCE_DIR}/candump_replay_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
    set_tests_properties(test_candump_replay_vcan PROPERTIES LABELS "vcan;canlog" TIMEOUT 600
                         RESOURCE_LOCK legd_daemon_uml)
  endif()
endif()
