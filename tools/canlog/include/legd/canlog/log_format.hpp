#pragma once
// candump's log format (can-utils `candump -l` / `candump -L`, read by canplayer and
// log2asc), one frame per line:
//
//   (1436509052.249713) can0 123#11223344            classic, 11-bit id (3 hex digits)
//   (1436509052.249713) can0 12345678#11             classic, 29-bit id (8 hex digits)
//   (1436509052.249713) can0 123#R                   remote frame (RTR), no length
//   (1436509052.249713) can0 123#R5                  remote frame asking for 5 bytes
//   (1436509052.249713) can0 080##5112233...         CAN FD: "##", one hex digit of
//                                                    struct canfd_frame::flags (1 BRS,
//                                                    2 ESI, 4 FDF: Linux 6.x sets FDF on
//                                                    every FD frame it delivers), the data
//   (1436509052.249713) can0 20000004#0000000000000000   error frame (CAN_ERR_FLAG id)
//   (1436509052.249713) can0 123#11 R                candump -x: R received, T sent here
//
// Hex digits are written upper case; the reader takes either case, '.' between data
// bytes (canplayer's parser does), and the padding candump puts before short interface
// names. Timestamps are seconds and exactly six digits of microseconds. Lines that do
// not start with '(' (candump's "DROPCOUNT: ..." notes, comments) are skipped, as
// canplayer skips them.
//
// Not real-time safe: formatting and parsing allocate strings; the parser throws
// LogParseError (line number and reason) for a malformed line.

#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "legd/drivers/can_frame.hpp"

namespace legd::canlog {

/// One line of a log: when, on which interface, which frame. What CanFrame has no field
/// for (remote frames, the FD flags beyond BRS, candump -x's direction) is kept here, so
/// a line read and written again is the same line.
struct LogRecord {
  std::int64_t sec = 0;   ///< [s] since the epoch (or any origin), >= 0
  std::int32_t usec = 0;  ///< [us] 0..999999
  std::string interface;  ///< e.g. "can0", "vcan1"; no white space
  drivers::CanFrame frame;
  /// A remote frame (RTR; classic only): `frame.len` is the length it asks for (0..8),
  /// the data are empty. Our drivers neither send nor take remote frames.
  bool remote = false;
  /// CAN FD: the flags digit as logged (kFdBrs, kFdEsi, kFdFdf, or any other bit a
  /// newer kernel sets). `frame.brs` mirrors kFdBrs; writing takes BRS from frame.brs
  /// and the other bits from here.
  std::uint8_t fd_flags = 0;
  /// candump -x's direction after the frame: 'R' received, 'T' sent by this host; 0 none.
  char direction = 0;
  friend bool operator==(const LogRecord&, const LogRecord&) = default;
};

inline constexpr std::uint8_t kFdBrs = 0x1;  ///< CANFD_BRS: bit rate switch
inline constexpr std::uint8_t kFdEsi = 0x2;  ///< CANFD_ESI: the sender was error passive
inline constexpr std::uint8_t kFdFdf = 0x4;  ///< CANFD_FDF: an FD frame (Linux >= 6.0 sets it)

/// A malformed line: what() is "line N: reason (text of the line)".
class LogParseError : public std::runtime_error {
 public:
  LogParseError(std::size_t line, const std::string& reason, std::string_view text);
  [[nodiscard]] std::size_t line() const noexcept { return line_; }
  [[nodiscard]] const std::string& reason() const noexcept { return reason_; }

 private:
  std::size_t line_;
  std::string reason_;
};

/// The frame part, e.g. "123#1122" or "080##1AABB". Throws std::invalid_argument for a
/// frame candump cannot write (id out of range, classic length > 8, invalid FD length,
/// BRS on a classic frame).
std::string format_frame(const drivers::CanFrame& frame);
/// The frame part of a record: remote frames as "123#R" / "123#R5", FD frames with the
/// record's flags digit.
std::string format_frame(const LogRecord& record);

/// A whole line without its newline, e.g. "(0000000012.000345) can0 123#11".
/// Throws std::invalid_argument for a bad frame, timestamp or interface name.
std::string format_record(const LogRecord& record);

/// Parses the frame part; throws std::invalid_argument with the reason (also for a
/// remote frame, which a CanFrame cannot hold: parse_record() takes those).
drivers::CanFrame parse_frame(std::string_view text);

/// Parses one line (no newline); `line_number` (1-based) goes into the error.
/// @throws LogParseError
LogRecord parse_record(std::string_view line, std::size_t line_number = 1);

/// Every record of a log. Lines that do not start with '(' are skipped, as canplayer
/// skips them (blank lines, comments, candump's DROPCOUNT notes); every other line must
/// parse. @throws LogParseError at the first malformed line.
std::vector<LogRecord> read_log(std::istream& in);
std::vector<LogRecord> read_log_file(const std::string& path);

/// Writes each record as a line ending in '\n'.
void write_log(std::ostream& out, const std::vector<LogRecord>& records);

}  // namespace legd::canlog
