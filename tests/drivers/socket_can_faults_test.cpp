// SocketCanBus faults on vcan: interface checks at open, receive queue overflow, frames
// the transport does not represent, an interface going down. Needs vcan0 and vcan1
// (legd_add_test(... VCAN 2)); the test changes vcan1's state, which is private to this
// run (its own network namespace or user-mode Linux guest).
#include <linux/can.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "legd/drivers/socket_can_bus.hpp"
#include "vcan_helpers.hpp"

namespace legd::drivers {
namespace {

using test::fd_options;
using test::pattern;
using test::receive_frames;

// Brings `name` down, optionally sets its MTU [bytes], and brings it up again if `up`.
void configure_link(const char* name, bool up, int mtu = 0) {
  const int s = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  ASSERT_GE(s, 0) << std::strerror(errno);
  ifreq request{};
  std::strncpy(request.ifr_name, name, IFNAMSIZ - 1);
  ASSERT_EQ(::ioctl(s, SIOCGIFFLAGS, &request), 0) << std::strerror(errno);
  const short flags = request.ifr_flags;
  request.ifr_flags = static_cast<short>(flags & ~IFF_UP);
  ASSERT_EQ(::ioctl(s, SIOCSIFFLAGS, &request), 0) << std::strerror(errno);
  if (mtu != 0) {
    request.ifr_mtu = mtu;
    ASSERT_EQ(::ioctl(s, SIOCSIFMTU, &request), 0) << std::strerror(errno);
  }
  if (up) {
    request.ifr_flags = static_cast<short>(flags | IFF_UP);
    ASSERT_EQ(::ioctl(s, SIOCSIFFLAGS, &request), 0) << std::strerror(errno);
  }
  ::close(s);
}

// Returns the invalid_argument message of open(), or fails the test.
std::string open_refusal(const char* name, const SocketCanOptions& options) {
  try {
    SocketCanBus bus(name, options);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "open(" << name << ") did not refuse";
  return {};
}

TEST(SocketCanFaults, OpenChecksTheInterface) {
  EXPECT_NE(open_refusal("lo", {}).find("lo: not a CAN interface"), std::string::npos);

  configure_link("vcan1", /*up=*/false);
  EXPECT_NE(open_refusal("vcan1", {}).find("vcan1: interface is down"), std::string::npos);

  configure_link("vcan1", /*up=*/true, CAN_MTU);  // classic-only interface
  const std::string message = open_refusal("vcan1", fd_options());
  EXPECT_NE(message.find("vcan1: CAN FD requested but the interface MTU is 16"),
            std::string::npos)
      << message;
  EXPECT_NO_THROW(SocketCanBus("vcan1", {}));

  configure_link("vcan1", /*up=*/true, CANFD_MTU);
  EXPECT_NO_THROW(SocketCanBus("vcan1", fd_options()));
}

// SO_RXQ_OVFL: frames the kernel dropped for a full receive queue are counted, exactly,
// once the next frame that fits is received.
TEST(SocketCanFaults, ReceiveQueueOverflowIsCounted) {
  SocketCanOptions small;
  small.receive_buffer_bytes = 1;  // the kernel's minimum: a handful of frames
  SocketCanBus rx("vcan0", small);
  SocketCanBus tx("vcan0", {});
  std::vector<CanFrame> burst;
  for (std::uint32_t i = 0; i < 100; ++i) burst.push_back(make_classic_frame(i, pattern(8, 1)));
  const std::size_t sent = tx.send(burst);
  ASSERT_GT(sent, 50u);

  std::array<CanFrame, 128> got;
  std::size_t kept = receive_frames(rx, 1).size();  // wait for the first, then drain
  kept += rx.receive(got);
  ASSERT_GE(kept, 1u);
  ASSERT_LT(kept, sent) << "the receive queue did not overflow; test premise broken";
  EXPECT_EQ(rx.counters().rx_overflow, 0u);  // not known yet: no later frame carried it

  const CanFrame sentinel = make_classic_frame(0x7FF, pattern(2, 2));
  ASSERT_EQ(tx.send({&sentinel, 1}), 1u);
  EXPECT_EQ(receive_frames(rx, 1), std::vector<CanFrame>{sentinel});
  EXPECT_EQ(rx.counters().rx_overflow, sent - kept);
  EXPECT_EQ(rx.counters().rx_frames, kept + 1);
}

// A remote request (RTR) is not representable in CanFrame: counted and skipped.
TEST(SocketCanFaults, RemoteRequestIsCountedAsBadAndSkipped) {
  SocketCanBus rx("vcan0", {});
  const int raw = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  ASSERT_GE(raw, 0);
  sockaddr_can address{};
  address.can_family = AF_CAN;
  address.can_ifindex = static_cast<int>(::if_nametoindex("vcan0"));
  ASSERT_EQ(::bind(raw, reinterpret_cast<sockaddr*>(&address), sizeof(address)), 0);
  can_frame remote{};
  remote.can_id = 0x123 | CAN_RTR_FLAG;
  remote.len = 2;
  can_frame data{};
  data.can_id = 0x124;
  data.len = 1;
  data.data[0] = 0x5A;
  ASSERT_EQ(::write(raw, &remote, sizeof(remote)), static_cast<ssize_t>(sizeof(remote)));
  ASSERT_EQ(::write(raw, &data, sizeof(data)), static_cast<ssize_t>(sizeof(data)));
  ::close(raw);

  const std::uint8_t payload[] = {0x5A};
  EXPECT_EQ(receive_frames(rx, 1), std::vector<CanFrame>{make_classic_frame(0x124, payload)});
  EXPECT_EQ(rx.counters().rx_bad_frames, 1u);
  EXPECT_EQ(rx.counters().rx_frames, 1u);
}

// An interface going down is a counted fault, not an exception, and the bus recovers.
TEST(SocketCanFaults, InterfaceDownIsCountedAndRecovers) {
  SocketCanBus bus("vcan1", fd_options());
  SocketCanBus peer("vcan1", fd_options());
  configure_link("vcan1", /*up=*/false);

  std::array<CanFrame, 4> out;
  EXPECT_EQ(bus.receive(out), 0u);
  EXPECT_EQ(bus.counters().rx_errors, 1u);
  EXPECT_EQ(bus.counters().rx_last_errno, ENETDOWN);

  const std::vector<CanFrame> frames = {make_fd_frame(0x10, pattern(64, 1)),
                                        make_fd_frame(0x11, pattern(8, 2)),
                                        make_fd_frame(0x12, pattern(8, 3))};
  EXPECT_EQ(bus.send(frames), 0u);
  EXPECT_EQ(bus.counters().tx_errors, 1u);
  EXPECT_EQ(bus.counters().tx_last_errno, ENETDOWN);
  EXPECT_EQ(bus.counters().tx_dropped, 3u);

  configure_link("vcan1", /*up=*/true);
  EXPECT_EQ(bus.send(frames), 3u);
  // The peer saw the same ENETDOWN once; after that it receives normally.
  EXPECT_EQ(receive_frames(peer, 3), frames);
  EXPECT_EQ(peer.counters().rx_errors, 1u);
}

}  // namespace
}  // namespace legd::drivers
