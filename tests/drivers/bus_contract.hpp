#pragma once
// The CanBus contract (legd/drivers/can_bus.hpp) as one check, run over every
// implementation: InMemoryCanBus on any host, SocketCanBus on vcan. Two ends `a` and
// `b` of one bus; `wait(bus)` blocks until `bus` may have frames (or a timeout) and
// returns false if none can come.

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "legd/drivers/can_bus.hpp"

namespace legd::drivers::test {

using WaitFn = std::function<bool(CanBus&)>;

/// Receives until `count` frames have come or `wait` gives up.
inline std::vector<CanFrame> receive_count(CanBus& bus, std::size_t count, const WaitFn& wait) {
  std::vector<CanFrame> got;
  std::array<CanFrame, 8> batch;  // smaller than the batches sent: several calls
  while (got.size() < count) {
    const std::size_t n = bus.receive(batch);
    got.insert(got.end(), batch.begin(), batch.begin() + static_cast<std::ptrdiff_t>(n));
    if (n == 0 && !wait(bus)) break;
  }
  return got;
}

inline CanFrame numbered_frame(std::uint32_t id, std::size_t len, bool fd) {
  std::array<std::uint8_t, kCanFdMaxLength> bytes{};
  for (std::size_t i = 0; i < len; ++i) bytes[i] = static_cast<std::uint8_t>(id * 3 + i);
  return fd ? make_fd_frame(id, {bytes.data(), len}) : make_classic_frame(id, {bytes.data(), len});
}

inline void check_bus_contract(CanBus& a, CanBus& b, const WaitFn& wait) {
  const BusCounters a0 = a.counters();
  const BusCounters b0 = b.counters();

  // a -> b: a batch in order, FD lengths and a classic frame; one invalid FD length (9)
  // in the middle is skipped and counted, the rest goes.
  std::vector<CanFrame> batch;
  for (std::uint32_t i = 0; i < 20; ++i) {
    batch.push_back(numbered_frame(0x100 + i, std::array<std::size_t, 5>{0, 8, 16, 24, 64}[i % 5], true));
  }
  batch.push_back(numbered_frame(0x7FF, 8, false));
  std::vector<CanFrame> expected = batch;
  CanFrame bad = numbered_frame(0x123, 9, true);
  batch.insert(batch.begin() + 10, bad);
  EXPECT_EQ(a.send(batch), batch.size() - 1);
  EXPECT_EQ(a.counters().tx_bad_frames - a0.tx_bad_frames, 1u);
  EXPECT_EQ(a.counters().tx_frames - a0.tx_frames, expected.size());
  EXPECT_EQ(a.counters().tx_dropped - a0.tx_dropped, 0u);
  EXPECT_EQ(receive_count(b, expected.size(), wait), expected);
  EXPECT_EQ(b.counters().rx_frames - b0.rx_frames, expected.size());

  // b -> a works the same way; an end does not receive its own frames.
  const std::vector<CanFrame> reply = {numbered_frame(0x181, 24, true), numbered_frame(0x001, 1, true)};
  EXPECT_EQ(b.send(reply), reply.size());
  EXPECT_EQ(receive_count(a, reply.size(), wait), reply);

  // Nothing more is waiting at either end.
  std::array<CanFrame, 4> rest;
  EXPECT_EQ(a.receive(rest), 0u);
  EXPECT_EQ(b.receive(rest), 0u);
  EXPECT_EQ(a.counters().rx_frames - a0.rx_frames, reply.size());
  EXPECT_EQ(a.counters().rx_bad_frames, a0.rx_bad_frames);
}

}  // namespace legd::drivers::test
