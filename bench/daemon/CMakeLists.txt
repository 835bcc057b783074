# bench_daemon_core: the per-tick cost of legd::daemon_core's real-time parts (output
# validator, safety state machine, SPSC rings, timing histogram) alone and together;
# prints `FIGURE daemon.core.<part>.<stat> <x> ns` lines at the end.
legd_add_executable(bench_daemon_core SOURCES bench_daemon_core.cpp
                    DEPS legd::daemon_core benchmark::benchmark)
