# The command-line convention (docs/cli.md) on every program that is built here:
# --help, --version, a bad flag, bad numbers (programs.txt). legd-lcm-spy and legd.sh
# are scripts.
set(legd_cli_programs legd legd-sim legd-sim-demo legd-scenario legd-bus-budget
    legd-can-record legd-can-replay legd-spy legd-tune legd-ctl legd-plot)
set(paths "legd.sh ${PROJECT_SOURCE_DIR}/legd.sh\n")
foreach(program IN LISTS legd_cli_programs)
  if(TARGET ${program})
    string(APPEND paths "${program} $<TARGET_FILE:${program}>\n")
  endif()
endforeach()
if(TARGET legd_lcm_jar)
  string(APPEND paths "legd-lcm-spy ${PROJECT_BINARY_DIR}/tools/lcm/java/legd-lcm-spy\n")
endif()
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/programs.paths CONTENT "${paths}")
add_test(NAME test_cli_convention
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_convention_test.sh ${CMAKE_CURRENT_SOURCE_DIR}/programs.txt
                 ${CMAKE_CURRENT_BINARY_DIR}/programs.paths)
set_tests_properties(test_cli_convention PROPERTIES LABELS cli TIMEOUT 300)
