// SocketCanBus::open() failures that need no CAN interface: run on any host, including
// this project's CI kernel that has no CAN at all.
#include <gtest/gtest.h>

#include <cerrno>
#include <stdexcept>
#include <string>
#include <system_error>

#include "legd/drivers/socket_can_bus.hpp"

namespace legd::drivers {
namespace {

// Runs open() and returns the exception's message, failing the test if none is thrown.
template <class Exception>
std::string open_error(const std::string& name, const SocketCanOptions& options = {}) {
  SocketCanBus bus;
  try {
    bus.open(name, options);
  } catch (const Exception& e) {
    EXPECT_FALSE(bus.is_open());
    return e.what();
  }
  ADD_FAILURE() << "open(" << name << ") did not throw";
  return {};
}

TEST(SocketCanOpen, ClosedUntilOpened) {
  SocketCanBus bus;
  EXPECT_FALSE(bus.is_open());
  EXPECT_EQ(bus.native_handle(), -1);
}

TEST(SocketCanOpen, RefusesBadInterfaceNames) {
  EXPECT_NE(open_error<std::invalid_argument>("").find("empty"), std::string::npos);
  const std::string long_name = "can_interface_16";  // 16 characters, IFNAMSIZ is 16
  EXPECT_NE(open_error<std::invalid_argument>(long_name).find(long_name), std::string::npos);
}

TEST(SocketCanOpen, RefusesBadOptions) {
  SocketCanOptions options;
  options.max_batch = 0;
  EXPECT_NE(open_error<std::invalid_argument>("vcan0", options).find("vcan0: max_batch"),
            std::string::npos);
  options.max_batch = 1025;
  EXPECT_NE(open_error<std::invalid_argument>("vcan0", options).find("max_batch"),
            std::string::npos);

  options = {};
  options.filters.assign(513, CanFilter{});
  EXPECT_NE(open_error<std::invalid_argument>("vcan0", options).find("513"), std::string::npos);

  options = {};
  options.filters = {{0x100, 0x7FF, false}, {0x800, 0x7FF, false}};  // 0x800 needs 29 bits
  EXPECT_NE(open_error<std::invalid_argument>("vcan0", options).find("filter 1"),
            std::string::npos);

  options = {};
  options.receive_buffer_bytes = -1;
  EXPECT_NE(open_error<std::invalid_argument>("vcan0", options).find("receive_buffer_bytes"),
            std::string::npos);
}

// Here the kernel has no CAN (EAFNOSUPPORT, and the message says what to do); on a
// kernel with CAN the interface does not exist (ENODEV). The name is in both messages.
TEST(SocketCanOpen, NonexistentInterfaceThrowsWithItsName) {
  SocketCanBus bus;
  try {
    bus.open("legdnone0", {});
    FAIL() << "opened an interface that does not exist";
  } catch (const std::system_error& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind("legdnone0: ", 0), 0u) << message;
    if (e.code().value() == EAFNOSUPPORT) {
      EXPECT_NE(message.find("no CAN support"), std::string::npos) << message;
      EXPECT_NE(message.find("tools/vcan-run"), std::string::npos) << message;
    } else {
      EXPECT_EQ(e.code().value(), ENODEV) << message;
      EXPECT_NE(message.find("no such interface"), std::string::npos) << message;
    }
  }
  EXPECT_FALSE(bus.is_open());
}

}  // namespace
}  // namespace legd::drivers
