# Tests of tools/canlog: candump's log format, the in-process recorder, the replayer.
if(TARGET legd_canlog)
  legd_add_test(test_canlog_format SOURCES log_format_test.cpp
                LIBS legd::canlog legd::test_support)
  if(TARGET legd_sim_can)
    # The replayer against a recorded session of the simulated robot (in-memory buses).
    legd_add_test(test_canlog_replay SOURCES replayer_test.cpp
                  LIBS legd::canlog legd::sim_can legd::drivers_robot legd::config
                       legd::test_support)
  endif()
endif()
