# legd::lcm_tools and the LCM command-line tools users drive the daemon with:
#   legd-spy   live view of the legd channels (rates, decode failures, latest message)
#   legd-tune  list / get / set the daemon's parameters (param_get_t, param_set_t)
#   legd-ctl   operator mode commands (mode_command_t on LEGD_MODE)
#   legd-plot  CSV (and a gnuplot PNG) from an LCM log file
# They reach the daemon through LCM only (docs/architecture.md). Usage: README.md here.
if(TARGET legd_lcmtypes)
  legd_add_library(lcm_tools STATIC
    SOURCES src/cli.cpp src/names.cpp src/summary.cpp src/fields.cpp
            src/messages.cpp src/session.cpp src/log_reader.cpp src/progress.cpp
    DEPS legd::lcmtypes legd::cli)

  legd_add_executable(legd-spy SOURCES src/spy_main.cpp DEPS legd::lcm_tools)
  legd_add_executable(legd-tune SOURCES src/tune_main.cpp DEPS legd::lcm_tools)
  # legd-ctl reads the controller's envelope (the header-only convention of the plugin API).
  legd_add_executable(legd-ctl SOURCES src/ctl_main.cpp DEPS legd::lcm_tools legd::controller_api)
  legd_add_executable(legd-plot SOURCES src/plot_main.cpp src/plot_columns.cpp
                      DEPS legd::lcm_tools)

  # legd-msgs.jar and legd-lcm-spy (lcm-spy with legd's types).
  add_subdirectory(java)
endif()
