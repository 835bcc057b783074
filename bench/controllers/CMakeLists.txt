# bench_controllers: the paper's Table 1 for the impedance_qp controller: per-tick time of
# tau_m (dynamics terms + projection + impedance) and of the QP, stance and swing phases,
# median and p99, as `FIGURE table1.<phase>.<part>.<stat> <x> us` lines.
legd_add_executable(bench_controllers SOURCES table1_bench.cpp
                    DEPS legd::impedance_qp_core legd::dynamics_urdf)
target_compile_definitions(bench_controllers PRIVATE LEGD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# controller_outputs: records the controller's outputs on a fixed set of states, or compares
# two records (the equivalence check for speed-ups; see the source).
legd_add_executable(controller_outputs SOURCES controller_outputs.cpp
                    DEPS legd::impedance_qp_core legd::dynamics_urdf)
target_compile_definitions(controller_outputs PRIVATE LEGD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
