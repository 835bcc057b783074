# Tests of controllers/locomotion: the gait planner on its own (no dynamics).
legd_add_test(test_locomotion
  SOURCES static_walk_test.cpp
  LIBS legd::locomotion legd::test_support)
