// SocketCanBus configuration: socket, interface checks, socket options, buffers.
// Everything here is configure-time code: it allocates and throws.
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <net/if_arp.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "legd/drivers/socket_can_bus.hpp"
#include "socket_can_wire.hpp"

namespace legd::drivers {
namespace {

// sendmmsg/recvmmsg take at most UIO_MAXIOV (1024) messages per call.
constexpr std::size_t kMaxBatchLimit = 1024;

[[noreturn]] void throw_errno(int error, const std::string& what) {
  throw std::system_error(error, std::generic_category(), what);
}

std::string hex(std::uint32_t value) {
  char text[16];
  std::snprintf(text, sizeof(text), "0x%X", value);
  return text;
}

// Bad options are the caller's mistake: reported before any system call.
void check_options(const std::string& name, const SocketCanOptions& options) {
  if (name.empty()) throw std::invalid_argument("CAN interface name is empty");
  if (name.size() >= IFNAMSIZ) {
    throw std::invalid_argument(name + ": CAN interface name longer than " +
                                std::to_string(IFNAMSIZ - 1) + " characters");
  }
  if (options.max_batch == 0 || options.max_batch > kMaxBatchLimit) {
    throw std::invalid_argument(name + ": max_batch must be 1.." +
                                std::to_string(kMaxBatchLimit) + ", got " +
                                std::to_string(options.max_batch));
  }
  if (options.filters.size() > CAN_RAW_FILTER_MAX) {
    throw std::invalid_argument(name + ": " + std::to_string(options.filters.size()) +
                                " receive filters, the kernel takes at most " +
                                std::to_string(CAN_RAW_FILTER_MAX));
  }
  for (std::size_t i = 0; i < options.filters.size(); ++i) {
    const CanFilter& filter = options.filters[i];
    const std::uint32_t max = filter.extended ? kCanMaxExtendedId : kCanMaxStandardId;
    if (filter.id > max || filter.mask > max) {
      throw std::invalid_argument(name + ": receive filter " + std::to_string(i) + " (id " +
                                  hex(filter.id) + ", mask " + hex(filter.mask) +
                                  ") exceeds the " + (filter.extended ? "29" : "11") +
                                  "-bit identifier range");
    }
  }
  if (options.receive_buffer_bytes < 0) {
    throw std::invalid_argument(name + ": receive_buffer_bytes must be >= 0");
  }
}

// Closes the descriptor unless released: open() throws from many places.
class UniqueFd {
 public:
  explicit UniqueFd(int fd) : fd_(fd) {}
  ~UniqueFd() {
    if (fd_ >= 0) ::close(fd_);
  }
  UniqueFd(const UniqueFd&) = delete;
  UniqueFd& operator=(const UniqueFd&) = delete;
  [[nodiscard]] int get() const { return fd_; }
  int release() { return std::exchange(fd_, -1); }

 private:
  int fd_;
};

void set_option(int fd, int level, int option, const void* value, socklen_t size,
                const std::string& what) {
  if (::setsockopt(fd, level, option, value, size) != 0) throw_errno(errno, what);
}

void set_flag(int fd, int level, int option, bool on, const std::string& what) {
  const int value = on ? 1 : 0;
  set_option(fd, level, option, &value, sizeof(value), what);
}

}  // namespace

SocketCanBus::SocketCanBus() noexcept = default;

SocketCanBus::SocketCanBus(std::string_view interface, const SocketCanOptions& options) {
  open(interface, options);
}

SocketCanBus::~SocketCanBus() { close(); }

SocketCanBus::SocketCanBus(SocketCanBus&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)),
      fd_enabled_(other.fd_enabled_),
      max_batch_(other.max_batch_),
      last_drop_count_(other.last_drop_count_),
      interface_(std::move(other.interface_)),
      counters_(other.counters_),
      buffers_(std::move(other.buffers_)) {}

SocketCanBus& SocketCanBus::operator=(SocketCanBus&& other) noexcept {
  if (this != &other) {
    close();
    fd_ = std::exchange(other.fd_, -1);
    fd_enabled_ = other.fd_enabled_;
    max_batch_ = other.max_batch_;
    last_drop_count_ = other.last_drop_count_;
    interface_ = std::move(other.interface_);
    counters_ = other.counters_;
    buffers_ = std::move(other.buffers_);
  }
  return *this;
}

void SocketCanBus::close() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  buffers_.reset();
}

