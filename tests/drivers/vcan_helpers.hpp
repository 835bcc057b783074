#pragma once
// Helpers for the tests that run on vcan interfaces (under tools/vcan-run).

#include <poll.h>

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "legd/drivers/can_frame.hpp"
#include "legd/drivers/socket_can_bus.hpp"

namespace legd::drivers::test {

/// Frames arrive through the kernel's loopback, not necessarily before send() returns:
/// wait (poll) at most this long for each expected frame. Generous for user-mode Linux;
/// a test only waits this long when it is about to fail.
inline constexpr std::chrono::milliseconds kArrivalTimeout{5000};

/// Receives until `count` frames have arrived or kArrivalTimeout passes without one.
inline std::vector<CanFrame> receive_frames(SocketCanBus& bus, std::size_t count) {
  std::vector<CanFrame> got;
  std::array<CanFrame, 16> batch;
  while (got.size() < count) {
    const std::size_t n = bus.receive(batch);
    got.insert(got.end(), batch.begin(), batch.begin() + static_cast<std::ptrdiff_t>(n));
    if (n == 0) {
      pollfd waiting{bus.native_handle(), POLLIN, 0};
      if (::poll(&waiting, 1, static_cast<int>(kArrivalTimeout.count())) <= 0) break;
    }
  }
  return got;
}

/// A payload of `n` bytes: seed, seed + 1, ...
inline std::vector<std::uint8_t> pattern(std::size_t n, std::uint8_t seed) {
  std::vector<std::uint8_t> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<std::uint8_t>(seed + i * 7);
  return out;
}

inline SocketCanOptions fd_options() {
  SocketCanOptions options;
  options.fd = true;
  return options;
}

}  // namespace legd::drivers::test
