# legd::drivers: CAN transport (SocketCAN) and, later, the drive protocols on top of it.
legd_add_library(drivers STATIC
  SOURCES src/can_frame.cpp src/socket_can_open.cpp src/socket_can_io.cpp
  DEPS legd::common)
