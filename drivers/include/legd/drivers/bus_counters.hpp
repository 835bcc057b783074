#pragma once
// Fault and traffic counters of one CAN bus, kept by the transport on every send and
// receive and copied into telemetry once per tick.
//
// Plain data, real-time safe: the counters only ever grow (from 0 at open) and are
// updated by the thread that calls send()/receive(); copy the struct to hand it to
// another thread.

#include <cerrno>
#include <cstdint>

namespace legd::drivers {

/// A CAN controller's fault confinement state, as its error frames report it
/// (ISO 11898-1: error-active, then warning at 96 errors, passive at 128, bus-off at 256).
enum class ControllerState : std::uint8_t {
  kErrorActive = 0,  ///< normal (also: never reported, or back after a restart)
  kErrorWarning = 1,
  kErrorPassive = 2,
  kBusOff = 3,
};

struct BusCounters {
  // --- transmit ---------------------------------------------------------------------
  /// Frames the kernel accepted for transmission.
  std::uint64_t tx_frames = 0;
  /// send() calls cut short because the socket's send buffer was full (EAGAIN).
  std::uint64_t tx_would_block = 0;
  /// send() calls cut short because the interface's queue was full (ENOBUFS); on real
  /// hardware the usual sign of a bus that is off, unterminated or overloaded.
  std::uint64_t tx_no_buffer = 0;
  /// Frames given to send() and not sent because of the two faults above or tx_errors.
  /// They are dropped, not queued: the next tick sends fresh commands.
  std::uint64_t tx_dropped = 0;
  /// Frames refused before sending because validate() failed (or FD on a classic bus).
  std::uint64_t tx_bad_frames = 0;
  /// send() calls cut short by any other error (ENETDOWN: interface down, ...).
  std::uint64_t tx_errors = 0;
  /// errno of the latest tx_errors, 0 if none.
  int tx_last_errno = 0;

  // --- receive ----------------------------------------------------------------------
  /// Frames handed to the caller, error frames included.
  std::uint64_t rx_frames = 0;
  /// Frames the kernel dropped because this socket's receive queue was full
  /// (SO_RXQ_OVFL). Learnt from the next frame that does get queued, so a loss shows up
  /// one received frame late.
  std::uint64_t rx_overflow = 0;
  /// Error frames received (only counted when error frames were opted in), and of
  /// those, the ones reporting each bus fault (classify_error_frame, error_frame.hpp).
  std::uint64_t rx_error_frames = 0;
  std::uint64_t bus_off = 0;             ///< the controller went bus-off
  std::uint64_t error_passive = 0;       ///< an error counter reached error-passive
  std::uint64_t error_warning = 0;       ///< an error counter reached the warning level
  std::uint64_t controller_overflow = 0; ///< the controller's own buffers overflowed
  /// Frames received and discarded: wrong size, truncated, remote requests (RTR).
  std::uint64_t rx_bad_frames = 0;
  /// The controller's state by the latest error frame that reported one (only with
  /// error frames opted in; a bus without them stays kErrorActive).
  ControllerState controller_state = ControllerState::kErrorActive;
  /// receive() calls cut short by an error other than "nothing to read".
  std::uint64_t rx_errors = 0;
  /// errno of the latest rx_errors, 0 if none.
  int rx_last_errno = 0;
};

/// Counts a send() call cut short by `error` (errno) in the counter it belongs to:
/// EAGAIN/EWOULDBLOCK, ENOBUFS, or any other (remembered in tx_last_errno).
inline void count_send_failure(BusCounters& c, int error) noexcept {
  if (error == EAGAIN || error == EWOULDBLOCK) {
    ++c.tx_would_block;
  } else if (error == ENOBUFS) {
    ++c.tx_no_buffer;
  } else {
    ++c.tx_errors;
    c.tx_last_errno = error;
  }
}

}  // namespace legd::drivers
