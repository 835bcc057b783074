# The unit legd installs (systemd/legd.service.in, configured) checked by systemd-analyze
# (skipped where it is not installed); the packaged one: tests/install.
if(TARGET legd)
  add_test(NAME test_systemd_unit
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/verify_unit.sh ${PROJECT_BINARY_DIR}/installed/legd.service
                   $<TARGET_FILE:legd> ${CMAKE_INSTALL_FULL_BINDIR} ${PROJECT_BINARY_DIR}/man)
  set_tests_properties(test_systemd_unit PROPERTIES LABELS "daemon" TIMEOUT 60)
endif()
