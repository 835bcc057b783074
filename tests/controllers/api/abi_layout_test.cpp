// The C ABI: C and C++ agree on every size and offset, the table's frozen prefix, and
// the layout numbers the header asserts.
#include "abi_layout.h"

#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "legd/controller/plugin.hpp"

namespace {

TEST(AbiLayout, CAndCppAgreeOnEverySizeAndOffset) {
  std::vector<std::size_t> cpp;
#define LEGD_TEST_STORE(expr) cpp.push_back(expr);
  LEGD_TEST_LAYOUT(LEGD_TEST_STORE)
#undef LEGD_TEST_STORE
  std::vector<std::size_t> c(cpp.size() + 8, 0);
  const std::size_t n = legd_test_c_layout(c.data(), c.size());
  ASSERT_EQ(n, cpp.size());
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(c[i], cpp[i]) << legd_test_c_layout_name(i);
  }
}

TEST(AbiLayout, ExchangedStructsAreTriviallyCopyableStandardLayout) {
  EXPECT_TRUE(std::is_trivially_copyable_v<legd_robot_state>);
  EXPECT_TRUE(std::is_standard_layout_v<legd_robot_state>);
  EXPECT_TRUE(std::is_trivially_copyable_v<legd_controller_output>);
  EXPECT_TRUE(std::is_standard_layout_v<legd_controller_output>);
  EXPECT_TRUE(std::is_trivially_copyable_v<legd_param_desc>);
  EXPECT_TRUE(std::is_trivially_copyable_v<legd_robot_info>);
}

TEST(AbiLayout, PluginHelperTableCarriesThisBuildsVersionAndSizes) {
  struct Dummy {
    void configure(std::string_view, const legd_robot_info&) {}
    legd::controller::Status activate(const legd_robot_state&) noexcept { return 0; }
    legd::controller::Status update(const legd_robot_state&, legd_controller_output&) noexcept {
      return 0;
    }
    legd::controller::Status deactivate() noexcept { return 0; }
    std::span<const legd_param_desc> params() const noexcept { return {}; }
    legd::controller::Status param_get(std::uint32_t, double&) const noexcept { return 0; }
    legd::controller::Status param_set(std::uint32_t, double) noexcept { return 0; }
  };
  constexpr legd_controller_api api = legd::controller::make_plugin_api<Dummy>("dummy", "1");
  EXPECT_EQ(api.abi_version, LEGD_CONTROLLER_ABI_VERSION);
  EXPECT_EQ(api.sizeof_api, sizeof(legd_controller_api));
  EXPECT_EQ(api.sizeof_robot_state, sizeof(legd_robot_state));
  EXPECT_EQ(api.sizeof_controller_output, sizeof(legd_controller_output));
  EXPECT_EQ(api.sizeof_param_desc, sizeof(legd_param_desc));
  EXPECT_EQ(api.sizeof_robot_info, sizeof(legd_robot_info));
  EXPECT_NE(api.update, nullptr);
  EXPECT_NE(api.param_set, nullptr);
}

TEST(AbiLayout, ParamDescTruncatesLongStringsAndTerminates) {
  const std::string long_name(200, 'x');
  const legd_param_desc d = legd::controller::make_param_desc(long_name, "Nm/rad", "", 0, 1, 0.5);
  EXPECT_EQ(std::string(d.name).size(), LEGD_NAME_MAX - 1u);
  EXPECT_STREQ(d.unit, "Nm/rad");
}

}  // namespace
