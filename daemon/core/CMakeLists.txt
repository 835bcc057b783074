# daemon/core: the daemon's real-time building blocks, independent of the CAN drivers:
# SPSC ring, safety state machine, output validator, loop clock and timing statistics,
# real-time set-up, command/parameter intake. See README.md and docs/daemon.md.
legd_add_library(daemon_core STATIC
  SOURCES src/events.cpp src/safety.cpp src/validator.cpp src/histogram.cpp
          src/loop_clock.cpp src/rt_setup.cpp src/intake.cpp src/fault_scan.cpp src/bus_health.cpp
  DEPS legd::config legd::controller_api legd::lcmtypes Threads::Threads)
