# systemd/legd.service checked by systemd-analyze (skipped where it is not installed).
if(TARGET legd)
  add_test(NAME test_systemd_unit
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/verify_unit.sh ${PROJECT_SOURCE_DIR}/systemd/legd.service
                   $<TARGET_FILE:legd>)
  set_tests_properties(test_systemd_unit PROPERTIES LABELS "daemon" TIMEOUT 60)
endif()
