// ControllerPlugin::load refuses every broken plugin with a message naming the file and
// the reason, and accepts a good one.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "test_util.hpp"

namespace {

using legd::controller::ControllerPlugin;
using legd::controller::test::plugin_error;
using ::testing::HasSubstr;

std::string load_error(const std::string& path) {
  return plugin_error([&] { (void)ControllerPlugin::load(path); });
}

TEST(LoaderRefusal, AcceptsTheGoodPlugin) {
  const auto plugin = ControllerPlugin::load(legd::controller::test::kJointPd);
  EXPECT_EQ(plugin->name(), "joint_pd");
  EXPECT_EQ(plugin->version(), "1.0.0");
  EXPECT_EQ(plugin->api().abi_version, LEGD_CONTROLLER_ABI_VERSION);
  EXPECT_EQ(plugin->path(), legd::controller::test::kJointPd);
}

TEST(LoaderRefusal, NonexistentFileIsNamed) {
  const std::string path = "/nonexistent/dir/liblegd_missing_plugin.so";
  const std::string e = load_error(path);
  EXPECT_THAT(e, HasSubstr("cannot load controller plugin '" + path + "'"));
  EXPECT_THAT(e, HasSubstr("No such file"));  // dlerror's text
}

TEST(LoaderRefusal, FileThatIsNotASharedObject) {
  const std::string path = legd::controller::test::kJointPdYaml.string();
  const std::string e = load_error(path);
  EXPECT_THAT(e, HasSubstr("'" + path + "'"));
  EXPECT_THAT(e, HasSubstr("invalid ELF header"));  // dlerror's text
}

TEST(LoaderRefusal, WrongAbiVersionNamesBothVersions) {
  const std::string e = load_error(LEGD_TEST_PLUGIN_BAD_ABI_VERSION);
  EXPECT_THAT(e, HasSubstr(LEGD_TEST_PLUGIN_BAD_ABI_VERSION));
  EXPECT_THAT(e, HasSubstr("ABI version mismatch: plugin has " +
                           std::to_string(LEGD_CONTROLLER_ABI_VERSION + 6) + ", host expects " +
                           std::to_string(LEGD_CONTROLLER_ABI_VERSION)));
}

TEST(LoaderRefusal, WrongStructSizeNamesStructAndBothSizes) {
  const std::string e = load_error(LEGD_TEST_PLUGIN_BAD_STATE_SIZE);
  EXPECT_THAT(e, HasSubstr(LEGD_TEST_PLUGIN_BAD_STATE_SIZE));
  EXPECT_THAT(e, HasSubstr("struct size mismatch: sizeof(legd_robot_state) is " +
                           std::to_string(sizeof(legd_robot_state) + 8) + " in the plugin, " +
                           std::to_string(sizeof(legd_robot_state)) + " in the host"));
  EXPECT_THAT(e, ::testing::Not(HasSubstr("legd_controller_output")));  // only the real one
}

TEST(LoaderRefusal, MissingEntryPoint) {
  const std::string e = load_error(LEGD_TEST_PLUGIN_BAD_NO_ENTRY);
  EXPECT_THAT(e, HasSubstr(LEGD_TEST_PLUGIN_BAD_NO_ENTRY));
  EXPECT_THAT(e, HasSubstr("has no entry point 'legd_controller_entry'"));
  EXPECT_THAT(e, HasSubstr("undefined symbol"));  // dlerror's text
}

TEST(LoaderRefusal, NullFunctionPointersAreListed) {
  const std::string e = load_error(LEGD_TEST_PLUGIN_BAD_NULL_FUNCTION);
  EXPECT_THAT(e, HasSubstr(LEGD_TEST_PLUGIN_BAD_NULL_FUNCTION));
  EXPECT_THAT(e, HasSubstr("null function pointer(s) in the API table: update, param_set"));
}

TEST(LoaderRefusal, NullTable) {
  const std::string e = load_error(LEGD_TEST_PLUGIN_BAD_NULL_TABLE);
  EXPECT_THAT(e, HasSubstr(LEGD_TEST_PLUGIN_BAD_NULL_TABLE));
  EXPECT_THAT(e, HasSubstr("legd_controller_entry() returned null"));
}

TEST(LoaderRefusal, BadParameterTableIsRefusedAtConfigure) {
  using legd::controller::ControllerInstance;
  using legd::controller::Lifecycle;
  ControllerInstance dup(ControllerPlugin::load(LEGD_TEST_PLUGIN_BAD_PARAM_TABLE));
  EXPECT_THAT(plugin_error([&] { dup.configure("", legd::controller::test::anymal_info()); }),
              HasSubstr("controller 'bad_plugin' (" LEGD_TEST_PLUGIN_BAD_PARAM_TABLE
                        "): bad parameter table: parameter 1: duplicate name 'ga'"));
  EXPECT_EQ(dup.state(), Lifecycle::kFailed);
  EXPECT_TRUE(dup.params().empty());

  ControllerInstance def(ControllerPlugin::load(LEGD_TEST_PLUGIN_BAD_PARAM_DEFAULT));
  EXPECT_THAT(plugin_error([&] { def.configure("", legd::controller::test::anymal_info()); }),
              HasSubstr("bad parameter table: default value of gb: 11 is out of range [0, 10]"));
}

TEST(LoaderRefusal, EmptyPath) { EXPECT_THAT(load_error(""), HasSubstr("empty path")); }

}  // namespace
