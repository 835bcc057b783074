# Tests of lcmtypes/ (the legd_msgs types, defaults.hpp) and of tools/netns-run.

# Samples of every type and field-by-field comparisons, shared by both C++ tests.
add_library(legd_lcmtypes_samples STATIC sample_messages.cpp)
target_link_libraries(legd_lcmtypes_samples PUBLIC legd::lcmtypes GTest::gtest GTest::gmock)
legd_target_defaults(legd_lcmtypes_samples)

# Host side, no network: encode/decode of every type, the default URL, channel names.
legd_add_test(test_lcm_codec SOURCES codec_test.cpp
              LIBS legd_lcmtypes_samples legd::test_support LABELS lcmtypes)

# Every type over udpm with the default URL, inside tools/netns-run's namespace.
legd_add_test(test_lcm_roundtrip SOURCES roundtrip_test.cpp
              LIBS legd_lcmtypes_samples NETNS TIMEOUT 120 LABELS lcmtypes)

# tools/netns-run itself: namespace contents, exit status, arguments, nesting, errors.
add_test(NAME test_netns_run
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/netns_run_test.sh ${LEGD_NETNS_RUN})
set_tests_properties(test_netns_run PROPERTIES TIMEOUT 60 LABELS "lcmtypes;lcm")
