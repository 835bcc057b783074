# Tests of config/: the YAML reader, the loader against good and bad files, and the URDF.
find_package(mujoco REQUIRED)
find_package(urdfdom REQUIRED)

legd_add_test(test_config_yaml_reader SOURCES yaml_reader_test.cpp LIBS legd::config)
legd_add_test(test_config_load SOURCES load_config_test.cpp
              LIBS legd::config legd::test_support)
legd_add_test(test_config_urdf SOURCES urdf_test.cpp
              LIBS legd::test_support urdfdom::urdfdom_model mujoco::mujoco Eigen3::Eigen)
