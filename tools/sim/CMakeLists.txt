# legd::sim: the robot in MuJoCo (model from our URDF, series-elastic drives, encoders,
# IMU, disturbances), and legd-sim-demo. docs/simulation.md describes it.
find_package(mujoco REQUIRED)

legd_add_library(sim STATIC
  SOURCES src/drive.cpp src/model.cpp src/model_error.cpp src/sim_robot.cpp
  DEPS mujoco::mujoco Eigen3::Eigen
  PRIVATE_DEPS legd::config)

legd_add_executable(legd-sim-demo SOURCES src/demo_main.cpp DEPS legd::sim legd::config legd::cli legd::paths)
