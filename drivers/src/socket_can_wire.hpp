#pragma once
// Private to legd::drivers: the kernel's frame layout and the batch buffers of a
// SocketCanBus. All functions here are real-time safe (no allocation, no system call).

#include <linux/can.h>
#include <sys/socket.h>
#include <sys/uio.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "legd/drivers/can_frame.hpp"
#include "legd/drivers/socket_can_bus.hpp"

namespace legd::drivers {

/// Room for the SO_RXQ_OVFL control message (a uint32 drop count) of one received frame.
struct ReceiveControl {
  alignas(cmsghdr) unsigned char bytes[CMSG_SPACE(sizeof(std::uint32_t))];
};

/// The arrays sendmmsg/recvmmsg work on, one slot per frame of a batch. Made once at
/// open; the message headers point into the other arrays, and since they all live on
/// the heap behind SocketCanBus::buffers_, moving a bus keeps those pointers valid.
/// A struct canfd_frame is the wire slot for both kinds: struct can_frame is its first
/// 16 bytes (CAN_MTU), same layout.
struct SocketCanBus::Buffers {
  explicit Buffers(std::size_t batch)
      : tx_wire(batch), rx_wire(batch), tx_iov(batch), rx_iov(batch), tx_msgs(batch),
        rx_msgs(batch), rx_control(batch) {
    for (std::size_t i = 0; i < batch; ++i) {
      tx_iov[i].iov_base = &tx_wire[i];
      tx_iov[i].iov_len = CAN_MTU;
      tx_msgs[i].msg_hdr.msg_iov = &tx_iov[i];
      tx_msgs[i].msg_hdr.msg_iovlen = 1;

      rx_iov[i].iov_base = &rx_wire[i];
      rx_iov[i].iov_len = sizeof(canfd_frame);
      rx_msgs[i].msg_hdr.msg_iov = &rx_iov[i];
      rx_msgs[i].msg_hdr.msg_iovlen = 1;
      rx_msgs[i].msg_hdr.msg_control = rx_control[i].bytes;
      rx_msgs[i].msg_hdr.msg_controllen = sizeof(rx_control[i].bytes);
    }
  }

  std::vector<canfd_frame> tx_wire;
  std::vector<canfd_frame> rx_wire;
  std::vector<iovec> tx_iov;
  std::vector<iovec> rx_iov;
  std::vector<mmsghdr> tx_msgs;
  std::vector<mmsghdr> rx_msgs;
  std::vector<ReceiveControl> rx_control;
};

/// Writes a valid frame (validate() passed) into a wire slot; returns the bytes to send:
/// CAN_MTU (16) for classic, CANFD_MTU (72) for FD. Bytes after len are zeroed so that no
/// stale payload reaches other sockets on the interface.
inline std::size_t to_wire(const CanFrame& frame, canfd_frame& wire) {
  wire.can_id = frame.id | (frame.extended ? CAN_EFF_FLAG : 0U);
  wire.len = frame.len;
  wire.flags = 0;
  if (frame.fd) {
    wire.flags = frame.brs ? CANFD_BRS : 0;
#ifdef CANFD_FDF
    wire.flags |= CANFD_FDF;  // kernels >= 6.2 mark FD frames; older ones ignore the bit
#endif
  }
  wire.__res0 = 0;
  wire.__res1 = 0;  // len8_dlc of a classic frame: no DLC 9..15 encoding
  std::memcpy(wire.data, frame.data.data(), frame.len);
  std::memset(wire.data + frame.len, 0, sizeof(wire.data) - frame.len);
  return frame.fd ? CANFD_MTU : CAN_MTU;
}

/// Reads a received wire slot of `bytes` bytes into `frame`. Returns false (frame
/// unspecified) for what this transport does not represent: a size other than CAN_MTU or
/// CANFD_MTU, a length beyond the format's maximum, a remote request (RTR).
inline bool from_wire(const canfd_frame& wire, std::size_t bytes, CanFrame& frame) {
  if (bytes == CANFD_MTU) {
    if (wire.len > kCanFdMaxLength) return false;
    frame.fd = true;
    frame.brs = (wire.flags & CANFD_BRS) != 0;
  } else if (bytes == CAN_MTU) {
    if (wire.len > kCanMaxLength) return false;
    frame.fd = false;
    frame.brs = false;
  } else {
    return false;
  }
  if ((wire.can_id & CAN_RTR_FLAG) != 0) return false;
  frame.error = (wire.can_id & CAN_ERR_FLAG) != 0;
  frame.extended = !frame.error && (wire.can_id & CAN_EFF_FLAG) != 0;
  frame.id = wire.can_id & (frame.error      ? CAN_ERR_MASK
                            : frame.extended ? CAN_EFF_MASK
                                             : CAN_SFF_MASK);
  frame.len = wire.len;
  std::memcpy(frame.data.data(), wire.data, wire.len);
  std::fill(frame.data.begin() + wire.len, frame.data.end(), std::uint8_t{0});
  return true;
}

}  // namespace legd::drivers
