# legd::drivers: the CAN transport (SocketCAN, in-memory pair) and legd's CAN protocol
# (pure encode/decode, freshness rule, drive-side watchdog model).
legd_add_library(drivers STATIC
  SOURCES src/can_frame.cpp src/error_frame.cpp src/socket_can_open.cpp src/socket_can_io.cpp
          src/in_memory_bus.cpp src/protocol/codec.cpp src/protocol/drive_watchdog.cpp
  DEPS legd::common)

# legd::drivers_robot: what needs the configuration: the bus budget and the host's robot
# interface over all buses; and the legd-bus-budget command-line tool.
if("config" IN_LIST LEGD_COMPONENTS)
  legd_add_library(drivers_robot STATIC
    SOURCES src/bus_budget.cpp src/robot_interface.cpp
    DEPS legd::drivers legd::config)
  legd_add_executable(legd-bus-budget SOURCES tools/bus_budget_main.cpp
                      DEPS legd::drivers_robot legd::cli legd::paths)
endif()
