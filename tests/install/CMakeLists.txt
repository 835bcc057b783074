# The .deb end to end (tests/install/deb_test.sh): cpack, a scratch root, systemd-analyze
# verify, the installed programs, the SDK example built out of tree, and the installed
# daemon driving the installed simulator over vcan (one user-mode Linux guest; it takes
# the daemons' lock).
if(TARGET legd AND TARGET legd-sim AND TARGET legd-plot AND TARGET impedance_qp AND TARGET legd-scenario)
  add_test(NAME test_deb_package
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/deb_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(test_deb_package PROPERTIES LABELS "vcan;install" TIMEOUT 1200
                       RESOURCE_LOCK legd_daemon_uml)
endif()
