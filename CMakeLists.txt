cmake_minimum_required(VERSION 3.25)
project(legd VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Real-time control stack for torque-controlled quadrupeds")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(LEGD_WERROR "Treat compiler warnings as errors (CI turns this on)" OFF)
option(LEGD_NATIVE "Compile for this machine's CPU (-march=native)" OFF)
option(LEGD_BUILD_TESTS "Build the tests" ON)
option(LEGD_BUILD_BENCH "Build the benchmarks" ON)
# Which top-level components to build; a developer working on one part may narrow it.
set(LEGD_COMPONENTS "common;lcmtypes;config;dynamics;drivers;controllers;daemon;tools"
    CACHE STRING "Components to build (subset of the default list)")

set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(LegdSanitize)
include(LegdTargets)
include(LegdInstallDirs)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)

if(LEGD_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(LegdTesting)
endif()

foreach(component IN LISTS LEGD_COMPONENTS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${component}/CMakeLists.txt)
    add_subdirectory(${component})
  endif()
endforeach()

if(LEGD_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(LEGD_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
include(LegdInstall)
include(LegdManPages)
include(LegdPackage)
