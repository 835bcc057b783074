# bench_dynamics: legd::dynamics against MuJoCo 2.2.2 on the same URDF, one run; MuJoCo with
# the fixed links kept as bodies (19) and fused like ours (13 moving bodies).
find_package(mujoco REQUIRED)
legd_add_executable(bench_dynamics SOURCES bench_dynamics.cpp
                    DEPS legd::dynamics legd::dynamics_urdf mujoco::mujoco benchmark::benchmark)
target_compile_definitions(bench_dynamics PRIVATE LEGD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(bench_dynamics PRIVATE ${PROJECT_SOURCE_DIR}/tests/dynamics)
