// SpscRing: single-threaded semantics, and a two-thread stress test for order, loss,
// duplication and the drop count.
#include "legd/daemon/spsc_ring.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <memory>
#include <thread>
#include <vector>

#include "legd/testing/alloc_counter.hpp"

namespace legd::daemon {
namespace {

TEST(SpscRing, EmptyPopFailsAndLeavesOutputUntouched) {
  SpscRing<int, 4> ring;
  int out = 42;
  EXPECT_FALSE(ring.try_pop(out));
  EXPECT_EQ(out, 42);
  EXPECT_TRUE(ring.empty());
  EXPECT_EQ(ring.capacity(), 4u);
}

TEST(SpscRing, FifoUpToCapacityThenRefusesAndCountsDrops) {
  SpscRing<int, 8> ring;
  for (int i = 0; i < 8; ++i) ASSERT_TRUE(ring.try_push(i)) << i;
  EXPECT_EQ(ring.size(), 8u);
  EXPECT_FALSE(ring.try_push(100));
  EXPECT_FALSE(ring.try_push(101));
  EXPECT_EQ(ring.dropped(), 2u);
  EXPECT_EQ(ring.size(), 8u);
  for (int i = 0; i < 8; ++i) {
    int out = -1;
    ASSERT_TRUE(ring.try_pop(out));
    EXPECT_EQ(out, i);  // the refused 100, 101 never appear
  }
  int out = -1;
  EXPECT_FALSE(ring.try_pop(out));
  // Room again after popping.
  EXPECT_TRUE(ring.try_push(7));
  EXPECT_EQ(ring.dropped(), 2u);
}

TEST(SpscRing, WrapsAroundManyTimesInOrder) {
  SpscRing<std::uint64_t, 4> ring;
  std::uint64_t next_in = 0;
  std::uint64_t next_out = 0;
  for (int round = 0; round < 10'000; ++round) {
    const int n = 1 + round % 4;  // 1..4 in, then all out
    for (int k = 0; k < n; ++k) ASSERT_TRUE(ring.try_push(next_in++));
    std::uint64_t v = 0;
    while (ring.try_pop(v)) ASSERT_EQ(v, next_out++);
  }
  EXPECT_EQ(next_in, next_out);
  EXPECT_EQ(ring.dropped(), 0u);
}

struct Item {
  std::uint64_t seq;
  std::uint64_t check;  // derived from seq: a torn or stale slot read shows as a mismatch
  std::uint64_t pad[2];
};
constexpr std::uint64_t check_of(std::uint64_t seq) { return seq * 0x9E3779B97F4A7C15ULL ^ 0xA5A5; }

// The producer retries a refused push (counting the refusals): every item must arrive,
// exactly once and in order, and dropped() must equal the refusals counted.
TEST(SpscRing, TwoThreadsLosslessWithRetryKeepOrderAndCountRefusals) {
  constexpr std::uint64_t kItems = 2'000'000;
  auto ring = std::make_unique<SpscRing<Item, 1024>>();
  std::uint64_t refusals = 0;
  std::thread producer([&] {
    for (std::uint64_t s = 0; s < kItems; ++s) {
      const Item it{s, check_of(s), {s, ~s}};
      while (!ring->try_push(it)) {
        ++refusals;
        std::this_thread::yield();
      }
    }
  });
  std::uint64_t expected = 0;
  std::uint64_t bad = 0;
  while (expected < kItems) {
    Item it{};
    if (!ring->try_pop(it)) {
      std::this_thread::yield();
      continue;
    }
    if (it.seq != expected || it.check != check_of(it.seq) || it.pad[0] != it.seq ||
        it.pad[1] != ~it.seq) {
      ++bad;
    }
    expected = it.seq + 1;
  }
  producer.join();
  EXPECT_EQ(bad, 0u);
  EXPECT_EQ(expected, kItems);
  Item extra{};
  EXPECT_FALSE(ring->try_pop(extra));  // nothing duplicated at the end
  EXPECT_EQ(ring->dropped(), refusals);
}

// The producer never retries (as the RT thread does): what arrives is strictly
// increasing (no duplicate, no reordering), intact, and arrived + dropped == pushed.
TEST(SpscRing, TwoThreadsLossyNeverDuplicateAndDropsAddUp) {
  constexpr std::uint64_t kItems = 4'000'000;
  auto ring = std::make_unique<SpscRing<Item, 256>>();
  std::atomic<bool> done{false};
  std::uint64_t producer_refused = 0;
  std::thread producer([&] {
    for (std::uint64_t s = 0; s < kItems; ++s) {
      if (!ring->try_push(Item{s, check_of(s), {s, ~s}})) ++producer_refused;
    }
    done.store(true, std::memory_order_release);
  });
  std::uint64_t received = 0;
  std::uint64_t bad = 0;
  std::int64_t last = -1;
  for (;;) {
    // Read the flag first: if the producer was done and the ring is then empty, it is
    // empty for good.
    const bool finished = done.load(std::memory_order_acquire);
    Item it{};
    if (ring->try_pop(it)) {
      if (static_cast<std::int64_t>(it.seq) <= last || it.check != check_of(it.seq) ||
          it.pad[0] != it.seq || it.pad[1] != ~it.seq) {
        ++bad;
      }
      last = static_cast<std::int64_t>(it.seq);
      ++received;
    } else if (finished) {
      break;
    }
  }
  producer.join();
  EXPECT_EQ(bad, 0u);
  EXPECT_EQ(ring->dropped(), producer_refused);
  EXPECT_EQ(received + ring->dropped(), kItems);
  EXPECT_GT(received, 0u);
}

TEST(SpscRing, PushAndPopDoNotAllocate) {
  SpscRing<Item, 64> ring;
  testing::AllocationCounter counter;
  for (std::uint64_t s = 0; s < 10'000; ++s) {
    ring.try_push(Item{s, check_of(s), {}});
    Item out{};
    if (s % 3 == 0) ring.try_pop(out);
  }
  EXPECT_EQ(counter.allocations(), 0u);
  EXPECT_GT(ring.dropped(), 0u);  // the full path ran too
}

}  // namespace
}  // namespace legd::daemon
