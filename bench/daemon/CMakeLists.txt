# bench_daemon_core: the per-tick cost of legd::daemon_core's real-time parts (output
# validator, safety state machine, SPSC rings, timing histogram) alone and together;
# prints `FIGURE daemon.core.<part>.<stat> <x> ns` lines at the end.
legd_add_executable(bench_daemon_core SOURCES bench_daemon_core.cpp
                    DEPS legd::daemon_core benchmark::benchmark)

# bench_daemon_tick: the daemon's whole tick (DaemonCore) with impedance_qp and the
# estimator, over the in-memory bus with the simulated robot (the tests' harness); tick
# time percentiles and, on the real clock, period jitter. `FIGURE daemon.tick.*` lines.
if(TARGET legd::daemon_app AND TARGET legd::sim_can AND TARGET impedance_qp AND TARGET legd::test_support)
  legd_add_executable(bench_daemon_tick SOURCES bench_daemon_tick.cpp
                      DEPS legd::daemon_app legd::sim_can legd::sim legd::dynamics_urdf legd::test_support)
  target_include_directories(bench_daemon_tick PRIVATE ${PROJECT_SOURCE_DIR}/tests/daemon/app)
  target_compile_definitions(bench_daemon_tick PRIVATE
    LEGD_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    LEGD_BENCH_IMPEDANCE_QP="$<TARGET_FILE:impedance_qp>")
  add_dependencies(bench_daemon_tick impedance_qp)
endif()
