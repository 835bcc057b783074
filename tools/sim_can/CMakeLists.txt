# legd::sim_can: the simulated robot (legd::sim) behind legd's CAN protocol, on any CanBus;
# and legd-sim, which runs it on SocketCAN interfaces. docs/simulation.md describes it.
if(TARGET legd_sim AND TARGET legd_drivers_robot)
  legd_add_library(sim_can STATIC
    SOURCES src/sim_can_robot.cpp
    DEPS legd::sim legd::drivers
    PRIVATE_DEPS legd::config)

  legd_add_executable(legd-sim SOURCES src/sim_main.cpp
                      DEPS legd::sim_can legd::sim legd::drivers legd::config legd::cli legd::paths)
endif()
