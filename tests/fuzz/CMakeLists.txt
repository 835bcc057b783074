# Fuzz targets (docs/testing.md, "Fuzzing"). With LEGD_FUZZ=ON (clang, ASan + UBSan) each
# is a libFuzzer binary and a ctest test `fuzz_<name>` (label fuzz) that runs a fixed
# number of inputs from its seeds; in every other build the same target is linked with
# replay_main.cpp and `corpus_<name>` (label corpus) replays its seeds once, so the
# targets keep compiling against the APIs they test and the saved inputs stay fixed.
#
# legd_add_fuzzer(<name> SOURCES ... LIBS ... RUNS <n> [DICT <file>] [SEEDS <dir>...])
# Seeds: corpus/<name>/ (committed: hand-made seeds and every input that once failed),
# plus SEEDS, directories of the source tree whose files are valid inputs (read only).
set(legd_fuzz_dir ${CMAKE_CURRENT_SOURCE_DIR})
function(legd_add_fuzzer name)
  cmake_parse_arguments(ARG "" "RUNS;DICT" "SOURCES;LIBS;SEEDS" ${ARGN})
  set(target fuzz_${name})
  add_executable(${target} ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE ${ARG_LIBS})
  target_compile_definitions(${target} PRIVATE LEGD_FUZZ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  legd_target_defaults(${target})
  set(seeds ${legd_fuzz_dir}/corpus/${name} ${ARG_SEEDS})
  if(LEGD_FUZZ)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
    set(dict -)
    if(ARG_DICT)
      set(dict ${legd_fuzz_dir}/${ARG_DICT})
    endif()
    add_test(NAME fuzz_${name}
             COMMAND ${legd_fuzz_dir}/run_fuzzer.sh ${name} $<TARGET_FILE:${target}>
                     ${CMAKE_CURRENT_BINARY_DIR}/work/${name} ${ARG_RUNS} ${dict} ${seeds})
    set_tests_properties(fuzz_${name} PROPERTIES LABELS fuzz TIMEOUT 900
                         ENVIRONMENT "LEGD_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
    add_dependencies(legd_sanitizer_tests ${target})
  else()
    target_sources(${target} PRIVATE replay_main.cpp)
    add_test(NAME corpus_${name} COMMAND ${target} ${seeds})
    set_tests_properties(corpus_${name} PROPERTIES LABELS corpus TIMEOUT 300
                         ENVIRONMENT "LEGD_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  endif()
endfunction()

# The CAN protocol's decoders, and the robot interface's receive (and send) path.
if(TARGET legd_drivers)
  legd_add_fuzzer(can_replies SOURCES fuzz_can_replies.cpp LIBS legd::drivers RUNS 400000)
endif()
if(TARGET legd_drivers_robot)
  legd_add_fuzzer(robot_interface SOURCES fuzz_robot_interface.cpp LIBS legd::drivers_robot
                  RUNS 10000)
endif()
# Every LCM message type through the daemon's intake (try_decode + the checks).
if(TARGET legd_daemon_core)
  legd_add_fuzzer(lcm_intake SOURCES fuzz_lcm_intake.cpp LIBS legd::daemon_core RUNS 300000)
endif()
# The candump log parser.
if(TARGET legd_canlog)
  legd_add_fuzzer(candump SOURCES fuzz_candump.cpp LIBS legd::canlog RUNS 200000 DICT candump.dict)
endif()
# The YAML configuration loader (with the URDF it names) and the URDF loader.
if(TARGET legd_config)
  legd_add_fuzzer(config SOURCES fuzz_config.cpp LIBS legd::config RUNS 4000 DICT yaml.dict)
endif()
if(TARGET legd_dynamics_urdf)
  legd_add_fuzzer(urdf SOURCES fuzz_urdf.cpp LIBS legd::dynamics_urdf RUNS 20000 DICT urdf.dict
                  SEEDS ${PROJECT_SOURCE_DIR}/config/robot ${PROJECT_SOURCE_DIR}/tests/dynamics/urdf)
endif()
# The scenario file loader (and the sweep reader) of legd-scenario.
if(TARGET legd::scenario_runner)
  legd_add_fuzzer(scenario SOURCES fuzz_scenario.cpp LIBS legd::scenario_runner RUNS 3000 DICT yaml.dict
                  SEEDS ${PROJECT_SOURCE_DIR}/tools/scenario/scenarios)
endif()

# The generator of corpus/lcm_intake (not built by default; see write_lcm_seeds.cpp).
if(TARGET legd_lcmtypes_samples)
  add_executable(fuzz_write_lcm_seeds EXCLUDE_FROM_ALL write_lcm_seeds.cpp)
  target_link_libraries(fuzz_write_lcm_seeds PRIVATE legd_lcmtypes_samples)
  target_include_directories(fuzz_write_lcm_seeds PRIVATE ${PROJECT_SOURCE_DIR}/tests/lcmtypes)
  legd_target_defaults(fuzz_write_lcm_seeds)
endif()
