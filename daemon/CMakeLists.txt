# daemon/: the legd daemon's parts (real-time core, state estimator) and the daemon itself.
foreach(sub IN ITEMS core estimator app)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
