// SocketCanBus on a real (virtual) CAN interface: two sockets on vcan0 exchange frames.
// Runs under tools/vcan-run (ctest does that: legd_add_test(... VCAN 2)).
#include <poll.h>
#include <sys/socket.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <csignal>
#include <cstdint>
#include <vector>

#include "legd/drivers/socket_can_bus.hpp"
#include "legd/testing/alloc_counter.hpp"
#include "vcan_helpers.hpp"

// Counts the library's sendmmsg/recvmmsg system calls: this definition takes the place of
// glibc's in the test binary and forwards to the kernel.
namespace {
std::atomic<int> sendmmsg_calls{0};
std::atomic<int> recvmmsg_calls{0};
}  // namespace

extern "C" int sendmmsg(int fd, mmsghdr* messages, unsigned int count, int flags) {
  sendmmsg_calls.fetch_add(1);
  return static_cast<int>(::syscall(SYS_sendmmsg, fd, messages, count, flags));
}

extern "C" int recvmmsg(int fd, mmsghdr* messages, unsigned int count, int flags,
                        timespec* timeout) {
  recvmmsg_calls.fetch_add(1);
  return static_cast<int>(::syscall(SYS_recvmmsg, fd, messages, count, flags, timeout));
}

namespace legd::drivers {
namespace {

using test::fd_options;
using test::pattern;
using test::receive_frames;

constexpr const char* kBus = "vcan0";

TEST(SocketCanVcan, ClassicFramesArriveIntactAndInOrder) {
  SocketCanBus tx(kBus, {});
  SocketCanBus rx(kBus, {});
  const std::vector<CanFrame> sent = {
      make_classic_frame(0x123, pattern(8, 1)),
      make_classic_frame(0x1ABCDEF, pattern(3, 2), /*extended=*/true),
      make_classic_frame(0x7FF, {}),
      make_classic_frame(0x000, pattern(1, 3)),
  };
  EXPECT_EQ(tx.send(sent), sent.size());
  EXPECT_EQ(receive_frames(rx, sent.size()), sent);
  EXPECT_EQ(tx.counters().tx_frames, sent.size());
  EXPECT_EQ(rx.counters().rx_frames, sent.size());
  EXPECT_EQ(rx.counters().rx_bad_frames, 0u);
}

TEST(SocketCanVcan, FdFramesKeepLengthFlagsAndPayload) {
  SocketCanBus tx(kBus, fd_options());
  SocketCanBus rx(kBus, fd_options());
  ASSERT_TRUE(tx.fd_enabled());
  const std::vector<CanFrame> sent = {
      make_fd_frame(0x101, pattern(64, 10), /*brs=*/true),
      make_fd_frame(0x102, pattern(12, 20), /*brs=*/false),
      make_fd_frame(0x18FF0102, pattern(48, 30), /*brs=*/true, /*extended=*/true),
      make_fd_frame(0x103, {}, /*brs=*/false),
      make_classic_frame(0x104, pattern(8, 40)),  // classic frames still work on an FD bus
  };
  EXPECT_EQ(tx.send(sent), sent.size());
  const std::vector<CanFrame> got = receive_frames(rx, sent.size());
  ASSERT_EQ(got.size(), sent.size());
  EXPECT_EQ(got, sent);
  EXPECT_EQ(got[0].len, 64);
  EXPECT_EQ(got[1].len, 12);
  EXPECT_TRUE(got[0].fd && got[0].brs);
  EXPECT_FALSE(got[4].fd);
}

// Decision: an FD frame whose length no controller can send (9, 33, ...) is refused and
// counted, not padded: padding would change what the receiver sees, so the sender must pad
// on purpose (round_up_fd_length). The valid frames around it still go, in order.
TEST(SocketCanVcan, InvalidFrameIsRefusedAndTheRestOfTheBatchGoes) {
  SocketCanBus tx(kBus, fd_options());
  SocketCanBus rx(kBus, fd_options());
  const CanFrame first = make_fd_frame(0x201, pattern(12, 1));
  const CanFrame nine_bytes = make_fd_frame(0x202, pattern(9, 2));
  const CanFrame last = make_fd_frame(0x203, pattern(16, 3));
  const std::vector<CanFrame> batch = {first, nine_bytes, last};
  EXPECT_EQ(tx.send(batch), 2u);
  EXPECT_EQ(tx.counters().tx_bad_frames, 1u);
  EXPECT_EQ(tx.counters().tx_frames, 2u);
  EXPECT_EQ(receive_frames(rx, 2), (std::vector<CanFrame>{first, last}));
  std::array<CanFrame, 4> more;
  EXPECT_EQ(rx.receive(more), 0u);
}

TEST(SocketCanVcan, ClassicBusNeitherSendsNorReceivesFdFrames) {
  SocketCanBus classic(kBus, {});
  SocketCanBus fd(kBus, fd_options());
  const std::vector<CanFrame> fd_frame = {make_fd_frame(0x301, pattern(8, 1))};
  EXPECT_EQ(classic.send(fd_frame), 0u);
  EXPECT_EQ(classic.counters().tx_bad_frames, 1u);

  // An FD frame on the bus is not delivered to the classic socket; the sentinel after it is.
  const CanFrame sentinel = make_classic_frame(0x302, pattern(2, 2));
  EXPECT_EQ(fd.send(fd_frame), 1u);
  EXPECT_EQ(fd.send({&sentinel, 1}), 1u);
  EXPECT_EQ(receive_frames(classic, 1), std::vector<CanFrame>{sentinel});
  std::array<CanFrame, 4> more;
  EXPECT_EQ(classic.receive(more), 0u);
}

TEST(SocketCanVcan, FiltersPassMatchedIdsAndDropTheOthers) {
  SocketCanOptions options;
  options.filters = {
      {0x100, 0x7F0, false},           // standard 0x100..0x10F
      {0x18FF0001, 0x1FFFFFFF, true},  // exactly this extended id
  };
  SocketCanBus rx(kBus, options);
  SocketCanBus tx(kBus, {});
  const CanFrame pass1 = make_classic_frame(0x105, pattern(1, 1));
  const CanFrame pass2 = make_classic_frame(0x10F, pattern(2, 2));
  const CanFrame pass3 = make_classic_frame(0x18FF0001, pattern(3, 3), true);
  const CanFrame sentinel = make_classic_frame(0x100, pattern(4, 4));
  const std::vector<CanFrame> sent = {
      pass1,
      make_classic_frame(0x205, pattern(1, 5)),              // id outside the mask
      pass2,
      make_classic_frame(0x105, pattern(1, 6), true),        // same bits, extended format
      pass3,
      make_classic_frame(0x18FF0002, pattern(1, 7), true),  // differs in the lowest bit
      make_classic_frame(0x001, pattern(1, 8)),
      sentinel,
  };
  EXPECT_EQ(tx.send(sent), sent.size());
  // Delivery is in order, so once the sentinel is in, every dropped frame was dropped.
  EXPECT_EQ(receive_frames(rx, 4), (std::vector<CanFrame>{pass1, pass2, pass3, sentinel}));
  std::array<CanFrame, 8> more;
  EXPECT_EQ(rx.receive(more), 0u);
}

TEST(SocketCanVcan, ReceiveOnAnEmptySocketReturnsZeroAtOnce) {
  SocketCanBus bus(kBus, {});
  std::array<CanFrame, 8> out;
  // A receive that blocked would hang here: SIGALRM then ends the test binary (a failure).
  ::alarm(10);
  const int calls_before = recvmmsg_calls.load();
  EXPECT_EQ(bus.receive(out), 0u);
  EXPECT_EQ(recvmmsg_calls.load() - calls_before, 1);  // one non-blocking look, no retry
  EXPECT_EQ(bus.receive(std::span<CanFrame>{}), 0u);
  EXPECT_EQ(recvmmsg_calls.load() - calls_before, 1);  // nothing asked, nothing called
  EXPECT_EQ(bus.send(std::span<const CanFrame>{}), 0u);
  ::alarm(0);
  EXPECT_EQ(bus.counters().rx_frames, 0u);
  EXPECT_EQ(bus.counters().rx_errors, 0u);
}

TEST(SocketCanVcan, OwnMessagesAreNotReceivedUnlessAskedFor) {
  SocketCanBus quiet(kBus, {});
  SocketCanOptions echo_options;
  echo_options.receive_own_messages = true;
  SocketCanBus echo(kBus, echo_options);
  const CanFrame from_quiet = make_classic_frame(0x401, pattern(1, 1));
  const CanFrame from_echo = make_classic_frame(0x402, pattern(2, 2));
  EXPECT_EQ(quiet.send({&from_quiet, 1}), 1u);
  EXPECT_EQ(echo.send({&from_echo, 1}), 1u);
  EXPECT_EQ(receive_frames(echo, 2), (std::vector<CanFrame>{from_quiet, from_echo}));
  EXPECT_EQ(receive_frames(quiet, 1), std::vector<CanFrame>{from_echo});
  std::array<CanFrame, 4> more;
  EXPECT_EQ(quiet.receive(more), 0u);  // its own frame did not come back
}

std::vector<CanFrame> numbered_frames(std::size_t count) {
  std::vector<CanFrame> frames;
  for (std::size_t i = 0; i < count; ++i) {
    frames.push_back(make_fd_frame(0x500 + static_cast<std::uint32_t>(i),
                                   pattern(i % 2 == 0 ? 64 : 8, static_cast<std::uint8_t>(i))));
  }
  return frames;
}

TEST(SocketCanVcan, ThirtyTwoFramesGoOutInOneSystemCallAndArriveInOrder) {
  SocketCanOptions options = fd_options();
  options.max_batch = 32;
  SocketCanBus tx(kBus, options);
  SocketCanBus rx(kBus, fd_options());
  const std::vector<CanFrame> sent = numbered_frames(32);
  const int calls_before = sendmmsg_calls.load();
  EXPECT_EQ(tx.send(sent), 32u);
  EXPECT_EQ(sendmmsg_calls.load() - calls_before, 1);
  EXPECT_EQ(receive_frames(rx, 32), sent);
}

TEST(SocketCanVcan, LongerSpansTakeOneSystemCallPerBatch) {
  SocketCanOptions options = fd_options();
  options.max_batch = 32;
  SocketCanBus tx(kBus, options);
  SocketCanBus rx(kBus, options);
  const std::vector<CanFrame> sent = numbered_frames(70);
  const int send_calls_before = sendmmsg_calls.load();
  EXPECT_EQ(tx.send(sent), 70u);
  EXPECT_EQ(sendmmsg_calls.load() - send_calls_before, 3);  // 32 + 32 + 6

  EXPECT_EQ(receive_frames(rx, 70), sent);
  EXPECT_EQ(rx.counters().rx_frames, 70u);
}

TEST(SocketCanVcan, SendAndReceiveMakeNoHeapAllocation) {
  SocketCanBus tx(kBus, fd_options());
  SocketCanBus rx(kBus, fd_options());
  const std::vector<CanFrame> sent = numbered_frames(32);
  std::array<CanFrame, 64> got;
  std::size_t sent_count = 0;
  std::size_t received = 0;
  std::size_t allocations = 0;
  {
    legd::testing::AllocationCounter counter;
    sent_count = tx.send(sent);
    while (received < sent.size()) {
      const std::size_t n = rx.receive(std::span<CanFrame>(got).subspan(received));
      received += n;
      if (n == 0) {
        pollfd waiting{rx.native_handle(), POLLIN, 0};
        if (::poll(&waiting, 1, 5000) <= 0) break;
      }
    }
    allocations = counter.allocations();
  }
  EXPECT_EQ(sent_count, sent.size());
  ASSERT_EQ(received, sent.size()) << "the path under test did not run";
  EXPECT_EQ(allocations, 0u);
  EXPECT_TRUE(std::equal(sent.begin(), sent.end(), got.begin()));
}

TEST(SocketCanVcan, MovedBusKeepsWorking) {
  SocketCanBus original(kBus, {});
  SocketCanBus moved(std::move(original));
  // NOLINTNEXTLINE(bugprone-use-after-move): the moved-from state is what is checked
  EXPECT_FALSE(original.is_open());
  SocketCanBus rx;
  rx = SocketCanBus(kBus, {});
  const CanFrame frame = make_classic_frame(0x600, pattern(8, 1));
  EXPECT_EQ(moved.send({&frame, 1}), 1u);
  EXPECT_EQ(receive_frames(rx, 1), std::vector<CanFrame>{frame});
}

}  // namespace
}  // namespace legd::drivers
