# legd::config: the YAML configuration (config/legd.yaml) and its checked loader, which
# also reads the URDF it names (config/robot/anymal_b.urdf) with urdfdom.
find_package(yaml-cpp REQUIRED)
find_package(urdfdom REQUIRED)

legd_add_library(config STATIC
  SOURCES src/error.cpp src/yaml_reader.cpp src/urdf_check.cpp src/load_config.cpp
          src/read_robot_can.cpp src/read_limits.cpp src/read_runtime.cpp
          src/read_daemon.cpp
  DEPS yaml-cpp
  PRIVATE_DEPS urdfdom::urdfdom_model)
