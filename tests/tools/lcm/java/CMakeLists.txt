# The Java classes of legd's types as lcm-spy uses them (tools/lcm/java), headless, in a
# private network namespace (lcm-logger logs what publish_samples sends).
if(NOT TARGET legd_lcm_jar)
  return()
endif()
legd_add_executable(legd-test-publish-samples SOURCES publish_samples.cpp DEPS legd_lcmtypes_samples)
target_include_directories(legd-test-publish-samples PRIVATE ${PROJECT_SOURCE_DIR}/tests/lcmtypes)
set(classes ${CMAKE_CURRENT_BINARY_DIR}/classes)
add_custom_command(
  OUTPUT ${classes}/DecodeLog.class
  COMMAND ${Java_JAVAC_EXECUTABLE} -nowarn --release 11 -cp ${LEGD_LCM_JAR} -d ${classes}
          ${CMAKE_CURRENT_SOURCE_DIR}/DecodeLog.java
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/DecodeLog.java
  COMMENT "javac DecodeLog.java"
  VERBATIM)
add_custom_target(legd_test_decode_log ALL DEPENDS ${classes}/DecodeLog.class)
add_test(NAME test_lcm_spy_classes
         COMMAND ${LEGD_NETNS_RUN} -- ${CMAKE_CURRENT_SOURCE_DIR}/lcm_spy_test.sh
                 $<TARGET_FILE:legd-test-publish-samples> ${LEGD_LCM_SPY_SCRIPT} ${classes})
set_tests_properties(test_lcm_spy_classes PROPERTIES LABELS "lcm;lcm_tools" TIMEOUT 120)
