# Tests of legd::drivers. Host tests run anywhere; `VCAN` tests run through tools/vcan-run
# (natively in a network namespace where the kernel has vcan, else in user-mode Linux).

legd_add_test(test_can_frame SOURCES can_frame_test.cpp error_frame_test.cpp LIBS legd::drivers)
legd_add_test(test_socket_can_open SOURCES socket_can_open_test.cpp LIBS legd::drivers)
legd_add_test(test_socket_can_vcan VCAN 1 SOURCES socket_can_vcan_test.cpp
              LIBS legd::drivers legd::test_support)
legd_add_test(test_socket_can_faults VCAN 2 SOURCES socket_can_faults_test.cpp
              LIBS legd::drivers)

# tools/vcan-run itself: the interfaces exist, and the command's status and output come back.
add_test(NAME vcan_run_makes_interfaces
         COMMAND ${LEGD_VCAN_RUN} -n 2 -- sh -c
                 "ip -o link show vcan1 | grep -E 'UP.* mtu 72 ' && ! ip link show vcan2")
add_test(NAME vcan_run_carries_status
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/vcan_run_test.sh ${LEGD_VCAN_RUN})
# The same through native mode (a network namespace), nested in a first vcan-run.
add_test(NAME vcan_run_native_mode
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/vcan_run_test.sh ${LEGD_VCAN_RUN} native)
# A hung command is killed after --timeout, with exit status 124.
add_test(NAME vcan_run_times_out
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/vcan_run_timeout_test.sh ${LEGD_VCAN_RUN})
# Output streams while the command runs; a process left behind does not hold vcan-run.
add_test(NAME vcan_run_streams_output
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/vcan_run_stream_test.sh ${LEGD_VCAN_RUN})
set_tests_properties(vcan_run_makes_interfaces vcan_run_carries_status vcan_run_native_mode
                     vcan_run_times_out vcan_run_streams_output
                     PROPERTIES LABELS vcan TIMEOUT 300)

# legd's CAN protocol, the drive-side watchdog model and the in-memory bus: any host.
legd_add_test(test_protocol_codec SOURCES protocol_codec_test.cpp LIBS legd::drivers)
legd_add_test(test_drive_watchdog SOURCES drive_watchdog_test.cpp LIBS legd::drivers)
legd_add_test(test_in_memory_bus SOURCES in_memory_bus_test.cpp
              LIBS legd::drivers legd::test_support)

# What needs the configuration: bus budget (and its CLI), robot interface.
if(TARGET legd_drivers_robot)
  legd_add_test(test_bus_budget SOURCES bus_budget_test.cpp
                LIBS legd::drivers_robot legd::test_support)
  legd_add_test(test_robot_interface SOURCES robot_interface_test.cpp
                LIBS legd::drivers_robot legd::test_support)
  legd_add_test(test_robot_interface_vcan VCAN 4 SOURCES robot_interface_vcan_test.cpp
                LIBS legd::drivers_robot legd::test_support Threads::Threads)

  # legd-bus-budget: FIGURE lines and exit 0 for the default config; exit 1 and the
  # reason for an overloaded one. (The exit status is echoed: with a pass regex ctest
  # ignores it.)
  add_test(NAME bus_budget_cli_default
           COMMAND sh -c "\"$1\" --config \"$2\"; echo \"exit=$?\"" sh
                   $<TARGET_FILE:legd-bus-budget> ${PROJECT_SOURCE_DIR}/config/legd.yaml)
  set_tests_properties(bus_budget_cli_default PROPERTIES PASS_REGULAR_EXPRESSION
    "^FIGURE can.bus_load.can0 [0-9.]+ %\nFIGURE can.bus_load.can1 [0-9.]+ %\nFIGURE can.bus_load.can2 [0-9.]+ %\nFIGURE can.bus_load.can3 [0-9.]+ %\nexit=0\n$")
  add_test(NAME bus_budget_cli_overloaded
           COMMAND sh -c "\"$1\" --config \"$2\" 2>&1; echo \"exit=$?\"" sh
                   $<TARGET_FILE:legd-bus-budget>
                   ${CMAKE_CURRENT_SOURCE_DIR}/data/overloaded_one_bus.yaml)
  set_tests_properties(bus_budget_cli_overloaded PROPERTIES PASS_REGULAR_EXPRESSION
    "FIGURE can.bus_load.can0 [0-9.]+ %.*CAN bus can0: worst-case load [0-9.]+ % .*over the 80 % limit.*exit=1")
endif()
