#pragma once
// A bounded reader of LCM log files (the format lcm-logger and lcm::LogFile write), for
// logs that may be truncated, corrupt or hostile. liblcm 1.3.1's own reader
// (lcm_eventlog_read_next_event) trusts each event's length fields: a data length of
// 0x7fffffff makes it fread into a NULL buffer and crash (the platform notes). This one
// checks every field against the bytes left in the file and fixed limits before it
// allocates or reads, and says what is wrong where.
//
// The format, per event, all integers big-endian:
//   uint32 magic 0xEDA1DA01, int64 event number, int64 timestamp [us],
//   int32 channel length, int32 data length, the channel's bytes, the data bytes.
//
// Not real-time code: reads a file, allocates.

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace legd::lcm_tools {

/// A log that is not an LCM log, or is truncated or corrupt. what() names the file, the
/// event (counted from 1), its byte offset and the reason, e.g.
/// "run.lcm: event 12 at byte 4096: data length 2147483647 is more than the 180 bytes
/// left in the file (truncated or corrupt)".
class LogFormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct LogEvent {
  std::int64_t number = 0;        ///< the logger's event number
  std::int64_t timestamp_us = 0;  ///< when the logger received it [us since the epoch]
  std::string channel;
  std::vector<std::uint8_t> data;
  std::uint64_t offset = 0;  ///< of the event's first byte in the file
};

class LogReader {
 public:
  struct Limits {
    std::size_t max_channel_bytes = 256;       ///< LCM allows 63; generous for other writers
    std::size_t max_data_bytes = 64u << 20;    ///< one message [bytes]
  };

  /// Opens `file`. Throws LogFormatError if it cannot be opened or is not a regular file.
  explicit LogReader(const std::filesystem::path& file);
  LogReader(const std::filesystem::path& file, Limits limits);

  /// The next event; nullopt at the end of the file (after a whole event). Throws
  /// LogFormatError for a bad magic, a truncated event, a negative or oversized length.
  /// The returned event stays valid until the next call.
  const LogEvent* next();

  [[nodiscard]] std::uint64_t events_read() const { return events_; }
  [[nodiscard]] std::uint64_t file_bytes() const { return size_; }

 private:
  [[noreturn]] void fail(const std::string& reason) const;

  std::filesystem::path path_;
  Limits limits_;
  std::ifstream in_;
  std::uint64_t size_ = 0;
  std::uint64_t offset_ = 0;
  std::uint64_t events_ = 0;
  LogEvent event_;
};

}  // namespace legd::lcm_tools
