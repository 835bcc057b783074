# Tests of tools/sim: the drive model alone, the generated MuJoCo model, SimRobot.
legd_add_test(test_sim_drive SOURCES drive_test.cpp LIBS legd::sim)
legd_add_test(test_sim_model SOURCES model_test.cpp LIBS legd::sim legd::test_support)
legd_add_test(test_sim_robot SOURCES sim_robot_test.cpp
              LIBS legd::sim legd::config legd::test_support)