void SocketCanBus::open(std::string_view interface, const SocketCanOptions& options) {
  close();
  std::string name(interface);
  check_options(name, options);

  UniqueFd socket(::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW));
  if (socket.get() < 0) {
    const int error = errno;
    if (error == EAFNOSUPPORT) {
      throw_errno(error, name +
                             ": this kernel has no CAN support (socket(PF_CAN) failed); "
                             "run CAN programs and tests through tools/vcan-run, which "
                             "falls back to user-mode Linux (docs/testing.md)");
    }
    throw_errno(error, name + ": socket(PF_CAN, SOCK_RAW, CAN_RAW)");
  }

  // The interface: exists, is CAN, is up, and has the FD MTU if FD is wanted.
  ifreq request{};
  std::memcpy(request.ifr_name, name.c_str(), name.size() + 1);
  if (::ioctl(socket.get(), SIOCGIFINDEX, &request) != 0) {
    const int error = errno;
    throw_errno(error, name + (error == ENODEV ? ": no such interface" : ": SIOCGIFINDEX"));
  }
  const int index = request.ifr_ifindex;
  if (::ioctl(socket.get(), SIOCGIFHWADDR, &request) != 0) {
    throw_errno(errno, name + ": SIOCGIFHWADDR");
  }
  if (request.ifr_hwaddr.sa_family != ARPHRD_CAN) {
    throw std::invalid_argument(name + ": not a CAN interface");
  }
  if (::ioctl(socket.get(), SIOCGIFFLAGS, &request) != 0) {
    throw_errno(errno, name + ": SIOCGIFFLAGS");
  }
  if ((request.ifr_flags & IFF_UP) == 0) {
    throw std::invalid_argument(name + ": interface is down (ip link set " + name + " up)");
  }
  if (options.fd) {
    if (::ioctl(socket.get(), SIOCGIFMTU, &request) != 0) {
      throw_errno(errno, name + ": SIOCGIFMTU");
    }
    if (request.ifr_mtu != static_cast<int>(CANFD_MTU)) {
      throw std::invalid_argument(name + ": CAN FD requested but the interface MTU is " +
                                  std::to_string(request.ifr_mtu) + ", not " +
                                  std::to_string(CANFD_MTU) +
                                  " (classic CAN only; for vcan: ip link set " + name +
                                  " mtu 72)");
    }
  }

  // Socket options, before bind so that no frame arrives unfiltered.
  const int fd = socket.get();
  set_flag(fd, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, options.receive_own_messages,
           name + ": CAN_RAW_RECV_OWN_MSGS");
  if (options.fd) set_flag(fd, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, true, name + ": CAN_RAW_FD_FRAMES");
  if (!options.filters.empty()) {
    std::vector<can_filter> filters;
    filters.reserve(options.filters.size());
    for (const CanFilter& filter : options.filters) {
      // The format and RTR bits take part in the match: a standard filter never passes
      // an extended frame with the same low bits, and remote requests never pass.
      const canid_t format = filter.extended ? CAN_EFF_FLAG : 0U;
      filters.push_back({filter.id | format, filter.mask | CAN_EFF_FLAG | CAN_RTR_FLAG});
    }
    set_option(fd, SOL_CAN_RAW, CAN_RAW_FILTER, filters.data(),
               static_cast<socklen_t>(filters.size() * sizeof(can_filter)),
               name + ": CAN_RAW_FILTER");
  }
  if (options.error_frames) {
    const can_err_mask_t mask = CAN_ERR_MASK;
    set_option(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &mask, sizeof(mask),
               name + ": CAN_RAW_ERR_FILTER");
  }
  set_flag(fd, SOL_SOCKET, SO_RXQ_OVFL, true, name + ": SO_RXQ_OVFL");
  if (options.receive_buffer_bytes > 0) {
    set_option(fd, SOL_SOCKET, SO_RCVBUF, &options.receive_buffer_bytes,
               sizeof(options.receive_buffer_bytes), name + ": SO_RCVBUF");
  }

  sockaddr_can address{};
  address.can_family = AF_CAN;
  address.can_ifindex = index;
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0) {
    throw_errno(errno, name + ": bind");
  }

  // The last allocation; from here on nothing throws, so the bus is all open or closed.
  buffers_ = std::make_unique<Buffers>(options.max_batch);
  fd_ = socket.release();
  fd_enabled_ = options.fd;
  max_batch_ = options.max_batch;
  last_drop_count_ = 0;
  interface_ = std::move(name);
  counters_ = BusCounters{};
}

}  // namespace legd::drivers
