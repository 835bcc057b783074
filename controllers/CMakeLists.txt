# controllers/: the QP solver, the plugin API and the controller plugins.
foreach(sub IN ITEMS qp api common locomotion impedance_qp hqp)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
