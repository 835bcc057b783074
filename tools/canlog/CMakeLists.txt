# legd::canlog: candump's log format (writer, strict reader), in-process recording
# (RecordingBus) and replay of the devices' side of a log; legd-can-record and
# legd-can-replay on SocketCAN interfaces. docs/simulation.md, "Record and replay".
if(TARGET legd_drivers)
  legd_add_library(canlog STATIC
    SOURCES src/log_format.cpp src/recorder.cpp src/replayer.cpp src/capture.cpp
    DEPS legd::drivers)

  legd_add_executable(legd-can-record SOURCES src/record_main.cpp
                      DEPS legd::canlog legd::drivers legd::cli)
  legd_add_executable(legd-can-replay SOURCES src/replay_main.cpp
                      DEPS legd::canlog legd::drivers legd::cli)
endif()
