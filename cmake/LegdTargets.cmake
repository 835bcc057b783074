# Per-target compile settings for legd. No global CMAKE_CXX_FLAGS: every target calls
# legd_target_defaults() (legd_add_library / legd_add_executable / legd_add_test do).

function(legd_target_defaults target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  set_target_properties(${target} PROPERTIES CXX_EXTENSIONS OFF
                                             CXX_VISIBILITY_PRESET hidden
                                             VISIBILITY_INLINES_HIDDEN ON
                                             POSITION_INDEPENDENT_CODE ON)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow
                                           -Wnon-virtual-dtor -Wcast-align)
  if(LEGD_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(LEGD_NATIVE)
    target_compile_options(${target} PRIVATE -march=native)
  endif()
  legd_sanitize_target(${target})  # cmake/LegdSanitize.cmake
endfunction()

# legd_add_library(<name> [STATIC|SHARED|INTERFACE] SOURCES ... [DEPS ...] [PRIVATE_DEPS ...])
# Creates target legd_<name> with alias legd::<name>; include/ is its public include dir.
function(legd_add_library name)
  cmake_parse_arguments(ARG "STATIC;SHARED;INTERFACE" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  set(target legd_${name})
  if(ARG_INTERFACE)
    add_library(${target} INTERFACE)
    target_include_directories(${target} INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
    target_link_libraries(${target} INTERFACE ${ARG_DEPS})
    target_compile_features(${target} INTERFACE cxx_std_20)
  else()
    set(kind STATIC)
    if(ARG_SHARED)
      set(kind SHARED)
    endif()
    add_library(${target} ${kind} ${ARG_SOURCES})
    target_include_directories(${target} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
    target_link_libraries(${target} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
    legd_target_defaults(${target})
  endif()
  add_library(legd::${name} ALIAS ${target})
endfunction()

# legd_add_executable(<name> SOURCES ... [DEPS ...])
function(legd_add_executable name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS})
  legd_target_defaults(${name})
endfunction()
