# Java classes of legd's LCM types for lcm-spy (Debian liblcm-java): lcm-gen --java, javac
# against lcm.jar, one jar, installed as share/java/legd-msgs.jar; and legd-lcm-spy, which
# starts lcm-spy with it (and without Debian's wrapper's -Xincgc, which Java 17 rejects).
# Skipped, with a note, without javac or lcm.jar (tools/install-deps.sh installs both).
find_package(Java 11 COMPONENTS Development QUIET)
find_file(LEGD_LCM_JAR lcm.jar PATHS /usr/share/java NO_DEFAULT_PATH)
find_file(LEGD_JCHART2D_JAR jchart2d.jar PATHS /usr/share/java NO_DEFAULT_PATH)
if(NOT Java_JAVAC_EXECUTABLE OR NOT Java_JAR_EXECUTABLE OR NOT LEGD_LCM_JAR)
  message(STATUS "legd: no javac/jar or /usr/share/java/lcm.jar (Debian default-jdk-headless, "
                 "liblcm-java): no legd-msgs.jar, no legd-lcm-spy")
  return()
endif()

set(gen ${CMAKE_CURRENT_BINARY_DIR}/src)
set(classes ${CMAKE_CURRENT_BINARY_DIR}/classes)
set(jar ${CMAKE_CURRENT_BINARY_DIR}/legd-msgs.jar)
file(GLOB lcm_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/lcmtypes/*.lcm)
add_custom_command(
  OUTPUT ${jar}
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${gen} ${classes}
  COMMAND ${LEGD_LCM_GEN} --java --jpath ${gen} ${lcm_files}
  COMMAND ${CMAKE_COMMAND} -DJAVAC=${Java_JAVAC_EXECUTABLE} -DCLASSPATH=${LEGD_LCM_JAR}
          -DSOURCES=${gen} -DCLASSES=${classes} -P ${CMAKE_CURRENT_SOURCE_DIR}/javac.cmake
  COMMAND ${Java_JAR_EXECUTABLE} cf ${jar} -C ${classes} .
  DEPENDS ${lcm_files} ${CMAKE_CURRENT_SOURCE_DIR}/javac.cmake
  COMMENT "lcm-gen --java, javac, jar: legd-msgs.jar"
  VERBATIM)
add_custom_target(legd_lcm_jar ALL DEPENDS ${jar})

# The wrapper, for the build tree and for the install (where the jar is found beside it).
set(LEGD_LCM_SPY_SCRIPT ${CMAKE_CURRENT_BINARY_DIR}/legd-lcm-spy CACHE INTERNAL "")
set(LEGD_VERSION ${PROJECT_VERSION})
set(LEGD_BUILD_JAR ${jar})
set(LEGD_BUILD_SCRIPT_DIR ${CMAKE_CURRENT_BINARY_DIR})
set(LEGD_SYSTEM_LCM_JAR ${LEGD_LCM_JAR})
set(LEGD_INSTALL_JAR_FROM_BIN ../${CMAKE_INSTALL_DATADIR}/java/legd-msgs.jar)
configure_file(legd-lcm-spy.in ${LEGD_LCM_SPY_SCRIPT} @ONLY
               FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
                                WORLD_READ WORLD_EXECUTE)
install(FILES ${jar} DESTINATION ${CMAKE_INSTALL_DATADIR}/java)
install(PROGRAMS ${LEGD_LCM_SPY_SCRIPT} DESTINATION ${CMAKE_INSTALL_BINDIR})
