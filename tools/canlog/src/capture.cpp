// Frames as the kernel delivers them (legd/canlog/capture.hpp).
#include "legd/canlog/capture.hpp"

#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <system_error>

namespace legd::canlog {

namespace {

[[noreturn]] void fail(int error, const std::string& what) {
  throw std::system_error(error, std::generic_category(), what);
}

constexpr std::size_t kBatch = 64;
// One timestamp and one drop counter per message.
constexpr std::size_t kControlBytes = CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(std::uint32_t));

}  // namespace

LogRecord record_from_kernel(const canfd_frame& frame, std::size_t bytes, const timespec& stamp,
                             const std::string& log_name) {
  if (bytes != CAN_MTU && bytes != CANFD_MTU) {
    throw std::invalid_argument("canlog: a CAN frame of " + std::to_string(bytes) + " bytes");
  }
  LogRecord r;
  r.sec = stamp.tv_sec;
  r.usec = static_cast<std::int32_t>(stamp.tv_nsec / 1000);  // as SO_TIMESTAMP gives it
  r.interface = log_name;
  const canid_t id = frame.can_id;
  drivers::CanFrame& f = r.frame;
  if ((id & CAN_ERR_FLAG) != 0) {
    f.error = true;
    f.id = id & CAN_ERR_MASK;
  } else if ((id & CAN_EFF_FLAG) != 0) {
    f.extended = true;
    f.id = id & CAN_EFF_MASK;
  } else {
    f.id = id & CAN_SFF_MASK;
  }
  const std::size_t max = bytes == CANFD_MTU ? CANFD_MAX_DLEN : CAN_MAX_DLEN;
  f.len = static_cast<std::uint8_t>(std::min<std::size_t>(frame.len, max));
  if (bytes == CANFD_MTU) {
    f.fd = true;
    r.fd_flags = static_cast<std::uint8_t>(frame.flags & 0xF);
    f.brs = (frame.flags & CANFD_BRS) != 0;
  } else if ((id & CAN_RTR_FLAG) != 0 && !f.error) {
    r.remote = true;  // the length it asks for, no data
    return r;
  }
  std::copy_n(frame.data, f.len, f.data.begin());
  return r;
}

Capture::Capture(std::vector<Source> sources, int receive_buffer_bytes) : sources_(std::move(sources)) {
  for (const Source& s : sources_) {
    const int fd = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
    if (fd < 0) fail(errno, s.interface + ": socket(PF_CAN, SOCK_RAW, CAN_RAW)");
    fds_.push_back(fd);
    const int on = 1;
    const can_err_mask_t errors = CAN_ERR_MASK;
    if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on) != 0) {
      fail(errno, s.interface + ": CAN_RAW_FD_FRAMES");
    }
    if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &errors, sizeof errors) != 0) {
      fail(errno, s.interface + ": CAN_RAW_ERR_FILTER");
    }
    if (::setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) != 0) {
      fail(errno, s.interface + ": SO_TIMESTAMPNS");
    }
    if (::setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on) != 0) fail(errno, s.interface + ": SO_RXQ_OVFL");
    // Beyond net.core.rmem_max only with CAP_NET_ADMIN; otherwise as much as allowed.
    if (::setsockopt(fd, SOL_SOCKET, SO_RCVBUFFORCE, &receive_buffer_bytes, sizeof receive_buffer_bytes) != 0 &&
        ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &receive_buffer_bytes, sizeof receive_buffer_bytes) != 0) {
      fail(errno, s.interface + ": SO_RCVBUF");
    }
    const unsigned index = ::if_nametoindex(s.interface.c_str());
    if (index == 0) fail(errno, s.interface + ": no such interface");
    sockaddr_can addr{};
    addr.can_family = AF_CAN;
    addr.can_ifindex = static_cast<int>(index);
    if (::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
      fail(errno, s.interface + ": bind");
    }
  }
  dropped_.assign(sources_.size(), 0);
  last_overflow_.assign(sources_.size(), 0);
}

Capture::~Capture() {
  for (int fd : fds_) ::close(fd);
}

void Capture::drain(std::size_t i, std::vector<LogRecord>& records, std::vector<std::int64_t>& ns) {
  std::array<canfd_frame, kBatch> frames{};
  std::array<iovec, kBatch> iov{};
  std::array<std::array<char, kControlBytes>, kBatch> control{};
  std::array<mmsghdr, kBatch> msgs{};
  for (;;) {
    for (std::size_t m = 0; m < kBatch; ++m) {
      iov[m] = {&frames[m], sizeof(canfd_frame)};
      msgs[m] = {};
      msgs[m].msg_hdr.msg_iov = &iov[m];
      msgs[m].msg_hdr.msg_iovlen = 1;
      msgs[m].msg_hdr.msg_control = control[m].data();
      msgs[m].msg_hdr.msg_controllen = control[m].size();
    }
    const int n = ::recvmmsg(fds_[i], msgs.data(), kBatch, MSG_DONTWAIT, nullptr);
    if (n < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) break;
      fail(errno, sources_[i].interface + ": recvmmsg");
    }
    for (int m = 0; m < n; ++m) {
      timespec stamp{};
      bool stamped = false;
      msghdr& h = msgs[static_cast<std::size_t>(m)].msg_hdr;
      for (cmsghdr* c = CMSG_FIRSTHDR(&h); c != nullptr; c = CMSG_NXTHDR(&h, c)) {
        if (c->cmsg_level != SOL_SOCKET) continue;
        if (c->cmsg_type == SCM_TIMESTAMPNS) {
          std::memcpy(&stamp, CMSG_DATA(c), sizeof stamp);
          stamped = true;
        } else if (c->cmsg_type == SO_RXQ_OVFL) {
          std::uint32_t total = 0;
          std::memcpy(&total, CMSG_DATA(c), sizeof total);
          dropped_[i] += static_cast<std::uint32_t>(total - last_overflow_[i]);
          last_overflow_[i] = total;
        }
      }
      if (!stamped) {
        ++unstamped_;
        clock_gettime(CLOCK_REALTIME, &stamp);
      }
      const auto k = static_cast<std::size_t>(m);
      records.push_back(record_from_kernel(frames[k], msgs[k].msg_len, stamp, sources_[i].log_name));
      ns.push_back(static_cast<std::int64_t>(stamp.tv_sec) * 1'000'000'000 + stamp.tv_nsec);
    }
    if (static_cast<std::size_t>(n) < kBatch) break;
  }
}

std::size_t Capture::read(int timeout_ms, std::vector<LogRecord>& out) {
  std::vector<pollfd> fds;
  for (int fd : fds_) fds.push_back({fd, POLLIN, 0});
  const int ready = ::poll(fds.data(), fds.size(), timeout_ms);
  if (ready <= 0) return 0;
  // Every socket, then one order by the kernel's time: frames of several interfaces
  // interleave as they happened (candump writes them socket by socket).
  std::vector<LogRecord> records;
  std::vector<std::int64_t> ns;
  for (std::size_t i = 0; i < fds_.size(); ++i) drain(i, records, ns);
  std::vector<std::size_t> order(records.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return ns[a] < ns[b]; });
  for (std::size_t k : order) out.push_back(std::move(records[k]));
  return order.size();
}

}  // namespace legd::canlog
