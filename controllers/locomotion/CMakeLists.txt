# locomotion: the closed-loop static walk and stand that whole-body controller plugins follow.
# Eigen only; docs/controller.md ("Static walk").
legd_add_library(locomotion STATIC
  SOURCES src/geometry.cpp src/trajectory.cpp src/preview.cpp src/static_walk.cpp
  DEPS Eigen3::Eigen legd::controller_api)  # envelope.hpp: the envelope rule, header only
