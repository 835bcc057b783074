# locomotion: the gait planner (crawl and stand) that whole-body controller plugins follow.
# Eigen only; docs/controller.md ("Crawl gait").
legd_add_library(locomotion STATIC
  SOURCES src/gait.cpp
  DEPS Eigen3::Eigen)
