# cmake -DCOMMAND=<program> -DARGS=<list> -DEXIT=<status> -DMATCH=<list of regexes> -P check_run.cmake
# Runs the program and fails unless it exits with EXIT and its output (stdout and stderr
# together) matches every regular expression of MATCH. Used by the scenario CLI tests.
execute_process(COMMAND ${COMMAND} ${ARGS} RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
set(all "${out}${err}")
message("${all}")
if(NOT "${status}" STREQUAL "${EXIT}")
  message(FATAL_ERROR "exit status ${status}, expected ${EXIT}")
endif()
foreach(re IN LISTS MATCH)
  if(NOT all MATCHES "${re}")
    message(FATAL_ERROR "output does not match: ${re}")
  endif()
endforeach()
