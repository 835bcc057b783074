# legd_add_test(<name> SOURCES ... [LIBS ...] [LABELS ...] [VCAN <n>] [NETNS]
#               [TIMEOUT <s>] [ARGS ...])
# Builds a GoogleTest binary and registers it with ctest.
#   VCAN <n>  runs it through tools/vcan-run with n vcan interfaces (vcan0..vcan<n-1>,
#             CAN FD capable): natively where the kernel has vcan, otherwise inside
#             user-mode Linux. Adds the label `vcan`.
#   NETNS     runs it inside a private network namespace with multicast on loopback
#             (tools/netns-run), for LCM udpm traffic. Adds the label `lcm`.
set(LEGD_VCAN_RUN ${PROJECT_SOURCE_DIR}/tools/vcan-run)
set(LEGD_NETNS_RUN ${PROJECT_SOURCE_DIR}/tools/netns-run)

function(legd_add_test name)
  cmake_parse_arguments(ARG "NETNS" "VCAN;TIMEOUT" "SOURCES;LIBS;LABELS;ARGS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gmock GTest::gtest_main)
  legd_target_defaults(${name})
  set(labels ${ARG_LABELS})
  set(command $<TARGET_FILE:${name}> ${ARG_ARGS})
  if(ARG_VCAN)
    set(command ${LEGD_VCAN_RUN} -n ${ARG_VCAN} -- ${command})
    list(APPEND labels vcan)
  endif()
  if(ARG_NETNS)
    set(command ${LEGD_NETNS_RUN} -- ${command})
    list(APPEND labels lcm)
  endif()
  if(LEGD_SANITIZE)  # cmake/LegdSanitize.cmake: a sanitizer build tests a selection
    legd_sanitizer_selects(selected "${labels}")
    if(NOT selected)
      set_target_properties(${name} PROPERTIES EXCLUDE_FROM_ALL ON)
      return()
    endif()
    list(APPEND labels sanitize)
    add_dependencies(legd_sanitizer_tests ${name})
  endif()
  add_test(NAME ${name} COMMAND ${command} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  set_tests_properties(${name} PROPERTIES TIMEOUT ${ARG_TIMEOUT} LABELS "${labels}"
                       ENVIRONMENT "LEGD_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()
