# Tests of controllers/, one folder per part.
foreach(sub IN ITEMS qp api common locomotion impedance_qp hqp)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
