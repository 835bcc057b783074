# bench_controllers: the paper's Table 1 for both controllers in one run, on states
# recorded from a crawl of impedance_qp in MuJoCo: impedance_qp's tau_m and QP, the HQP
# baseline's QP_i and N_i, mean / median / p99, and the ratio P.C. / HQP per phase, as
# `FIGURE table1.*` lines (table1_bench.cpp).
if(TARGET legd::sim AND TARGET legd::hqp_core AND TARGET legd::config)
  legd_add_executable(bench_controllers SOURCES table1_bench.cpp walk_recorder.cpp
                      DEPS legd::hqp_core legd::impedance_qp_core legd::dynamics_urdf legd::sim legd::config)
  target_compile_definitions(bench_controllers PRIVATE LEGD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
else()
  message(STATUS "bench_controllers needs the tools (legd::sim) and config components; skipped")
endif()
# controller_outputs: records the controller's outputs on a fixed set of states, or compares
# two records (the equivalence check for speed-ups; see the source).
legd_add_executable(controller_outputs SOURCES controller_outputs.cpp
                    DEPS legd::impedance_qp_core legd::dynamics_urdf)
target_compile_definitions(controller_outputs PRIVATE LEGD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
