# Tests of tools/, one folder per tool.
foreach(sub IN ITEMS sim sim_can canlog scenario lcm)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
