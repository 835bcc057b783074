# tests/ mirrors the source tree; each enabled component's tests live in tests/<component>.
add_subdirectory(support)
foreach(component IN LISTS LEGD_COMPONENTS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${component}/CMakeLists.txt)
    add_subdirectory(${component})
  endif()
endforeach()

# The command-line convention of every program (docs/cli.md).
add_subdirectory(cli)

# The installed package: the .deb, its unit, its daemon, the plugin SDK (tests/install).
add_subdirectory(install)
# Across components: the fuzz targets (tests/fuzz) and the soak (tests/soak).
add_subdirectory(fuzz)
add_subdirectory(soak)
