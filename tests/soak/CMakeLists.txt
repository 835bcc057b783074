# The soak (docs/testing.md, "The soak"): legd-soak runs the daemon's tick and the simulated
# robot over in-memory buses with injected faults and checks the invariants every tick.
# ctest runs the CI size (soak_ci, 10^5 ticks, label soak); the nightly size is one command:
#   build/tests/soak/legd-soak --ticks 1e6 --seed random
if(NOT TARGET legd::daemon_app OR NOT TARGET legd::sim_can OR NOT TARGET impedance_qp)
  return()
endif()
find_package(fmt REQUIRED)
add_executable(legd-soak soak_main.cpp faults.cpp check.cpp operator.cpp)
target_link_libraries(legd-soak PRIVATE legd::daemon_app legd::sim_can legd::sim legd::dynamics_urdf
                      legd::test_support fmt::fmt)
target_include_directories(legd-soak PRIVATE ${PROJECT_SOURCE_DIR}/tests/daemon/app)
target_compile_definitions(legd-soak PRIVATE LEGD_TEST_IMPEDANCE_QP="$<TARGET_FILE:impedance_qp>"
                           LEGD_TEST_HOLD_FAULT="")
add_dependencies(legd-soak impedance_qp)
legd_target_defaults(legd-soak)

set(LEGD_SOAK_CI_TICKS 100000 CACHE STRING "Ticks of the soak ctest runs (soak_ci)")
add_test(NAME soak_ci COMMAND legd-soak --ticks ${LEGD_SOAK_CI_TICKS} --seed 1)
set_tests_properties(soak_ci PROPERTIES LABELS soak TIMEOUT 1200
                     ENVIRONMENT "LEGD_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
