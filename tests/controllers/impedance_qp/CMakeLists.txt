# Tests of controllers/impedance_qp: each block against its definition on the ANYmal model,
# the planner, zero allocation, and the plugin through the real loader.
legd_add_test(test_impedance_qp
  SOURCES projection_test.cpp impedance_test.cpp contact_qp_test.cpp
          controller_test.cpp closed_loop_test.cpp plugin_test.cpp ground_test.cpp
  LIBS legd::impedance_qp_core legd::dynamics_urdf legd::controller_loader legd::test_support
  LABELS numerics)
target_compile_definitions(test_impedance_qp PRIVATE
  LEGD_TEST_PLUGIN_IMPEDANCE_QP="$<TARGET_FILE:impedance_qp>")
add_dependencies(test_impedance_qp impedance_qp)
