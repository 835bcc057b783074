# Tests of daemon/core. test_daemon_rt_setup is its own binary: it calls mlockall and
# changes scheduling, which must not leak into the other tests' process. Both have threads
# (the SPSC ring's producer and consumer; the RT set-up's thread): label threads (TSan).
legd_add_test(test_daemon_core
  SOURCES spsc_ring_test.cpp safety_test.cpp validator_test.cpp histogram_test.cpp
          loop_clock_test.cpp intake_test.cpp realtime_test.cpp fault_scan_test.cpp bus_health_test.cpp
  LIBS legd::daemon_core legd::test_support Threads::Threads LABELS threads)
legd_add_test(test_daemon_rt_setup SOURCES rt_setup_test.cpp
  LIBS legd::daemon_core Threads::Threads LABELS threads)
