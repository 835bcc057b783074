# Tests of legd::qp (controllers/qp). Deterministic: every random problem comes from a seed.
legd_add_test(test_qp
  SOURCES basic_test.cpp kkt_random_test.cpp brute_force_test.cpp infeasible_test.cpp
          warm_start_test.cpp allocation_test.cpp wbc_test.cpp
  LIBS legd::qp legd::test_support Eigen3::Eigen LABELS numerics)
