# bench_qp: legd::qp on WBC-sized problems (12 variables, 20 inequality rows, 24 bounds),
# cold and warm; prints `FIGURE qp.<set>.<start>.<stat> <x> us` lines at the end.
# The problem generators are shared with the tests (tests/controllers/qp/qp_test_util.hpp).
legd_add_executable(bench_qp SOURCES qp_bench.cpp
                    DEPS legd::qp Eigen3::Eigen benchmark::benchmark)
target_include_directories(bench_qp PRIVATE ${PROJECT_SOURCE_DIR}/tests/controllers/qp)
# qp_outputs: records the solver's answers on the bench sequences, or compares two records.
legd_add_executable(qp_outputs SOURCES qp_outputs.cpp DEPS legd::qp Eigen3::Eigen)
target_include_directories(qp_outputs PRIVATE ${PROJECT_SOURCE_DIR}/tests/controllers/qp)
