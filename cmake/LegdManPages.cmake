# A man page per installed program, made at build time by help2man (Debian help2man) from
# the program's own --help and --version (docs/cli.md fixes their layout), gzipped and
# installed in share/man/man1. `man legd-ctl` once installed; `man -l build/man/legd-ctl.1`
# in a build tree.
find_program(LEGD_HELP2MAN help2man)
if(NOT LEGD_HELP2MAN)
  message(WARNING "help2man not found: no man pages (tools/install-deps.sh installs it)")
  return()
endif()
set(legd_man_dir ${PROJECT_BINARY_DIR}/man)
file(MAKE_DIRECTORY ${legd_man_dir})

# NAME line of each page: program|summary
set(legd_man_summaries
  "legd|the 400 Hz whole-body control daemon of a legged robot (SocketCAN, LCM)"
  "legd-sim|the simulated robot (MuJoCo) behind legd's CAN protocol"
  "legd-sim-demo|stand the simulated robot and print what it measured"
  "legd-scenario|run a scenario file with a controller plugin on the simulated robot"
  "legd-bus-budget|worst-case load of each CAN bus of a legd configuration"
  "legd-can-record|record SocketCAN traffic in candump's log format"
  "legd-can-replay|replay the devices' side of a candump log to a host"
  "legd-spy|live view of the legd LCM channels"
  "legd-tune|list, get and set the legd daemon's parameters over LCM"
  "legd-ctl|operator mode commands to the legd daemon over LCM"
  "legd-plot|CSV and a PNG over robot time from an LCM log of legd"
  "legd-lcm-spy|lcm-spy with legd's message types")

set(see_also)
foreach(entry IN LISTS legd_man_summaries)
  string(REGEX REPLACE "[|].*" "" program "${entry}")
  string(APPEND see_also ".BR ${program} (1),\n")
endforeach()
file(WRITE ${legd_man_dir}/see_also.h2m
     "[SEE ALSO]\n${see_also}.BR candump (1),\n.BR lcm-logger (1),\n.BR lcm-spy (1).\n"
     ".PP\nThe documentation in ${CMAKE_INSTALL_FULL_DOCDIR} (README.md, docs/*.md).\n")

set(legd_man_pages)
foreach(entry IN LISTS legd_man_summaries)
  string(REGEX REPLACE "[|].*" "" program "${entry}")
  string(REGEX REPLACE "^[^|]*[|]" "" summary "${entry}")
  if(TARGET ${program})
    set(exe $<TARGET_FILE:${program}>)
    set(depends ${program})
  elseif(program STREQUAL "legd-lcm-spy" AND TARGET legd_lcm_jar)
    set(exe ${LEGD_LCM_SPY_SCRIPT})
    set(depends legd_lcm_jar ${LEGD_LCM_SPY_SCRIPT})
  else()
    continue()
  endif()
  set(page ${legd_man_dir}/${program}.1)
  add_custom_command(
    OUTPUT ${page} ${page}.gz
    COMMAND ${LEGD_HELP2MAN} --no-info --section 1 --name ${summary} --include ${legd_man_dir}/see_also.h2m
            --output ${page} ${exe}
    COMMAND gzip -9n -k -f ${page}
    DEPENDS ${depends} ${legd_man_dir}/see_also.h2m
    COMMENT "help2man ${program}"
    VERBATIM)
  list(APPEND legd_man_pages ${page}.gz)
endforeach()
add_custom_target(legd_man_pages ALL DEPENDS ${legd_man_pages})
install(FILES ${legd_man_pages} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
