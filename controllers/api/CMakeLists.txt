# controllers/api: the stable C plugin interface (legd::controller_api, header only) and
# the host-side loader (legd::controller_loader). See README.md and docs/plugin-api.md.

# plugin_api.h (C ABI) and plugin.hpp (C++ helpers for plugin authors).
legd_add_library(controller_api INTERFACE)

# The loader used by the daemon and the simulator: dlopen, checks, lifecycle, parameters.
legd_add_library(controller_loader STATIC
  SOURCES src/plugin_loader.cpp src/instance.cpp src/param_table.cpp src/robot_info.cpp
  DEPS legd::controller_api ${CMAKE_DL_LIBS})

# legd::plugin_api: the same header-only target under the name the installed SDK gives it
# (cmake/legdConfig.cmake.in), and the plugin helper the SDK installs too.
add_library(legd::plugin_api ALIAS legd_controller_api)
set(LEGD_PLUGIN_MAP ${CMAKE_CURRENT_SOURCE_DIR}/plugin.map CACHE INTERNAL "legd's plugin version script")
include(LegdPluginHelpers)
