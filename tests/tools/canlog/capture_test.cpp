// record_from_kernel: a frame as recvmsg hands it over becomes the line candump -l writes
// for it (what legd-can-record writes). On the sockets themselves: candump_interop tests.

#include "legd/canlog/capture.hpp"

#include <gtest/gtest.h>

#include <linux/can/error.h>

#include <cstring>

namespace {

using legd::canlog::format_record;
using legd::canlog::record_from_kernel;

canfd_frame frame(canid_t id, std::uint8_t len, std::uint8_t flags = 0) {
  canfd_frame f{};
  f.can_id = id;
  f.len = len;
  f.flags = flags;
  for (std::uint8_t i = 0; i < len; ++i) f.data[i] = static_cast<std::uint8_t>(0x11 * (i + 1));
  return f;
}

// 1734520000.123456789 s: the microseconds are truncated, as SO_TIMESTAMP gives them.
constexpr timespec kStamp{1734520000, 123456789};

std::string line(const canfd_frame& f, std::size_t bytes) {
  return format_record(record_from_kernel(f, bytes, kStamp, "can0"));
}

TEST(Capture, KernelFramesBecomeCandumpLines) {
  EXPECT_EQ(line(frame(0x123, 2), CAN_MTU), "(1734520000.123456) can0 123#1122");
  EXPECT_EQ(line(frame(0x1ABCDEF0 | CAN_EFF_FLAG, 1), CAN_MTU), "(1734520000.123456) can0 1ABCDEF0#11");
  EXPECT_EQ(line(frame(0x123 | CAN_RTR_FLAG, 5), CAN_MTU), "(1734520000.123456) can0 123#R5");
  EXPECT_EQ(line(frame(0x123 | CAN_RTR_FLAG, 0), CAN_MTU), "(1734520000.123456) can0 123#R");
  EXPECT_EQ(line(frame(0x12345678 | CAN_EFF_FLAG | CAN_RTR_FLAG, 8), CAN_MTU),
            "(1734520000.123456) can0 12345678#R8");
  EXPECT_EQ(line(frame(CAN_ERR_FLAG | CAN_ERR_CRTL, 8), CAN_MTU),
            "(1734520000.123456) can0 20000004#1122334455667788");
  // FD: the flags digit as the kernel set it (Linux 6.x adds CANFD_FDF, 0x4).
  EXPECT_EQ(line(frame(0x080, 2, CANFD_BRS | 0x4), CANFD_MTU), "(1734520000.123456) can0 080##51122");
  EXPECT_EQ(line(frame(0x080, 2, 0x4), CANFD_MTU), "(1734520000.123456) can0 080##41122");
  EXPECT_EQ(line(frame(0x080, 0, CANFD_BRS | CANFD_ESI), CANFD_MTU), "(1734520000.123456) can0 080##3");
  EXPECT_EQ(line(frame(0x080, 12, CANFD_BRS), CANFD_MTU),
            "(1734520000.123456) can0 080##1112233445566778899AABBCC");
}

TEST(Capture, ARecordedLineReadsBackAsTheSameRecord) {
  for (const auto& [f, bytes] : {std::pair{frame(0x123 | CAN_RTR_FLAG, 3), CAN_MTU},
                                 std::pair{frame(0x080, 64, 0x5), CANFD_MTU},
                                 std::pair{frame(CAN_ERR_FLAG | 0x40, 0), CAN_MTU}}) {
    const auto r = record_from_kernel(f, bytes, kStamp, "vcan1");
    EXPECT_EQ(legd::canlog::parse_record(format_record(r), 1), r) << format_record(r);
  }
}

TEST(Capture, OtherSizesAreRefused) {
  EXPECT_THROW(record_from_kernel(frame(0x1, 1), 20, kStamp, "can0"), std::invalid_argument);
}

}  // namespace
