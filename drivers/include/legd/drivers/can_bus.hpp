#pragma once
// CanBus: what code above the transport needs of a CAN bus, whichever kind it is:
// SocketCanBus (a kernel socket: hardware or vcan) or InMemoryCanBus (unit tests and
// host benchmarks). RobotInterface and the tests' fake drives are written against it.
//
// The contract, for every implementation:
// - send() takes a batch in order, never blocks, never throws; invalid frames (validate(),
//   or FD on a classic bus) are skipped and counted in tx_bad_frames, a full queue drops
//   the rest of the batch (tx_dropped). returned + tx_bad_frames + tx_dropped increments
//   = frames.size().
// - receive() moves the frames waiting now into `out`, oldest first, never blocks.
// - counters() only ever grow. One owner thread at a time.
// Real-time safe: send, receive and counters never allocate or throw.

#include <cstddef>
#include <span>

#include "legd/drivers/bus_counters.hpp"
#include "legd/drivers/can_frame.hpp"

namespace legd::drivers {

class CanBus {
 public:
  virtual ~CanBus() = default;

  /// Sends `frames` in order; @return frames accepted for transmission.
  virtual std::size_t send(std::span<const CanFrame> frames) noexcept = 0;
  /// Moves waiting frames into the front of `out`; @return how many.
  virtual std::size_t receive(std::span<CanFrame> out) noexcept = 0;
  /// Traffic and fault counters since the bus was opened.
  [[nodiscard]] virtual const BusCounters& counters() const noexcept = 0;

 protected:
  CanBus() = default;
  CanBus(const CanBus&) = default;
  CanBus& operator=(const CanBus&) = default;
  CanBus(CanBus&&) = default;
  CanBus& operator=(CanBus&&) = default;
};

}  // namespace legd::drivers
