# legd::test_support: helpers shared by the tests (allocation counting, paths).
add_library(legd_test_support STATIC src/alloc_counter.cpp src/paths.cpp)
target_include_directories(legd_test_support PUBLIC include)
legd_target_defaults(legd_test_support)
target_compile_definitions(legd_test_support PRIVATE LEGD_DEFAULT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_library(legd::test_support ALIAS legd_test_support)

legd_add_test(test_alloc_counter SOURCES alloc_counter_test.cpp
              LIBS legd::test_support Eigen3::Eigen)
