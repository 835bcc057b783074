#pragma once
// Classification of SocketCAN error frames (<linux/can/error.h>) into the bus faults the
// daemon acts on: bus-off, error-passive, error-warning, controller overflow.
//
// Pure and real-time safe: no I/O, no allocation.

#include <cstdint>

#include "legd/drivers/bus_counters.hpp"
#include "legd/drivers/can_frame.hpp"

namespace legd::drivers {

/// What an error frame reports; several at once are possible (bit flags).
enum ErrorFrameFlags : std::uint32_t {
  kErrNone = 0,
  kErrBusOff = 1u << 0,        ///< the controller went bus-off (CAN_ERR_BUSOFF)
  kErrPassive = 1u << 1,       ///< TX or RX error counter reached error-passive
  kErrWarning = 1u << 2,       ///< TX or RX error counter reached the warning level
  kErrRxOverflow = 1u << 3,    ///< the controller's RX buffer overflowed
  kErrTxTimeout = 1u << 4,     ///< a transmission timed out (CAN_ERR_TX_TIMEOUT)
  kErrNoAck = 1u << 5,         ///< no node acknowledged (CAN_ERR_ACK): nobody listening
  kErrProtocol = 1u << 6,      ///< protocol violation (bit, form, stuff error)
  kErrRestarted = 1u << 7,     ///< the controller restarted after bus-off
  kErrOther = 1u << 8,         ///< any other error class (bus error, transceiver, lost arb.)
  kErrActive = 1u << 9,        ///< the controller is back to error-active (CAN_ERR_CRTL_ACTIVE)
};

/// The faults an error frame reports; kErrNone for a frame that is not an error frame.
std::uint32_t classify_error_frame(const CanFrame& frame);

/// Counts a received error frame and the bus faults it reports into `counters`, and
/// follows the controller's state: bus-off; else passive or warning as reported; back to
/// error-active on CAN_ERR_CRTL_ACTIVE or a restart.
inline void count_error_frame(const CanFrame& frame, BusCounters& counters) {
  const std::uint32_t flags = classify_error_frame(frame);
  ++counters.rx_error_frames;
  if ((flags & kErrBusOff) != 0) ++counters.bus_off;
  if ((flags & kErrPassive) != 0) ++counters.error_passive;
  if ((flags & kErrWarning) != 0) ++counters.error_warning;
  if ((flags & kErrRxOverflow) != 0) ++counters.controller_overflow;
  if ((flags & kErrBusOff) != 0) {
    counters.controller_state = ControllerState::kBusOff;
  } else if ((flags & (kErrRestarted | kErrActive)) != 0) {
    counters.controller_state = ControllerState::kErrorActive;
  } else if ((flags & kErrPassive) != 0) {
    counters.controller_state = ControllerState::kErrorPassive;
  } else if ((flags & kErrWarning) != 0) {
    counters.controller_state = ControllerState::kErrorWarning;
  }
}

}  // namespace legd::drivers
