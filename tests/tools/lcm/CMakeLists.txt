# Tests of tools/lcm: the shared library on its own (no network), then the real CLI
# binaries as child processes against a fake daemon thread, inside tools/netns-run's
# private network namespace (NETNS: only loopback, label lcm). Every wait is bounded.
if(TARGET legd_lcm_tools)
  # Child processes, the fake daemon, the loopback check.
  add_library(legd_lcm_tools_test_support STATIC support/child.cpp support/fake_daemon.cpp
              support/loopback.cpp)
  target_include_directories(legd_lcm_tools_test_support PUBLIC support)
  target_link_libraries(legd_lcm_tools_test_support PUBLIC legd::lcm_tools GTest::gtest
                        GTest::gmock Threads::Threads)
  legd_target_defaults(legd_lcm_tools_test_support)

  # Argument parsing, names, safe decoding and summaries, without LCM traffic.
  legd_add_test(test_lcm_tools_lib SOURCES lib_test.cpp log_reader_test.cpp
                LIBS legd_lcm_tools_test_support LABELS lcm_tools)

  set(legd_lcm_tool_exes
    LEGD_SPY_EXE="$<TARGET_FILE:legd-spy>"
    LEGD_TUNE_EXE="$<TARGET_FILE:legd-tune>"
    LEGD_CTL_EXE="$<TARGET_FILE:legd-ctl>"
    LEGD_PLOT_EXE="$<TARGET_FILE:legd-plot>")
  foreach(tool IN ITEMS tune ctl spy)
    legd_add_test(test_lcm_tools_${tool} SOURCES ${tool}_test.cpp
                  LIBS legd_lcm_tools_test_support NETNS TIMEOUT 120 LABELS lcm_tools threads)
    target_compile_definitions(test_lcm_tools_${tool} PRIVATE ${legd_lcm_tool_exes})
    add_dependencies(test_lcm_tools_${tool} legd-${tool})
  endforeach()

  # legd-plot reads a file and sends nothing: no namespace needed, label lcm all the same.
  legd_add_test(test_lcm_tools_plot SOURCES plot_test.cpp
                LIBS legd_lcm_tools_test_support TIMEOUT 120 LABELS lcm lcm_tools)
  target_compile_definitions(test_lcm_tools_plot PRIVATE ${legd_lcm_tool_exes})
  add_dependencies(test_lcm_tools_plot legd-plot)

  # lcm-spy's view of legd's types (legd-msgs.jar), headless.
  add_subdirectory(java)
endif()
