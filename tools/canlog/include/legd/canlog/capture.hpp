#pragma once
// Frames as the kernel delivers them on SocketCAN interfaces, read the way candump reads
// them, for legd-can-record: one CAN_RAW socket per interface with CAN FD frames on,
// every error class (CAN_RAW_ERR_FILTER), the kernel's receive time of each frame
// (SO_TIMESTAMPNS, the time candump -l writes) and the kernel's count of frames dropped
// on a full receive queue (SO_RXQ_OVFL). Remote frames, error frames and the FD flags
// (BRS, ESI, FDF) come through as they were: a LogRecord keeps them.
//
// Not real-time code (it allocates LogRecords); Linux only.

#include <linux/can.h>
#include <time.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "legd/canlog/log_format.hpp"

namespace legd::canlog {

/// The log record of a frame the kernel delivered: `bytes` is what recvmsg returned
/// (CAN_MTU for a classic frame, CANFD_MTU for an FD one), `stamp` its receive time.
/// Throws std::invalid_argument for another size.
LogRecord record_from_kernel(const canfd_frame& frame, std::size_t bytes, const timespec& stamp,
                             const std::string& log_name);

class Capture {
 public:
  struct Source {
    std::string interface;  ///< the SocketCAN interface, e.g. vcan0
    std::string log_name;   ///< the name written in the log, e.g. can0
  };

  /// Opens and binds a socket per source. Throws std::system_error naming the interface
  /// and the call that failed.
  explicit Capture(std::vector<Source> sources, int receive_buffer_bytes = 1 << 20);
  ~Capture();
  Capture(const Capture&) = delete;
  Capture& operator=(const Capture&) = delete;

  /// Waits up to `timeout_ms` for a frame, then reads every frame waiting on every
  /// socket and appends them to `out` in the order of their kernel timestamps (stable:
  /// frames of one socket keep their order). Returns how many it appended; 0 after a
  /// timeout or a signal.
  std::size_t read(int timeout_ms, std::vector<LogRecord>& out);

  /// Frames the kernel dropped on source i's full receive queue (SO_RXQ_OVFL).
  [[nodiscard]] std::uint64_t dropped(std::size_t i) const { return dropped_.at(i); }
  /// Frames that came without a kernel timestamp (stamped with CLOCK_REALTIME instead).
  [[nodiscard]] std::uint64_t unstamped() const { return unstamped_; }
  [[nodiscard]] const std::vector<Source>& sources() const { return sources_; }

 private:
  // Reads everything waiting on socket i: records and their receive times [ns].
  void drain(std::size_t i, std::vector<LogRecord>& records, std::vector<std::int64_t>& ns);

  std::vector<Source> sources_;
  std::vector<int> fds_;
  std::vector<std::uint64_t> dropped_;
  std::vector<std::uint32_t> last_overflow_;
  std::uint64_t unstamped_ = 0;
};

}  // namespace legd::canlog
