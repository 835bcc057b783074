# legd::lcmtypes: the LCM message types (package legd_msgs, generated at build time from
# the .lcm files here), the LCM library, legd/lcm/defaults.hpp (URL, channel names) and
# legd/lcm/decode.hpp (decoding received bytes safely).
#
# One type per .lcm file, the file named after the type (robot_state_t.lcm holds
# struct robot_state_t), so that each file's output header is known at configure time.

# ---- LCM: lcm-gen and the library ----
find_program(LEGD_LCM_GEN lcm-gen)
if(NOT LEGD_LCM_GEN OR NOT EXISTS "${LEGD_LCM_GEN}")
  message(FATAL_ERROR
    "lcm-gen not found: it generates the legd_msgs message headers. On Debian install "
    "liblcm-bin (tools/install-deps.sh does), or pass -DLEGD_LCM_GEN=/path/to/lcm-gen "
    "(now: '${LEGD_LCM_GEN}').")
endif()

find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(LCM QUIET IMPORTED_TARGET lcm)
endif()
if(TARGET PkgConfig::LCM)
  set(legd_lcm_library PkgConfig::LCM)
else()
  # pkg-config's lcm.pc needs glib's .pc files (libglib2.0-dev); the C++ API only needs
  # the header and liblcm itself, so fall back to finding those directly.
  find_path(LEGD_LCM_INCLUDE_DIR lcm/lcm-cpp.hpp)
  find_library(LEGD_LCM_LIBRARY lcm)
  if(NOT LEGD_LCM_INCLUDE_DIR OR NOT LEGD_LCM_LIBRARY)
    message(FATAL_ERROR
      "LCM not found (header lcm/lcm-cpp.hpp: '${LEGD_LCM_INCLUDE_DIR}', library liblcm: "
      "'${LEGD_LCM_LIBRARY}'). On Debian install liblcm-dev (tools/install-deps.sh does).")
  endif()
  add_library(legd_lcm_external UNKNOWN IMPORTED)
  set_target_properties(legd_lcm_external PROPERTIES
    IMPORTED_LOCATION ${LEGD_LCM_LIBRARY}
    INTERFACE_INCLUDE_DIRECTORIES ${LEGD_LCM_INCLUDE_DIR})
  set(legd_lcm_library legd_lcm_external)
endif()

# ---- generation ----
set(legd_lcm_types
  robot_state_t
  robot_info_t
  joint_command_t
  controller_status_t
  loop_timing_t
  event_t
  param_desc_t
  param_list_t
  param_get_t
  param_set_t
  param_ack_t
  mode_command_t
  can_health_t)
# Every .lcm file here must be listed above (an unlisted one would silently not exist).
file(GLOB legd_lcm_files RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS *.lcm)
foreach(file IN LISTS legd_lcm_files)
  string(REGEX REPLACE "\\.lcm$" "" type ${file})
  if(NOT type IN_LIST legd_lcm_types)
    message(FATAL_ERROR
      "lcmtypes/${file} is not listed in legd_lcm_types in lcmtypes/CMakeLists.txt")
  endif()
endforeach()
set(legd_lcm_package legd_msgs)
set(legd_lcm_gen_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)

set(legd_lcm_headers)
foreach(type IN LISTS legd_lcm_types)
  set(source ${CMAKE_CURRENT_SOURCE_DIR}/${type}.lcm)
  set(header ${legd_lcm_gen_dir}/${legd_lcm_package}/${type}.hpp)
  add_custom_command(
    OUTPUT ${header}
    COMMAND ${CMAKE_COMMAND} -DLCM_GEN=${LEGD_LCM_GEN} -DSOURCE=${source}
            -DOUT_DIR=${legd_lcm_gen_dir} -DHEADER=${header}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/run_lcm_gen.cmake
    DEPENDS ${source} ${CMAKE_CURRENT_SOURCE_DIR}/run_lcm_gen.cmake ${LEGD_LCM_GEN}
    COMMENT "lcm-gen ${type}.lcm"
    VERBATIM)
  list(APPEND legd_lcm_headers ${header})
endforeach()
add_custom_target(legd_lcmtypes_generate DEPENDS ${legd_lcm_headers})

# ---- the target consumers link ----
add_library(legd_lcmtypes INTERFACE)
add_library(legd::lcmtypes ALIAS legd_lcmtypes)
add_dependencies(legd_lcmtypes legd_lcmtypes_generate)
target_include_directories(legd_lcmtypes INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
# SYSTEM: lcm-gen's code does not pass legd's warning flags (-Wshadow, -Wpedantic,
# -Werror); consumers must not inherit its warnings.
target_include_directories(legd_lcmtypes SYSTEM INTERFACE ${legd_lcm_gen_dir})
target_link_libraries(legd_lcmtypes INTERFACE ${legd_lcm_library})
# lcm-gen 1.3.1's headers decode and encode a double through an int64_t* to it
# (lcm_coretypes.h): with strict aliasing GCC 12 at -O2/-O3 reads the double before the
# store and gets 0 (every vx of a mode_command_t decoded into a local; test_lcm_codec,
# DoublesDecodeIntoALocalAtFullOptimisation). Everything that includes them opts out.
target_compile_options(legd_lcmtypes INTERFACE -fno-strict-aliasing)
target_compile_features(legd_lcmtypes INTERFACE cxx_std_20)

