# Tests of controllers/api: the C ABI, the loader, and test plugins built the way real
# plugins are (legd_add_controller_plugin: MODULE, hidden visibility, version script).
find_package(yaml-cpp REQUIRED)

# A small but real plugin: joint PD on a configured posture, with parameters.
legd_add_controller_plugin(test_plugin_joint_pd SOURCES plugins/joint_pd.cpp DEPS yaml-cpp)

# Broken plugins, one defect each (see plugins/bad_plugin.cpp).
set(bad_plugins abi_version state_size null_function null_table no_entry param_table
                param_default)
set(plugin_targets test_plugin_joint_pd)
foreach(defect IN LISTS bad_plugins)
  string(TOUPPER ${defect} define)
  set(extra)
  if(defect STREQUAL "no_entry")
    set(extra NO_ENTRY)
  endif()
  legd_add_controller_plugin(test_plugin_bad_${defect} SOURCES plugins/bad_plugin.cpp ${extra})
  target_compile_definitions(test_plugin_bad_${defect} PRIVATE LEGD_BAD_${define})
  list(APPEND plugin_targets test_plugin_bad_${defect})
endforeach()

# A plugin written in C11. Its object is compiled with C flags of its own (legd's target
# defaults carry C++-only warnings) and linked like every plugin.
add_library(test_plugin_c_damping_obj OBJECT plugins/c_damping.c)
target_link_libraries(test_plugin_c_damping_obj PRIVATE legd::controller_api)
set_target_properties(test_plugin_c_damping_obj PROPERTIES
  C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF C_VISIBILITY_PRESET hidden
  POSITION_INDEPENDENT_CODE ON)
target_compile_options(test_plugin_c_damping_obj PRIVATE -Wall -Wextra -Wpedantic
                       $<$<BOOL:${LEGD_WERROR}>:-Werror>)
legd_add_controller_plugin(test_plugin_c_damping SOURCES $<TARGET_OBJECTS:test_plugin_c_damping_obj>
                           DEPS m)
set_target_properties(test_plugin_c_damping PROPERTIES LINKER_LANGUAGE C)
list(APPEND plugin_targets test_plugin_c_damping)

# The header compiled as C11 (not through legd_target_defaults: its flags are C++'s), to
# compare C's layout with C++'s.
add_library(test_controller_api_c STATIC abi_layout.c)
target_link_libraries(test_controller_api_c PRIVATE legd::controller_api)
set_target_properties(test_controller_api_c PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON
                                                       C_EXTENSIONS OFF)
target_compile_options(test_controller_api_c PRIVATE -Wall -Wextra -Wpedantic
                       $<$<BOOL:${LEGD_WERROR}>:-Werror>)

legd_add_test(test_controller_api
  SOURCES abi_layout_test.cpp c_plugin_test.cpp loader_refusal_test.cpp lifecycle_test.cpp config_error_test.cpp
          params_test.cpp realtime_test.cpp visibility_test.cpp
  LIBS legd::controller_loader legd::test_support test_controller_api_c ${CMAKE_DL_LIBS})
target_compile_definitions(test_controller_api PRIVATE
  LEGD_TEST_API_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  LEGD_TEST_PLUGIN_JOINT_PD="$<TARGET_FILE:test_plugin_joint_pd>"
  LEGD_TEST_PLUGIN_C_DAMPING="$<TARGET_FILE:test_plugin_c_damping>"
  LEGD_TEST_PLUGIN_BAD_ABI_VERSION="$<TARGET_FILE:test_plugin_bad_abi_version>"
  LEGD_TEST_PLUGIN_BAD_STATE_SIZE="$<TARGET_FILE:test_plugin_bad_state_size>"
  LEGD_TEST_PLUGIN_BAD_NULL_FUNCTION="$<TARGET_FILE:test_plugin_bad_null_function>"
  LEGD_TEST_PLUGIN_BAD_NULL_TABLE="$<TARGET_FILE:test_plugin_bad_null_table>"
  LEGD_TEST_PLUGIN_BAD_NO_ENTRY="$<TARGET_FILE:test_plugin_bad_no_entry>"
  LEGD_TEST_PLUGIN_BAD_PARAM_TABLE="$<TARGET_FILE:test_plugin_bad_param_table>"
  LEGD_TEST_PLUGIN_BAD_PARAM_DEFAULT="$<TARGET_FILE:test_plugin_bad_param_default>")
add_dependencies(test_controller_api ${plugin_targets})
