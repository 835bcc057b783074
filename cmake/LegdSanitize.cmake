# Sanitizer and fuzzing builds (docs/testing.md, "Sanitizers and fuzzers").
#
#   LEGD_SANITIZE=address,undefined   ASan + UBSan (every UB report is fatal)
#   LEGD_SANITIZE=thread              TSan
#   LEGD_FUZZ=ON                      the libFuzzer targets of tests/fuzz; needs clang and
#                                     LEGD_SANITIZE=address,undefined (one build for both)
#
# The flags go on legd's own targets only (legd_target_defaults calls
# legd_sanitize_target), never into the global CMAKE_CXX_FLAGS: Debian's libraries
# (yaml-cpp, urdfdom, MuJoCo, liblcm) are not instrumented, only what legd compiles (its
# code, Eigen's and lcm-gen's headers). A sanitizer build compiles at -O1 with line tables
# (readable reports, tests that still run at a usable speed) and keeps NDEBUG as in
# Release, so it tests the code that ships.

set(LEGD_SANITIZE "" CACHE STRING
    "Sanitizers for legd's targets: address,undefined | thread | empty (none)")
option(LEGD_FUZZ "Build the libFuzzer targets (tests/fuzz; clang, with LEGD_SANITIZE=address,undefined)" OFF)

# The numerical libraries (Eigen expressions, no input parsing, no threads, no raw
# buffers of their own) get the cheap part only: ASan at -O2, no UBSan, no coverage; in a
# TSan build nothing (only the real-time thread runs them). UBSan's checks on every Eigen
# expression made the in-memory daemon tests 24 times slower than Release
# (test_controller_switch 87 s against 3.7 s) and doubled their compile time. Their own
# unit tests run in the main job (LEGD_SANITIZE_SKIP_LABELS below).
set(LEGD_SANITIZE_NUMERIC_TARGETS
    "legd_dynamics;legd_qp;legd_impedance_qp_core;impedance_qp;legd_estimator" CACHE STRING
    "Targets a sanitizer build compiles with ASan only (none with TSan)")
# Coverage feedback for the fuzzers: the libraries the fuzz targets exercise.
set(LEGD_FUZZ_COVERAGE_TARGETS
    "legd_common;legd_drivers;legd_drivers_robot;legd_config;legd_daemon_core;legd_canlog;legd_dynamics_urdf"
    CACHE STRING "Targets a LEGD_FUZZ build instruments for libFuzzer's coverage")

set(legd_sanitizers "")
if(LEGD_SANITIZE)
  string(REPLACE "," ";" legd_sanitizers "${LEGD_SANITIZE}")
  foreach(s IN LISTS legd_sanitizers)
    if(NOT s MATCHES "^(address|undefined|thread)$")
      message(FATAL_ERROR "LEGD_SANITIZE='${LEGD_SANITIZE}': '${s}' is not one of address, undefined, thread")
    endif()
  endforeach()
  if("thread" IN_LIST legd_sanitizers AND "address" IN_LIST legd_sanitizers)
    message(FATAL_ERROR "LEGD_SANITIZE='${LEGD_SANITIZE}': thread and address cannot be combined; use two builds")
  endif()
  if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    set(legd_line_tables -gline-tables-only)
  else()
    set(legd_line_tables -g1)
  endif()
  message(STATUS "legd: LEGD_SANITIZE=${LEGD_SANITIZE} on legd's targets "
                 "(numerical libraries: ${LEGD_SANITIZE_NUMERIC_TARGETS}, lighter)")
endif()

if(LEGD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "LEGD_FUZZ=ON needs clang (libFuzzer): configure with "
                        "-DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  if(NOT "address" IN_LIST legd_sanitizers)
    message(FATAL_ERROR "LEGD_FUZZ=ON needs LEGD_SANITIZE=address,undefined: a fuzzer without "
                        "ASan finds only the crashes that happen to segfault")
  endif()
endif()

# legd_sanitize_target(<target>): this build's sanitizer (and coverage) flags on it.
function(legd_sanitize_target target)
  if(NOT LEGD_SANITIZE)
    return()
  endif()
  set(compile_flags "")
  set(link_flags "")
  if(target IN_LIST LEGD_SANITIZE_NUMERIC_TARGETS)
    if("address" IN_LIST legd_sanitizers)
      set(compile_flags -fsanitize=address -fno-omit-frame-pointer -O2 ${legd_line_tables})
    endif()
  else()
    set(compile_flags -fsanitize=${LEGD_SANITIZE} -fno-omit-frame-pointer -O1 ${legd_line_tables})
    if("undefined" IN_LIST legd_sanitizers)
      # Every UBSan finding stops the test (a failure), not a line in a log nobody reads.
      # LEGD_UBSAN: for the few tests that see UBSan's own artefacts (exported typeinfo).
      list(APPEND compile_flags -fno-sanitize-recover=all -DLEGD_UBSAN=1)
    endif()
    if(LEGD_FUZZ AND target IN_LIST LEGD_FUZZ_COVERAGE_TARGETS)
      list(APPEND compile_flags -fsanitize=fuzzer-no-link)
    endif()
  endif()
  # Whatever a target was compiled with, the executables and plugins link the whole
  # runtime (a numerical library's ASan needs it, and UBSan's checks anywhere need theirs).
  set(link_flags -fsanitize=${LEGD_SANITIZE})
  if(compile_flags)
    target_compile_options(${target} PRIVATE ${compile_flags})
  endif()
  target_link_options(${target} PRIVATE ${link_flags})
endfunction()

# What a sanitizer build tests. It registers only the selected tests (label `sanitize`,
# plus the fuzz tests) and builds them with the target legd_sanitizer_tests, so that the
# job compiles only what those tests need:
#   address,undefined  every legd_add_test() test but those with a label in
#                      LEGD_SANITIZE_SKIP_LABELS: tests that need user-mode Linux, the
#                      long scenario runs, and the unit tests of the numerical libraries
#                      (their code runs under ASan inside the in-memory daemon tests)
#   thread             the tests labelled `threads` (rings, LCM threads, the daemon's
#                      thread hand-offs, controller reloads)
set(LEGD_SANITIZE_SKIP_LABELS "vcan;scenario;numerics;dynamics;estimator" CACHE STRING
    "Labels of tests an address/undefined sanitizer build leaves out")
if(LEGD_SANITIZE AND NOT TARGET legd_sanitizer_tests)
  add_custom_target(legd_sanitizer_tests)
endif()

# legd_sanitizer_selects(<out-var> <labels>): TRUE if a sanitizer build tests it.
function(legd_sanitizer_selects out labels)
  set(selected FALSE)
  if(LEGD_SANITIZE STREQUAL "thread")
    if("threads" IN_LIST labels)
      set(selected TRUE)
    endif()
  elseif(LEGD_SANITIZE)
    set(selected TRUE)
    foreach(label IN LISTS labels)
      if(label IN_LIST LEGD_SANITIZE_SKIP_LABELS)
        set(selected FALSE)
      endif()
    endforeach()
  endif()
  set(${out} ${selected} PARENT_SCOPE)
endfunction()
