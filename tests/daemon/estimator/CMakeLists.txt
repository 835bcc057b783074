# Tests of daemon/estimator: the filter on synthetic inputs, and with the simulated robot.
legd_add_test(test_estimator_unit SOURCES estimator_unit_test.cpp
              LIBS legd::estimator legd::dynamics_urdf legd::test_support Eigen3::Eigen
              LABELS estimator)
# legd::sim belongs to the tools component: tests are added after every component.
if(TARGET legd::sim)
  legd_add_test(test_estimator_sim SOURCES estimator_sim_test.cpp
                LIBS legd::estimator legd::dynamics_urdf legd::sim legd::test_support Eigen3::Eigen
                LABELS estimator sim)
endif()
legd_add_test(test_host_estimator SOURCES host_estimator_test.cpp
              LIBS legd::estimator legd::dynamics_urdf legd::test_support Eigen3::Eigen
              LABELS estimator)
