// SocketCanBus per-tick I/O: one sendmmsg / recvmmsg per batch, non-blocking.
// Real-time safe: no allocation, no exception, no lock; faults go to counters_.
#include <sys/socket.h>

#include <cerrno>
#include <cstring>

#include "legd/common/check.hpp"
#include "legd/drivers/error_frame.hpp"
#include "legd/drivers/socket_can_bus.hpp"
#include "socket_can_wire.hpp"

namespace legd::drivers {

std::size_t SocketCanBus::send(std::span<const CanFrame> frames) noexcept {
  LEGD_DASSERT(is_open());
  if (!is_open()) {
    counters_.tx_errors += frames.empty() ? 0 : 1;
    counters_.tx_dropped += frames.size();
    counters_.tx_last_errno = EBADF;
    return 0;
  }
  Buffers& buffers = *buffers_;
  std::size_t sent = 0;
  std::size_t next = 0;  // first frame of `frames` not yet packed
  while (next < frames.size()) {
    // Pack up to max_batch valid frames; invalid ones are counted and skipped.
    unsigned batch = 0;
    while (next < frames.size() && batch < max_batch_) {
      const CanFrame& frame = frames[next++];
      const FrameError error =
          frame.fd && !fd_enabled_ ? FrameError::kFdNotEnabled : validate(frame);
      if (error != FrameError::kNone) {
        ++counters_.tx_bad_frames;
        continue;
      }
      buffers.tx_iov[batch].iov_len = to_wire(frame, buffers.tx_wire[batch]);
      ++batch;
    }

    // sendmmsg may stop early; go on from the first frame not sent until it fails.
    unsigned done = 0;
    while (done < batch) {
      const int result = ::sendmmsg(fd_, &buffers.tx_msgs[done], batch - done, MSG_DONTWAIT);
      if (result > 0) {
        done += static_cast<unsigned>(result);
        continue;
      }
      const int error = result < 0 ? errno : EIO;
      if (error == EINTR) continue;
      count_send_failure(counters_, error);
      // Drop what is left of this batch and of the span: stale next tick anyway.
      counters_.tx_dropped += (batch - done) + (frames.size() - next);
      counters_.tx_frames += done;
      return sent + done;
    }
    counters_.tx_frames += done;
    sent += done;
  }
  return sent;
}

std::size_t SocketCanBus::receive(std::span<CanFrame> out) noexcept {
  LEGD_DASSERT(is_open());
  if (!is_open()) return 0;
  Buffers& buffers = *buffers_;
  std::size_t written = 0;
  while (written < out.size()) {
    const unsigned want =
        static_cast<unsigned>(std::min<std::size_t>(out.size() - written, max_batch_));
    // The kernel overwrites these per message; give every slot its full room back.
    for (unsigned i = 0; i < want; ++i) {
      msghdr& header = buffers.rx_msgs[i].msg_hdr;
      header.msg_controllen = sizeof(buffers.rx_control[i].bytes);
      header.msg_flags = 0;
    }
    const int result = ::recvmmsg(fd_, buffers.rx_msgs.data(), want, MSG_DONTWAIT, nullptr);
    if (result < 0) {
      const int error = errno;
      if (error == EINTR) continue;
      if (error != EAGAIN && error != EWOULDBLOCK) {
        ++counters_.rx_errors;
        counters_.rx_last_errno = error;
      }
      break;
    }

    for (int i = 0; i < result; ++i) {
      const mmsghdr& message = buffers.rx_msgs[static_cast<unsigned>(i)];
      // SO_RXQ_OVFL: the socket's running total of drops when this frame was queued
      // (absent while it is still 0).
      for (const cmsghdr* control = CMSG_FIRSTHDR(&message.msg_hdr); control != nullptr;
           control = CMSG_NXTHDR(const_cast<msghdr*>(&message.msg_hdr),
                                 const_cast<cmsghdr*>(control))) {
        if (control->cmsg_level == SOL_SOCKET && control->cmsg_type == SO_RXQ_OVFL) {
          std::uint32_t drops = 0;
          std::memcpy(&drops, CMSG_DATA(control), sizeof(drops));
          counters_.rx_overflow += static_cast<std::uint32_t>(drops - last_drop_count_);
          last_drop_count_ = drops;
        }
      }
      CanFrame& frame = out[written];
      if ((message.msg_hdr.msg_flags & MSG_TRUNC) != 0 ||
          !from_wire(buffers.rx_wire[static_cast<unsigned>(i)], message.msg_len, frame)) {
        ++counters_.rx_bad_frames;
        continue;
      }
      if (frame.error) count_error_frame(frame, counters_);
      ++counters_.rx_frames;
      ++written;
    }
    if (static_cast<unsigned>(result) < want) break;  // the queue is empty
  }
  return written;
}

}  // namespace legd::drivers
