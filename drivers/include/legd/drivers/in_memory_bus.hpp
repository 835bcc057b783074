#pragma once
// An in-memory CAN bus with two ends, for unit tests and host benchmarks only: what one
// end sends, the other receives, in order, like two sockets on one vcan interface (an
// end does not receive its own frames). The same CanBus contract as SocketCanBus:
// validate() and the FD rule on send, counters, never blocking.
//
// Each direction is a ring of fixed capacity, allocated by make_in_memory_bus_pair(). A
// frame sent to a full ring is lost and counted as rx_overflow at the receiving end (the
// kernel drops on the receive queue the same way); the sender still counts it as sent.
//
// Not thread-safe: both ends must be used from one thread (tests run the host and the
// fake drives in turn). Use vcan for tests with threads.

#include <cstddef>
#include <memory>
#include <vector>
#include <utility>

#include "legd/drivers/can_bus.hpp"

namespace legd::drivers {

struct InMemoryBusOptions {
  /// Frames each direction holds before dropping; >= 1.
  std::size_t capacity = 256;
  /// Carry CAN FD frames (both ends). false: FD frames are refused like on a classic socket.
  bool fd = true;
};

class InMemoryCanBus final : public CanBus {
 public:
  /// A detached end: send drops everything (tx_errors), receive returns 0.
  InMemoryCanBus() noexcept;
  ~InMemoryCanBus() override;
  InMemoryCanBus(InMemoryCanBus&&) noexcept;
  InMemoryCanBus& operator=(InMemoryCanBus&&) noexcept;
  InMemoryCanBus(const InMemoryCanBus&) = delete;
  InMemoryCanBus& operator=(const InMemoryCanBus&) = delete;

  /// Real-time safe.
  std::size_t send(std::span<const CanFrame> frames) noexcept override;
  /// Real-time safe.
  std::size_t receive(std::span<CanFrame> out) noexcept override;
  /// Real-time safe.
  [[nodiscard]] const BusCounters& counters() const noexcept override { return counters_; }
  /// Frames waiting to be received at this end.
  [[nodiscard]] std::size_t pending() const noexcept;

  /// Tests: an error frame (frame.error set: class bits in id, details in data) that the
  /// next receive() at this end returns first and counts (count_error_frame), as a
  /// SocketCanBus with error frames opted in would. Real-time safe.
  void inject_error_frame(const CanFrame& frame) noexcept;
  /// Tests: from now on every send() fails as the kernel fails it, e.g. ENOBUFS (the
  /// interface's queue is full) or EAGAIN, counted as SocketCanBus counts it; 0 heals.
  void set_send_error(int error) noexcept { send_error_ = error; }

 private:
  struct Shared;
  friend std::pair<InMemoryCanBus, InMemoryCanBus> make_in_memory_bus_pair(
      const InMemoryBusOptions& options);
  InMemoryCanBus(std::shared_ptr<Shared> shared, int side) noexcept;

  std::shared_ptr<Shared> shared_;
  int side_ = 0;  // 0 or 1: receives from ring side_, sends into ring 1 - side_
  BusCounters counters_;
  int send_error_ = 0;
  CanFrame injected_{};
  bool has_injected_ = false;
};

/// Two connected ends. Not real-time safe (allocates the rings).
/// @throws std::invalid_argument capacity 0.
std::pair<InMemoryCanBus, InMemoryCanBus> make_in_memory_bus_pair(
    const InMemoryBusOptions& options = {});

/// `count` connected pairs and the pointer lists the two sides take: the host's
/// (RobotInterface) and the devices' (a simulated robot). Not copyable; moving keeps the
/// pointers valid (the vectors' elements stay where they are). Not real-time safe.
struct InMemoryBusSet {
  explicit InMemoryBusSet(std::size_t count, const InMemoryBusOptions& options = {});
  InMemoryBusSet(const InMemoryBusSet&) = delete;
  InMemoryBusSet& operator=(const InMemoryBusSet&) = delete;
  InMemoryBusSet(InMemoryBusSet&&) = default;
  InMemoryBusSet& operator=(InMemoryBusSet&&) = default;

  std::vector<InMemoryCanBus> host, devices;
  std::vector<CanBus*> host_ptrs, device_ptrs;
};

}  // namespace legd::drivers
