# Tests of legd::dynamics (tests/ mirrors the source tree).
set(LEGD_DYN_TEST_LIBS legd::dynamics legd::dynamics_urdf legd::test_support)

legd_add_test(test_dynamics_identities SOURCES identities_test.cpp LIBS ${LEGD_DYN_TEST_LIBS}
              LABELS dynamics)

find_package(mujoco REQUIRED)
legd_add_test(test_dynamics_mujoco SOURCES mujoco_test.cpp
              LIBS ${LEGD_DYN_TEST_LIBS} mujoco::mujoco LABELS dynamics mujoco)

legd_add_test(test_dynamics_urdf SOURCES urdf_test.cpp LIBS ${LEGD_DYN_TEST_LIBS} LABELS dynamics)

legd_add_test(test_dynamics_allocation SOURCES allocation_test.cpp LIBS ${LEGD_DYN_TEST_LIBS}
              LABELS dynamics)

legd_add_test(test_dynamics_configuration SOURCES configuration_test.cpp
              LIBS ${LEGD_DYN_TEST_LIBS} LABELS dynamics)
