// InMemoryCanBus: the CanBus contract, its overflow rule, FD refusal and detached ends,
// and zero allocations per send/receive. Any host.
#include "legd/drivers/in_memory_bus.hpp"

#include <gtest/gtest.h>

#include <array>
#include <stdexcept>
#include <vector>

#include "bus_contract.hpp"
#include "legd/testing/alloc_counter.hpp"

namespace legd::drivers {
namespace {

bool no_wait(CanBus&) { return false; }  // frames are there at once, or never

TEST(InMemoryBus, MeetsTheCanBusContract) {
  auto [a, b] = make_in_memory_bus_pair();
  test::check_bus_contract(a, b, no_wait);
  test::check_bus_contract(b, a, no_wait);  // symmetric
}

TEST(InMemoryBus, FullRingDropsAndCountsOverflowAtTheReceiver) {
  auto [a, b] = make_in_memory_bus_pair({/*capacity=*/4, /*fd=*/true});
  std::vector<CanFrame> frames;
  for (std::uint32_t i = 0; i < 7; ++i) frames.push_back(test::numbered_frame(i, 8, true));
  EXPECT_EQ(a.send(frames), 7u);  // the sender cannot know, like a socket
  EXPECT_EQ(b.pending(), 4u);
  std::array<CanFrame, 16> got;
  ASSERT_EQ(b.receive(got), 4u);
  EXPECT_EQ(b.counters().rx_overflow, 3u);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(got[i], frames[i]);  // the oldest kept
  // Room again.
  EXPECT_EQ(a.send({&frames[6], 1}), 1u);
  ASSERT_EQ(b.receive(got), 1u);
  EXPECT_EQ(got[0], frames[6]);
  EXPECT_EQ(b.counters().rx_overflow, 3u);
}

TEST(InMemoryBus, ClassicBusRefusesFdFrames) {
  auto [a, b] = make_in_memory_bus_pair({16, /*fd=*/false});
  const std::vector<CanFrame> frames = {test::numbered_frame(1, 8, true),
                                        test::numbered_frame(2, 8, false)};
  EXPECT_EQ(a.send(frames), 1u);
  EXPECT_EQ(a.counters().tx_bad_frames, 1u);
  std::array<CanFrame, 4> got;
  ASSERT_EQ(b.receive(got), 1u);
  EXPECT_EQ(got[0], frames[1]);
}

TEST(InMemoryBus, DetachedEndAndBadCapacity) {
  InMemoryCanBus detached;
  const std::array<CanFrame, 2> frames{};
  EXPECT_EQ(detached.send(frames), 0u);
  EXPECT_EQ(detached.counters().tx_dropped, 2u);
  std::array<CanFrame, 2> got;
  EXPECT_EQ(detached.receive(got), 0u);
  EXPECT_THROW((void)make_in_memory_bus_pair({0, true}), std::invalid_argument);
}

TEST(InMemoryBus, MovedEndsStayConnected) {
  auto pair = make_in_memory_bus_pair();
  InMemoryCanBus a = std::move(pair.first);
  InMemoryCanBus b;
  b = std::move(pair.second);
  test::check_bus_contract(a, b, no_wait);
}

TEST(InMemoryBus, SendAndReceiveDoNotAllocate) {
  auto [a, b] = make_in_memory_bus_pair();
  std::vector<CanFrame> frames(32, test::numbered_frame(0x42, 64, true));
  std::array<CanFrame, 64> got;
  testing::AllocationCounter counter;
  for (int i = 0; i < 10; ++i) {
    ASSERT_EQ(a.send(frames), frames.size());
    ASSERT_EQ(b.receive(got), frames.size());
  }
  EXPECT_EQ(counter.allocations(), 0u);
}

}  // namespace
}  // namespace legd::drivers
