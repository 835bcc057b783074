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

bool is_space(char c) { return c == ' ' || c == '\t'; }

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

namespace {

// The identifier part of a frame: 3 or 8 hex digits (an error frame's with CAN_ERR_FLAG).
void append_id(std::string& out, const CanFrame& frame) {
  if (frame.error) {
    append_hex(out, frame.id | kErrFlag, 8);
  } else if (frame.extended) {
    append_hex(out, frame.id, 8);
  } else {
    append_hex(out, frame.id, 3);
  }
}

std::string format_frame_with_flags(const CanFrame& frame, std::uint8_t fd_flags) {
  if (!frame.error) {
    const drivers::FrameError error = drivers::validate(frame);
    if (error != drivers::FrameError::kNone) {
      throw std::invalid_argument(std::string("canlog: cannot log this frame: ") +
                                  drivers::to_string(error));
    }
  } else if (frame.fd || frame.len > drivers::kCanMaxLength || frame.id >= kErrFlag) {
    throw std::invalid_argument("canlog: an error frame must be classic, <= 8 bytes, id < 2^29");
  }
  if (fd_flags > 0xF) throw std::invalid_argument("canlog: CAN FD flags above 0xF");
  std::string out;
  out.reserve(12 + 2 * frame.len);
  append_id(out, frame);
  out.push_back('#');
  if (frame.fd) {
    out.push_back('#');
    out.push_back(kHex[(fd_flags & ~kFdBrs) | (frame.brs ? kFdBrs : 0U)]);
  }
  for (std::uint8_t byte : frame.payload()) append_hex(out, byte, 2);
  return out;
}

}  // namespace

std::string format_frame(const CanFrame& frame) { return format_frame_with_flags(frame, 0); }

std::string format_frame(const LogRecord& record) {
  if (!record.remote) return format_frame_with_flags(record.frame, record.fd_flags);
  const CanFrame& frame = record.frame;
  if (frame.fd || frame.error || frame.brs || frame.len > drivers::kCanMaxLength ||
      frame.id > (frame.extended ? drivers::kCanMaxExtendedId : drivers::kCanMaxStandardId)) {
    throw std::invalid_argument("canlog: a remote frame must be classic, not an error frame, "
                                "length 0..8, id in range");
  }
  std::string out;
  append_id(out, frame);
  out += "#R";
  if (frame.len != 0) out.push_back(kHex[frame.len]);  // as candump: no digit for length 0
  return out;
}

std::string format_record(const LogRecord& record) {
  if (record.sec < 0 || record.usec < 0 || record.usec > 999999) {
    throw std::invalid_argument("canlog: timestamp out of range");
  }
  if (record.interface.empty() || has_space(record.interface)) {
    throw std::invalid_argument("canlog: interface name empty or with white space");
  }
  if (record.direction != 0 && record.direction != 'R' && record.direction != 'T') {
    throw std::invalid_argument("canlog: direction must be R, T or none");
  }
  char stamp[40];
  std::snprintf(stamp, sizeof stamp, "(%010lld.%06d) ", static_cast<long long>(record.sec),
                static_cast<int>(record.usec));
  std::string line = stamp + record.interface + " " + format_frame(record);
  if (record.direction != 0) {
    line += ' ';
    line += record.direction;
  }
  return line;
}

