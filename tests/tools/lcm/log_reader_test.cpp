// legd::lcm_tools::LogReader, the bounded LCM log reader: it reads what lcm::LogFile (and
// so lcm-logger) writes, and refuses truncated, corrupt and hostile logs with the file,
// the event, its offset and the reason, without reading past the file or allocating what
// a length field claims.

#include <legd/lcm_tools/log_reader.hpp>

#include <lcm/lcm-cpp.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using legd::lcm_tools::LogFormatError;
using legd::lcm_tools::LogReader;
using ::testing::HasSubstr;

class LogReaderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("legd_log_reader_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    good_ = dir_ / "good.lcm";
    lcm::LogFile log(good_.string(), "w");
    ASSERT_TRUE(log.good());
    for (int i = 0; i < 3; ++i) {
      std::vector<std::uint8_t> data(static_cast<std::size_t>(10 * i), static_cast<std::uint8_t>(i));
      lcm::LogEvent e{};
      e.eventnum = i;
      e.timestamp = 1000 + i;
      e.channel = "LEGD_CHANNEL_" + std::to_string(i);
      e.datalen = static_cast<int32_t>(data.size());
      e.data = data.data();
      ASSERT_EQ(log.writeEvent(&e), 0);
    }
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::vector<char> bytes() const {
    std::ifstream in(good_, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
  }
  fs::path write(const std::string& name, const std::vector<char>& b) const {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary).write(b.data(), static_cast<std::streamsize>(b.size()));
    return p;
  }
  static std::string error_of(const fs::path& p, LogReader::Limits limits = {}) {
    try {
      LogReader r(p, limits);
      while (r.next() != nullptr) {
      }
    } catch (const LogFormatError& e) {
      return e.what();
    }
    return "(no error)";
  }

  fs::path dir_;
  fs::path good_;
};

// Header 28 bytes + channel + data: event 0 has 14 + 0, event 1 14 + 10, event 2 14 + 20.
constexpr std::size_t kEvent1 = 28 + 14;
constexpr std::size_t kEvent2 = kEvent1 + 28 + 14 + 10;

void put_be32(std::vector<char>& b, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + static_cast<std::size_t>(i)] = static_cast<char>(v >> (24 - 8 * i));
}

TEST_F(LogReaderTest, ReadsWhatLcmWrites) {
  LogReader r(good_);
  for (int i = 0; i < 3; ++i) {
    const auto* e = r.next();
    ASSERT_NE(e, nullptr) << i;
    EXPECT_EQ(e->number, i);
    EXPECT_EQ(e->timestamp_us, 1000 + i);
    EXPECT_EQ(e->channel, "LEGD_CHANNEL_" + std::to_string(i));
    EXPECT_EQ(e->data, std::vector<std::uint8_t>(static_cast<std::size_t>(10 * i), static_cast<std::uint8_t>(i)));
  }
  EXPECT_EQ(r.next(), nullptr);
  EXPECT_EQ(r.events_read(), 3u);
  EXPECT_EQ(r.file_bytes(), kEvent2 + 28 + 14 + 20);
}

TEST_F(LogReaderTest, AnEmptyFileHasNoEvents) {
  LogReader r(write("empty.lcm", {}));
  EXPECT_EQ(r.next(), nullptr);
}

TEST_F(LogReaderTest, HostileLengthIsRefusedNotTrusted) {
  // liblcm 1.3.1 crashes on this one (fread into NULL).
  auto b = bytes();
  put_be32(b, kEvent1 + 24, 0x7fffffff);
  EXPECT_THAT(error_of(write("hostile.lcm", b)),
              HasSubstr("event 2 at byte " + std::to_string(kEvent1) +
                        ": channel length 14 and data length 2147483647 need 2147483661 bytes, the file has 86 "
                        "left (truncated or corrupt)"));
}

TEST_F(LogReaderTest, EveryKindOfDamageIsNamed) {
  auto b = bytes();
  EXPECT_THAT(error_of(write("cut_header.lcm", {b.begin(), b.begin() + kEvent1 + 10})),
              HasSubstr("event 2 at byte 42: truncated: 10 bytes left, an event header has 28"));
  EXPECT_THAT(error_of(write("cut_body.lcm", {b.begin(), b.end() - 1})),
              HasSubstr("event 3 at byte " + std::to_string(kEvent2) + ": channel length 14 and data length 20"));
  auto magic = b;
  magic[kEvent2] = 0;
  EXPECT_THAT(error_of(write("magic.lcm", magic)), HasSubstr("event 3 at byte 94: bad magic 0x00A1DA01"));
  EXPECT_THAT(error_of(write("text.lcm", {'h', 'e', 'l', 'l', 'o', ' ', 'w', 'o', 'r', 'l', 'd', ' ', 'h', 'e', 'l',
                                          'l', 'o', ' ', 'w', 'o', 'r', 'l', 'd', ' ', 'h', 'e', 'l', 'l', 'o'})),
              HasSubstr("event 1 at byte 0: bad magic 0x68656C6C (want 0xEDA1DA01): not an LCM log"));
  auto zero_channel = b;
  put_be32(zero_channel, kEvent1 + 20, 0);
  EXPECT_THAT(error_of(write("zero_channel.lcm", zero_channel)), HasSubstr("event 2 at byte 42: channel length 0"));
  auto negative = b;
  put_be32(negative, 24, 0xfffffffe);
  EXPECT_THAT(error_of(write("negative.lcm", negative)), HasSubstr("event 1 at byte 0: data length -2 (corrupt)"));
  LogReader::Limits small;
  small.max_data_bytes = 15;
  EXPECT_THAT(error_of(good_, small), HasSubstr("event 3 at byte 94: data length 20 is over the limit 15"));
  EXPECT_THAT(error_of(dir_ / "missing.lcm"), HasSubstr("missing.lcm: not a regular file"));
  EXPECT_THAT(error_of(dir_), HasSubstr("not a regular file"));
}

}  // namespace
