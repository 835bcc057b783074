# Tests of controllers/common: the host's state in legd::dynamics terms.
legd_add_test(test_controller_common SOURCES robot_state_test.cpp
  LIBS legd::controller_common legd::dynamics)