namespace {

// The frame text into record.frame, record.remote and record.fd_flags; throws
// std::invalid_argument with the reason.
void parse_frame_into(std::string_view text, LogRecord& record) {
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
  record.remote = false;
  record.fd_flags = 0;

  std::string_view data = text.substr(hash + 1);
  if (!data.empty() && (data.front() == 'R' || data.front() == 'r')) {
    // A remote frame: "R", or "R" and the length it asks for (can-utils writes a digit 1..8).
    if (frame.error) throw std::invalid_argument("an error frame cannot be a remote frame");
    data.remove_prefix(1);
    if (data.size() > 1) throw std::invalid_argument("text after a remote frame's length digit");
    if (data.size() == 1) {
      const int len = hex_value(data.front());
      if (len < 0 || len > static_cast<int>(drivers::kCanMaxLength)) {
        throw std::invalid_argument("a remote frame's length digit must be 0..8");
      }
      frame.len = static_cast<std::uint8_t>(len);
    }
    record.frame = frame;
    record.remote = true;
    return;
  }
  if (!data.empty() && data.front() == '#') {
    if (frame.error) throw std::invalid_argument("an error frame cannot be CAN FD");
    if (data.size() < 2) throw std::invalid_argument("CAN FD frame without its flags digit");
    const int flags = hex_value(data[1]);
    if (flags < 0) throw std::invalid_argument("CAN FD flags digit is not hexadecimal");
    frame.fd = true;
    frame.brs = (static_cast<unsigned>(flags) & kFdBrs) != 0;
    record.fd_flags = static_cast<std::uint8_t>(flags);
    data.remove_prefix(2);
  }
  // Hex byte pairs, each optionally preceded by one '.' (as canplayer's parser takes them).
  const std::size_t max = frame.fd ? drivers::kCanFdMaxLength : drivers::kCanMaxLength;
  std::size_t len = 0;
  std::size_t at = 0;
  while (at < data.size()) {
    if (data[at] == '.') ++at;
    if (at >= data.size()) break;
    if (at + 1 >= data.size()) throw std::invalid_argument("odd number of data hex digits");
    const int hi = hex_value(data[at]);
    const int lo = hex_value(data[at + 1]);
    if (hi < 0 || lo < 0) throw std::invalid_argument("data is not hexadecimal");
    if (len == max) {
      throw std::invalid_argument(frame.fd ? "more than 64 data bytes" : "more than 8 data bytes in a classic frame");
    }
    frame.data[len++] = static_cast<std::uint8_t>(hi << 4 | lo);
    at += 2;
  }
  if (frame.fd && !drivers::is_valid_fd_length(len)) {
    throw std::invalid_argument("CAN FD length " + std::to_string(len) +
                                " is not 0..8, 12, 16, 20, 24, 32, 48 or 64");
  }
  frame.len = static_cast<std::uint8_t>(len);
  record.frame = frame;
}

// The next field of `rest` after white space (spaces or tabs); empty at the end.
std::string_view next_field(std::string_view& rest) {
  std::size_t start = 0;
  while (start < rest.size() && is_space(rest[start])) ++start;
  std::size_t end = start;
  while (end < rest.size() && !is_space(rest[end])) ++end;
  const std::string_view field = rest.substr(start, end - start);
  rest.remove_prefix(end);
  return field;
}

}  // namespace

CanFrame parse_frame(std::string_view text) {
  LogRecord record;
  parse_frame_into(text, record);
  if (record.remote) throw std::invalid_argument("a remote frame (R) has no CanFrame");
  return record.frame;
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
  if (rest.empty() || !is_space(rest.front())) throw fail("no space after the timestamp");
  const std::string_view interface = next_field(rest);
  if (interface.empty()) throw fail("no interface name");
  if (interface.size() > 15) throw fail("interface name longer than 15 characters");
  // A carriage return or tab inside the field (the fields are split at spaces) is not a
  // name the kernel would give an interface, and the writer could not write it back.
  if (has_space(interface)) throw fail("interface name with a tab or line break in it");
  record.interface = std::string(interface);
  const std::string_view frame_text = next_field(rest);
  if (frame_text.empty()) throw fail("no frame after the interface name");
  const std::string_view direction = next_field(rest);
  if (!direction.empty()) {
    if (direction != "R" && direction != "T") throw fail("text after the frame");
    record.direction = direction.front();
  }
  if (!next_field(rest).empty()) throw fail("text after the frame");
  try {
    parse_frame_into(frame_text, record);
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
    if (line.empty() || line.front() != '(') continue;  // as canplayer: comments, DROPCOUNT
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
