# legd::dynamics: articulated-body dynamics (Eigen only).
# legd::dynamics_urdf: the URDF front end (urdfdom parses the XML, the rest is ours).
legd_add_library(dynamics STATIC
  SOURCES src/model.cpp src/builder.cpp src/data.cpp src/kinematics.cpp src/jacobians.cpp
          src/rnea.cpp src/crba.cpp src/aba.cpp src/com.cpp src/configuration.cpp
          src/whole_body.cpp
  DEPS Eigen3::Eigen)

find_package(urdfdom REQUIRED)
find_library(LEGD_TINYXML_LIBRARY NAMES tinyxml REQUIRED)
find_path(LEGD_TINYXML_INCLUDE_DIR tinyxml.h REQUIRED)
legd_add_library(dynamics_urdf STATIC
  SOURCES src/urdf.cpp
  DEPS legd::dynamics
  PRIVATE_DEPS urdfdom::urdfdom_model ${LEGD_TINYXML_LIBRARY})
target_include_directories(legd_dynamics_urdf SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS} ${LEGD_TINYXML_INCLUDE_DIR})
