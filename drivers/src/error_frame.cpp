#include "legd/drivers/error_frame.hpp"

#include <linux/can/error.h>

namespace legd::drivers {

std::uint32_t classify_error_frame(const CanFrame& frame) {
  if (!frame.error) return kErrNone;
  std::uint32_t flags = kErrNone;
  const std::uint32_t cls = frame.id;
  if ((cls & CAN_ERR_BUSOFF) != 0) flags |= kErrBusOff;
  if ((cls & CAN_ERR_TX_TIMEOUT) != 0) flags |= kErrTxTimeout;
  if ((cls & CAN_ERR_ACK) != 0) flags |= kErrNoAck;
  if ((cls & CAN_ERR_PROT) != 0) flags |= kErrProtocol;
  if ((cls & CAN_ERR_RESTARTED) != 0) flags |= kErrRestarted;
  if ((cls & CAN_ERR_CRTL) != 0 && frame.len >= 2) {
    // data[1]: controller status (error.h): passive, warning, overflow bits.
    const std::uint8_t status = frame.data[1];
    if ((status & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0) flags |= kErrPassive;
    if ((status & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) != 0) flags |= kErrWarning;
    if ((status & (CAN_ERR_CRTL_RX_OVERFLOW | CAN_ERR_CRTL_TX_OVERFLOW)) != 0) {
      flags |= kErrRxOverflow;
    }
    if ((status & CAN_ERR_CRTL_ACTIVE) != 0) flags |= kErrActive;
  }
  constexpr std::uint32_t kOthers = CAN_ERR_LOSTARB | CAN_ERR_TRX | CAN_ERR_BUSERROR;
  if ((cls & kOthers) != 0) flags |= kErrOther;
  return flags;
}

}  // namespace legd::drivers
