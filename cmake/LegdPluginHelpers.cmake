# legd_add_controller_plugin(<target> SOURCES ... [DEPS ...] [OUTPUT_NAME <name>] [NO_ENTRY])
#
# Builds a legd controller plugin (docs/plugin-api.md): a MODULE library (loaded with
# dlopen, never linked against) with hidden visibility, linked with -z defs (every symbol
# it uses must come from a library it links) and legd's linker version script, so
# legd_controller_entry is its only dynamic symbol. NO_ENTRY drops the version script
# (only for tests of plugins that lack the entry point).
#
# The same function serves the plugins built in legd's tree and, installed with the SDK
# (find_package(legd)), plugins built elsewhere; it links legd::plugin_api (plugin_api.h,
# plugin.hpp). Install a plugin into ${LEGD_PLUGIN_INSTALL_DIR} under its prefix, or name
# its file with legd --plugin, or put its directory in LEGD_PLUGIN_PATH.
function(legd_add_controller_plugin target)
  cmake_parse_arguments(ARG "NO_ENTRY" "OUTPUT_NAME" "SOURCES;DEPS" ${ARGN})
  if(LEGD_PLUGIN_MAP)
    set(map ${LEGD_PLUGIN_MAP})
  else()
    set(map ${_legd_plugin_helpers_dir}/plugin.map)
  endif()
  add_library(${target} MODULE ${ARG_SOURCES})
  if(COMMAND legd_target_defaults)
    legd_target_defaults(${target})  # in legd's tree: its warnings and flags
  else()
    set_target_properties(${target} PROPERTIES C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden
                                               VISIBILITY_INLINES_HIDDEN ON)
  endif()
  target_link_libraries(${target} PRIVATE legd::plugin_api ${ARG_DEPS})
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
set(_legd_plugin_helpers_dir ${CMAKE_CURRENT_LIST_DIR})
