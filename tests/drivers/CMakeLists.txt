# Tests of legd::drivers. Host tests run anywhere; `VCAN` tests run through tools/vcan-run
# (natively in a network namespace where the kernel has vcan, else in user-mode Linux).

legd_add_test(test_can_frame SOURCES can_frame_test.cpp LIBS legd::drivers)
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
set_tests_properties(vcan_run_makes_interfaces vcan_run_carries_status vcan_run_native_mode
                     vcan_run_times_out
                     PROPERTIES LABELS vcan TIMEOUT 300)
