# Tests of daemon/app (the daemon's tick and its telemetry). Host-only: in-memory buses.
if(NOT TARGET legd::daemon_app OR NOT TARGET legd::sim_can OR NOT TARGET impedance_qp)
  return()
endif()
legd_add_controller_plugin(test_plugin_hold_fault SOURCES plugins/hold_fault.cpp)
legd_add_controller_plugin(test_plugin_misbehave SOURCES plugins/misbehave.cpp)

# A test of the daemon's tick with the simulated robot (sim_harness.hpp).
#   legd_daemon_sim_test(<name> <source>... PLUGINS <plugin targets it loads> [THREADS])
# THREADS: label threads, for the TSan job: the plugin runs on the daemon's plugin worker,
# handed each call by the tick. The TSan job takes test_daemon_threads (tick, worker, LCM
# threads, reloads), which needs no impedance_qp, so that build compiles none of the
# controller. Not test_plugin_containment: its plugin that segfaults on the worker
# (caught by the daemon's handler, the worker parked) hung under TSan's own signal
# handling (no report, 10 min asleep); it runs under ASan+UBSan.
function(legd_daemon_sim_test name)
  cmake_parse_arguments(ARG "THREADS" "" "PLUGINS" ${ARGN})
  set(labels daemon)
  if(ARG_THREADS)
    list(APPEND labels threads)
  endif()
  legd_add_test(${name} SOURCES ${ARG_UNPARSED_ARGUMENTS}
    LIBS legd::daemon_app legd::sim_can legd::sim legd::dynamics_urdf legd::test_support
    LABELS ${labels} TIMEOUT 600)
  target_compile_definitions(${name} PRIVATE
    LEGD_TEST_IMPEDANCE_QP="$<TARGET_FILE:impedance_qp>"
    LEGD_TEST_HOLD_FAULT="$<TARGET_FILE:test_plugin_hold_fault>"
    LEGD_TEST_MISBEHAVE="$<TARGET_FILE:test_plugin_misbehave>")
  add_dependencies(${name} ${ARG_PLUGINS})
endfunction()

set(legd_all_test_plugins impedance_qp test_plugin_hold_fault test_plugin_misbehave)
legd_daemon_sim_test(test_daemon_sim daemon_sim_test.cpp daemon_faults_test.cpp PLUGINS ${legd_all_test_plugins})
legd_daemon_sim_test(test_controller_switch controller_switch_test.cpp PLUGINS ${legd_all_test_plugins})
legd_daemon_sim_test(test_plugin_containment plugin_containment_test.cpp PLUGINS test_plugin_misbehave)

# Who may command: the daemon's LCM socket takes datagrams from this host only.
legd_add_test(test_lcm_sources SOURCES lcm_source_test.cpp LIBS legd::daemon_app NETNS TIMEOUT 60 LABELS daemon)
# The systemd watchdog means "the loop is alive": a fake NOTIFY_SOCKET counts WATCHDOG=1.
legd_add_test(test_loop_watchdog SOURCES loop_watchdog_test.cpp LIBS legd::daemon_app TIMEOUT 60
              LABELS daemon threads)

# The daemon's threads together (the tick, the LCM threads, reloads from the main thread):
# label threads, for the TSan job; over udpm inside tools/netns-run's namespace.
legd_add_test(test_daemon_threads SOURCES threads_test.cpp
  LIBS legd::daemon_app legd::sim_can legd::sim legd::dynamics_urdf legd::test_support
  NETNS LABELS daemon threads TIMEOUT 600)
target_compile_definitions(test_daemon_threads PRIVATE LEGD_TEST_IMPEDANCE_QP=""
                           LEGD_TEST_HOLD_FAULT="$<TARGET_FILE:test_plugin_hold_fault>")
add_dependencies(test_daemon_threads test_plugin_hold_fault)
