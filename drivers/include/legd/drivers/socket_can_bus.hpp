#pragma once
// SocketCanBus: one raw SocketCAN socket bound to one interface (can0, vcan0, ...),
// moving a batch of frames per call.
//
// Life cycle: open() at configure time (allocates, may throw); then send() and receive()
// once per tick from one thread (never allocate, never block, never throw); faults are
// counted in counters(). Not thread-safe: one owner thread at a time.
//
// Testing: the CI kernel has no CAN; tests run under tools/vcan-run (docs/testing.md).

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "legd/drivers/bus_counters.hpp"
#include "legd/drivers/can_bus.hpp"
#include "legd/drivers/can_frame.hpp"

namespace legd::drivers {

/// A receive filter: a frame passes if (frame id & mask) == (id & mask) and its format
/// (standard or extended) equals `extended`. Remote requests (RTR) never pass.
struct CanFilter {
  std::uint32_t id = 0;
  /// Bits of the identifier that must match; 0x7FF (or 0x1FFFFFFF) for one exact id.
  std::uint32_t mask = kCanMaxStandardId;
  bool extended = false;
};

struct SocketCanOptions {
  /// Send and receive CAN FD frames (CAN_RAW_FD_FRAMES). The interface must then have
  /// the CAN FD MTU (72); classic frames still work.
  bool fd = false;
  /// Receive only frames passing at least one filter; empty: receive every frame.
  /// At most 512 (the kernel's CAN_RAW_FILTER_MAX).
  std::vector<CanFilter> filters;
  /// Also receive the frames this socket sent (CAN_RAW_RECV_OWN_MSGS). Other sockets on
  /// the same interface always see them (local loopback stays on).
  bool receive_own_messages = false;
  /// Receive error frames (all error classes, CAN_RAW_ERR_FILTER), flagged
  /// CanFrame::error and counted in BusCounters::rx_error_frames.
  bool error_frames = false;
  /// Frames per sendmmsg/recvmmsg system call, 1..1024; larger spans take several calls.
  std::size_t max_batch = 64;
  /// Receive queue size [bytes] (SO_RCVBUF; the kernel doubles it and has a minimum);
  /// 0 keeps the system default (net.core.rmem_default).
  int receive_buffer_bytes = 0;
};

/// A CanBus (legd/drivers/can_bus.hpp) on a kernel socket.
class SocketCanBus final : public CanBus {
 public:
  /// A closed bus; open() it at configure time. Does not allocate.
  SocketCanBus() noexcept;
  /// Same as default construction followed by open(). Not real-time safe.
  SocketCanBus(std::string_view interface, const SocketCanOptions& options);
  ~SocketCanBus() override;
  SocketCanBus(SocketCanBus&& other) noexcept;
  SocketCanBus& operator=(SocketCanBus&& other) noexcept;
  SocketCanBus(const SocketCanBus&) = delete;
  SocketCanBus& operator=(const SocketCanBus&) = delete;

  /// Opens a raw CAN socket on `interface` (closing any previous one), applies `options`
  /// and allocates the batch buffers. Not real-time safe: allocates, may throw.
  /// @throws std::invalid_argument bad options (name empty or longer than 15 characters,
  ///         max_batch out of range, too many filters, id out of range), or the interface
  ///         is not CAN, is down, or lacks the CAN FD MTU (72) when fd is requested.
  /// @throws std::system_error the kernel refused, e.g. "can0: no such interface", or
  ///         (errc EAFNOSUPPORT) the kernel has no CAN at all.
  /// Every message starts with the interface name (but for an empty one). On a throw the
  /// bus is left closed.
  void open(std::string_view interface, const SocketCanOptions& options);

  /// Closes the socket; counters are kept until the next open(). Not real-time safe.
  void close() noexcept;

  /// Sends `frames` in order with as few sendmmsg calls as max_batch allows, without
  /// blocking. Invalid frames (validate(), or FD without options.fd) are skipped and
  /// counted as tx_bad_frames; the others go out in order. If the kernel's queue is full,
  /// the rest of the span is dropped and counted (tx_would_block / tx_no_buffer,
  /// tx_dropped). Real-time safe: no allocation, no exception, non-blocking system calls.
  /// @return frames accepted by the kernel, <= frames.size().
  std::size_t send(std::span<const CanFrame> frames) noexcept override;

  /// Moves the frames already waiting into `out`, oldest first, without blocking: one
  /// recvmmsg call per max_batch frames, until `out` is full or nothing is left.
  /// Real-time safe: no allocation, no exception, non-blocking system calls.
  /// @return frames written to the front of `out`; 0 if none were waiting.
  std::size_t receive(std::span<CanFrame> out) noexcept override;

  /// Counters since open(). Real-time safe.
  [[nodiscard]] const BusCounters& counters() const noexcept override { return counters_; }
  /// True between a successful open() and close(). Real-time safe.
  [[nodiscard]] bool is_open() const noexcept { return fd_ >= 0; }
  /// The socket's file descriptor (-1 if closed), to wait on with poll/epoll. Real-time safe.
  [[nodiscard]] int native_handle() const noexcept { return fd_; }
  /// The interface name given to open(). Real-time safe (a reference: do not copy it there).
  [[nodiscard]] const std::string& interface() const noexcept { return interface_; }
  /// Whether CAN FD was enabled at open. Real-time safe.
  [[nodiscard]] bool fd_enabled() const noexcept { return fd_enabled_; }
  /// Frames per system call, from SocketCanOptions::max_batch. Real-time safe.
  [[nodiscard]] std::size_t max_batch() const noexcept { return max_batch_; }

 private:
  struct Buffers;  // mmsghdr/iovec/wire-frame/control arrays, sized at open (socket_can_bus.cpp)

  int fd_ = -1;
  bool fd_enabled_ = false;
  std::size_t max_batch_ = 0;
  std::uint32_t last_drop_count_ = 0;  // SO_RXQ_OVFL's running total at the last frame
  std::string interface_;
  BusCounters counters_;
  std::unique_ptr<Buffers> buffers_;
};

}  // namespace legd::drivers
