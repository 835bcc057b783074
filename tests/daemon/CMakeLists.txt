# Tests of daemon/, one folder per part.
foreach(sub IN ITEMS core estimator app systemd vcan)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
