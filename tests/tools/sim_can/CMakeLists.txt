# Tests of tools/sim_can: the simulated robot on the bus, with RobotInterface as the host.
if(TARGET legd_sim_can)
  # Over in-memory bus pairs: any host.
  legd_add_test(test_sim_can SOURCES sim_can_test.cpp
                LIBS legd::sim_can legd::drivers_robot legd::config legd::test_support)
endif()

# Over vcan0..vcan3 (tools/vcan-run; user-mode Linux here): the simulated robot in a
# thread and legd-sim as a child, the in-process recorder, canplayer and log2asc
# (can-utils), our replayer in-process and legd-can-replay as a child. One guest boot.
if(TARGET legd_sim_can AND TARGET legd_canlog)
  legd_add_test(test_sim_can_vcan VCAN 4 SOURCES sim_can_vcan_test.cpp
                LIBS legd::sim_can legd::canlog legd::drivers_robot legd::config
                     legd::test_support Threads::Threads)
  target_compile_definitions(test_sim_can_vcan PRIVATE
    LEGD_SIM_EXE="$<TARGET_FILE:legd-sim>"
    LEGD_CAN_RECORD_EXE="$<TARGET_FILE:legd-can-record>"
    LEGD_CAN_REPLAY_EXE="$<TARGET_FILE:legd-can-replay>")
  add_dependencies(test_sim_can_vcan legd-sim legd-can-record legd-can-replay)
endif()
