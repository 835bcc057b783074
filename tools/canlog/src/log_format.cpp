// candump's log format: writer and strict reader (legd/canlog/log_format.hpp).
#include "legd/canlog/log_format.hpp"

#include <cstdio>
#include <fstream>
#include <istream>
#include <ostream>

namespace legd::canlog {
namespace {

using drivers::CanFrame;

// CAN_ERR_FLAG of <linux/can.h>: marks an error frame's identifier in candump's output.
constexpr std::uint32_t kErrFlag = 0x20000000U;
// The flags nibble after "##" (struct canfd_frame::flags).
constexpr unsigned kFlagBrs = 0x1;
constexpr unsigned kFlagEsi = 0x2;

constexpr char kHex[] = "0123456789ABCDEF";

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

void append_hex(std::string& out, std::uint32_t value, int digits) {
  for (int d = digits - 1; d >= 0; --d) out.push_back(kHex[(value >> (4 * d)) & 0xFU]);
}

bool has_space(std::string_view text) {
  for (char c : text) {
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r') return true;
  }
  return false;
}

// Digits only, at least one; std::nullopt-free: returns false on anything else.
bool parse_decimal(std::string_view text, std::int64_t& out) {
  if (text.empty() || text.size() > 18) return false;
  std::int64_t value = 0;
  for (char c : text) {
    if (c < '0' || c > '9') return false;
    value = value * 10 + (c - '0');
  }
  out = value;
  return true;
}

}  // namespace

LogParseError::LogParseError(std::size_t line, const std::string& reason, std::string_view text)
    : std::runtime_error("line " + std::to_string(line) + ": " + reason + " (\"" +
                         std::string(text.substr(0, 120)) + "\")"),
      line_(line),
      reason_(reason) {}

std::string format_frame(const CanFrame& frame) {
  if (!frame.error) {
    const drivers::FrameError error = drivers::validate(frame);
    if (error != drivers::FrameError::kNone) {
      throw std::invalid_argument(std::string("canlog: cannot log this frame: ") +
                                  drivers::to_string(error));
    }
  } else if (frame.fd || frame.len > drivers::kCanMaxLength || frame.id >= kErrFlag) {
    throw std::invalid_argument("canlog: an error frame must be classic, <= 8 bytes, id < 2^29");
  }
  std::string out;
  out.reserve(12 + 2 * frame.len);
  if (frame.error) {
    append_hex(out, frame.id | kErrFlag, 8);
  } else if (frame.extended) {
    append_hex(out, frame.id, 8);
  } else {
    append_hex(out, frame.id, 3);
  }
  out.push_back('#');
  if (frame.fd) {
    out.push_back('#');
    out.push_back(kHex[frame.brs ? kFlagBrs : 0U]);
  }
  for (std::uint8_t byte : frame.payload()) append_hex(out, byte, 2);
  return out;
}

std::string format_record(const LogRecord& record) {
  if (record.sec < 0 || record.usec < 0 || record.usec > 999999) {
    throw std::invalid_argument("canlog: timestamp out of range");
  }
  if (record.interface.empty() || has_space(record.interface)) {
    throw std::invalid_argument("canlog: interface name empty or with white space");
  }
  char stamp[40];
  std::snprintf(stamp, sizeof stamp, "(%010lld.%06d) ", static_cast<long long>(record.sec),
                static_cast<int>(record.usec));
  return stamp + record.interface + " " + format_frame(record.frame);
}

CanFrame parse_frame(std::string_view text) {
  const std::size_t hash = text.find('#');
  if (hash == std::string_view::npos) throw std::invalid_argument("no '#' in the frame");
  const std::string_view id_text = text.substr(0, hash);
  if (id_text.size() != 3 && id_text.size() != 8) {
    throw std::invalid_argument("identifier must have 3 (standard) or 8 (extended) hex digits");
  }
  std::uint32_t id = 0;
  for (char c : id_text) {
    const int v = hex_value(c);
    if (v < 0) throw std::invalid_argument("identifier is not hexadecimal");
    id = (id << 4) | static_cast<std::uint32_t>(v);
  }
  CanFrame frame;
  if (id_text.size() == 3) {
    if (id > drivers::kCanMaxStandardId) throw std::invalid_argument("standard identifier above 7FF");
    frame.id = id;
  } else if ((id & kErrFlag) != 0) {
    if (id > (kErrFlag | drivers::kCanMaxExtendedId) || (id & 0xC0000000U) != 0) {
      throw std::invalid_argument("error frame identifier out of range");
    }
    frame.error = true;
    frame.id = id & ~kErrFlag;
  } else {
    if (id > drivers::kCanMaxExtendedId) throw std::invalid_argument("extended identifier above 1FFFFFFF");
    frame.id = id;
    frame.extended = true;
  }

  std::string_view data = text.substr(hash + 1);
  if (!data.empty() && data.front() == '#') {
    if (frame.error) throw std::invalid_argument("an error frame cannot be CAN FD");
    if (data.size() < 2) throw std::invalid_argument("CAN FD frame without its flags digit");
    const int flags = hex_value(data[1]);
    if (flags < 0) throw std::invalid_argument("CAN FD flags digit is not hexadecimal");
    if ((static_cast<unsigned>(flags) & ~(kFlagBrs | kFlagEsi)) != 0) {
      throw std::invalid_argument("unknown CAN FD flag (only 1 = BRS, 2 = ESI)");
    }
    frame.fd = true;
    frame.brs = (static_cast<unsigned>(flags) & kFlagBrs) != 0;
    // ESI (the sender was error passive) has no place in CanFrame: accepted, not kept.
    data.remove_prefix(2);
  } else if (!data.empty() && (data.front() == 'R' || data.front() == 'r')) {
    throw std::invalid_argument("remote frames (R) are not supported");
  }
  if (data.size() % 2 != 0) throw std::invalid_argument("odd number of data hex digits");
  const std::size_t len = data.size() / 2;
  const std::size_t max = frame.fd ? drivers::kCanFdMaxLength : drivers::kCanMaxLength;
  if (len > max) {
    throw std::invalid_argument(frame.fd ? "more than 64 data bytes" : "more than 8 data bytes in a classic frame");
  }
  if (frame.fd && !drivers::is_valid_fd_length(len)) {
    throw std::invalid_argument("CAN FD length " + std::to_string(len) +
                                " is not 0..8, 12, 16, 20, 24, 32, 48 or 64");
  }
  for (std::size_t i = 0; i < len; ++i) {
    const int hi = hex_value(data[2 * i]);
    const int lo = hex_value(data[2 * i + 1]);
    if (hi < 0 || lo < 0) throw std::invalid_argument("data is not hexadecimal");
    frame.data[i] = static_cast<std::uint8_t>(hi << 4 | lo);
  }
  frame.len = static_cast<std::uint8_t>(len);
  return frame;
}

LogRecord parse_record(std::string_view line, std::size_t line_number) {
  const auto fail = [&](const std::string& reason) -> LogParseError {
    return LogParseError(line_number, reason, line);
  };
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  if (line.empty() || line.front() != '(') throw fail("does not start with '(' and a timestamp");
  const std::size_t close = line.find(')');
  if (close == std::string_view::npos) throw fail("timestamp without ')'");
  const std::string_view stamp = line.substr(1, close - 1);
  const std::size_t dot = stamp.find('.');
  if (dot == std::string_view::npos) throw fail("timestamp is not SECONDS.MICROSECONDS");
  LogRecord record;
  std::int64_t sec = 0;
  std::int64_t usec = 0;
  if (!parse_decimal(stamp.substr(0, dot), sec)) throw fail("seconds are not a decimal number");
  if (stamp.size() - dot - 1 != 6 || !parse_decimal(stamp.substr(dot + 1), usec)) {
    throw fail("microseconds must be exactly 6 decimal digits");
  }
  record.sec = sec;
  record.usec = static_cast<std::int32_t>(usec);

  std::string_view rest = line.substr(close + 1);
  if (rest.empty() || rest.front() != ' ') throw fail("no space after the timestamp");
  rest.remove_prefix(1);
  const std::size_t space = rest.find(' ');
  if (space == std::string_view::npos) throw fail("no frame after the interface name");
  const std::string_view interface = rest.substr(0, space);
  if (interface.empty() || has_space(interface)) throw fail("empty interface name");
  if (interface.size() > 15) throw fail("interface name longer than 15 characters");
  record.interface = std::string(interface);
  const std::string_view frame_text = rest.substr(space + 1);
  if (frame_text.empty()) throw fail("no frame after the interface name");
  if (has_space(frame_text)) throw fail("text after the frame");
  try {
    record.frame = parse_frame(frame_text);
  } catch (const std::invalid_argument& e) {
    throw fail(e.what());
  }
  return record;
}

std::vector<LogRecord> read_log(std::istream& in) {
  std::vector<LogRecord> records;
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line == "\r" || line.front() == '#') continue;
    records.push_back(parse_record(line, number));
  }
  return records;
}

std::vector<LogRecord> read_log_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("canlog: cannot open " + path);
  return read_log(in);
}

void write_log(std::ostream& out, const std::vector<LogRecord>& records) {
  for (const LogRecord& record : records) out << format_record(record) << '\n';
}

}  // namespace legd::canlog
