# controllers/api: the stable C plugin interface (legd::controller_api, header only) and
# the host-side loader (legd::controller_loader). See README.md and docs/plugin-api.md.

# plugin_api.h (C ABI) and plugin.hpp (C++ helpers for plugin authors).
legd_add_library(controller_api INTERFACE)

# The loader used by the daemon and the simulator: dlopen, checks, lifecycle, parameters.
legd_add_library(controller_loader STATIC
  SOURCES src/plugin_loader.cpp src/instance.cpp src/param_table.cpp src/robot_info.cpp
  DEPS legd::controller_api ${CMAKE_DL_LIBS})

# legd_add_controller_plugin(<target> SOURCES ... [DEPS ...] [OUTPUT_NAME <name>] [NO_ENTRY])
# A controller plugin: a MODULE library (loaded with dlopen, never linked against) with
# legd's target defaults (hidden visibility), linked with -z defs (every symbol it uses
# must come from a library it links) and plugin.map, so legd_controller_entry is its only
# dynamic symbol. NO_ENTRY drops the version script (only for tests of plugins that lack
# the entry point).
function(legd_add_controller_plugin target)
  cmake_parse_arguments(ARG "NO_ENTRY" "OUTPUT_NAME" "SOURCES;DEPS" ${ARGN})
  set(map ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/plugin.map)
  add_library(${target} MODULE ${ARG_SOURCES})
  legd_target_defaults(${target})
  target_link_libraries(${target} PRIVATE legd::controller_api ${ARG_DEPS})
  # -z defs: every symbol resolved at link time. Not in a sanitizer build, where the
  # sanitizer's runtime is linked into the executable only and the plugin refers to it.
  if(NOT LEGD_SANITIZE)
    target_link_options(${target} PRIVATE LINKER:-z,defs)
  endif()
  if(NOT ARG_NO_ENTRY)
    target_link_options(${target} PRIVATE LINKER:--version-script=${map})
    set_property(TARGET ${target} APPEND PROPERTY LINK_DEPENDS ${map})
  endif()
  if(ARG_OUTPUT_NAME)
    set_target_properties(${target} PROPERTIES OUTPUT_NAME ${ARG_OUTPUT_NAME})
  endif()
endfunction()
