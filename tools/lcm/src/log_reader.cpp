// The bounded LCM log reader (log_reader.hpp).

#include "legd/lcm_tools/log_reader.hpp"

#include <array>
#include <cstdio>

namespace legd::lcm_tools {

namespace {

constexpr std::uint32_t kMagic = 0xEDA1DA01;
constexpr std::size_t kHeaderBytes = 4 + 8 + 8 + 4 + 4;

std::uint64_t big_endian(const std::uint8_t* p, int bytes) {
  std::uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v = (v << 8) | p[i];
  return v;
}

}  // namespace

LogReader::LogReader(const std::filesystem::path& file) : LogReader(file, Limits{}) {}

LogReader::LogReader(const std::filesystem::path& file, Limits limits) : path_(file), limits_(limits) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    throw LogFormatError(file.string() + ": not a regular file (an LCM log is read from a file)");
  }
  size_ = std::filesystem::file_size(file, ec);
  if (ec) throw LogFormatError(file.string() + ": " + ec.message());
  in_.open(file, std::ios::binary);
  if (!in_) throw LogFormatError(file.string() + ": cannot be opened");
}

void LogReader::fail(const std::string& reason) const {
  throw LogFormatError(path_.string() + ": event " + std::to_string(events_ + 1) + " at byte " +
                       std::to_string(offset_) + ": " + reason);
}

const LogEvent* LogReader::next() {
  if (offset_ == size_) return nullptr;
  const std::uint64_t left = size_ - offset_;
  if (left < kHeaderBytes) {
    fail("truncated: " + std::to_string(left) + " bytes left, an event header has " +
         std::to_string(kHeaderBytes));
  }
  std::array<std::uint8_t, kHeaderBytes> h{};
  if (!in_.read(reinterpret_cast<char*>(h.data()), h.size())) fail("read error");
  const auto magic = static_cast<std::uint32_t>(big_endian(&h[0], 4));
  if (magic != kMagic) {
    char text[64];
    std::snprintf(text, sizeof text, "bad magic 0x%08X (want 0xEDA1DA01)", magic);
    fail(std::string(text) + (events_ == 0 ? ": not an LCM log" : ": corrupt"));
  }
  const auto number = static_cast<std::int64_t>(big_endian(&h[4], 8));
  const auto timestamp = static_cast<std::int64_t>(big_endian(&h[12], 8));
  const auto channel_len = static_cast<std::int32_t>(big_endian(&h[20], 4));
  const auto data_len = static_cast<std::int32_t>(big_endian(&h[24], 4));
  const std::uint64_t body_left = left - kHeaderBytes;
  if (channel_len <= 0) fail("channel length " + std::to_string(channel_len) + " (corrupt)");
  if (data_len < 0) fail("data length " + std::to_string(data_len) + " (corrupt)");
  const std::uint64_t body = static_cast<std::uint64_t>(channel_len) + static_cast<std::uint64_t>(data_len);
  if (body > body_left) {
    fail("channel length " + std::to_string(channel_len) + " and data length " + std::to_string(data_len) +
         " need " + std::to_string(body) + " bytes, the file has " + std::to_string(body_left) +
         " left (truncated or corrupt)");
  }
  if (static_cast<std::size_t>(channel_len) > limits_.max_channel_bytes) {
    fail("channel length " + std::to_string(channel_len) + " is over the limit " +
         std::to_string(limits_.max_channel_bytes) + " (corrupt)");
  }
  if (static_cast<std::size_t>(data_len) > limits_.max_data_bytes) {
    fail("data length " + std::to_string(data_len) + " is over the limit " + std::to_string(limits_.max_data_bytes) +
         " (corrupt)");
  }
  event_.number = number;
  event_.timestamp_us = timestamp;
  event_.offset = offset_;
  event_.channel.resize(static_cast<std::size_t>(channel_len));
  event_.data.resize(static_cast<std::size_t>(data_len));
  if (!in_.read(event_.channel.data(), channel_len) ||
      !in_.read(reinterpret_cast<char*>(event_.data.data()), data_len)) {
    fail("read error");
  }
  offset_ += kHeaderBytes + body;
  ++events_;
  return &event_;
}

}  // namespace legd::lcm_tools
