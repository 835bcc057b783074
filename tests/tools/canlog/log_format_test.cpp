// candump's log format: expected lines for classic, extended, FD and error frames; parse
// is the inverse of format over random records; malformed lines are refused with their
// line number and reason; the in-process recorder.
#include "legd/canlog/log_format.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "legd/canlog/recorder.hpp"
#include "legd/drivers/in_memory_bus.hpp"
#include "legd/drivers/protocol/messages.hpp"
#include "legd/testing/alloc_counter.hpp"

namespace legd::canlog {
namespace {

using drivers::CanFrame;

LogRecord record(std::int64_t sec, std::int32_t usec, const std::string& iface, const CanFrame& frame) {
  LogRecord r;
  r.sec = sec;
  r.usec = usec;
  r.interface = iface;
  r.frame = frame;
  return r;
}

std::vector<std::uint8_t> bytes(std::initializer_list<int> values) {
  std::vector<std::uint8_t> out;
  for (int v : values) out.push_back(static_cast<std::uint8_t>(v));
  return out;
}

TEST(LogFormat, ClassicFramesAsCandumpWritesThem) {
  const auto data = bytes({0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77, 0x88});
  EXPECT_EQ(format_record(record(1436509052, 249713, "can0", drivers::make_classic_frame(0x123, data))),
            "(1436509052.249713) can0 123#1122334455667788");
  EXPECT_EQ(format_record(record(12, 345, "vcan1", drivers::make_classic_frame(0x7FF, bytes({0xAB})))),
            "(0000000012.000345) vcan1 7FF#AB");
  EXPECT_EQ(format_frame(drivers::make_classic_frame(0x001, {})), "001#");
  EXPECT_EQ(format_frame(drivers::make_classic_frame(0x12345678, bytes({0xDE, 0xAD}), true)),
            "12345678#DEAD");
  EXPECT_EQ(format_frame(drivers::make_classic_frame(0x5, bytes({0}), true)), "00000005#00");
}

TEST(LogFormat, FdFramesCarryTheFlagsNibble) {
  // The protocol's SYNC for tick 0x12345678 (docs/can-protocol.md): FD with BRS.
  CanFrame sync;
  ASSERT_EQ(drivers::protocol::encode_sync({0x12345678}, sync), drivers::protocol::EncodeStatus::kOk);
  EXPECT_EQ(format_record(record(1, 0, "can0", sync)), "(0000000001.000000) can0 000##101007856341264A4");
  // Without BRS: flags 0; 12 bytes; an empty FD frame; an extended FD frame.
  const auto twelve = bytes({0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11});
  EXPECT_EQ(format_frame(drivers::make_fd_frame(0x080, twelve, false)), "080##0000102030405060708090A0B");
  EXPECT_EQ(format_frame(drivers::make_fd_frame(0x100, {}, true)), "100##1");
  EXPECT_EQ(format_frame(drivers::make_fd_frame(0x1ABCDEF, bytes({0xFF}), true, true)), "01ABCDEF##1FF");
  std::vector<std::uint8_t> sixty_four(64, 0x5A);
  std::string expected = "3FF##1";
  for (int i = 0; i < 64; ++i) expected += "5A";
  EXPECT_EQ(format_frame(drivers::make_fd_frame(0x3FF, sixty_four)), expected);
}

TEST(LogFormat, ErrorFramesUseCandumpsErrorFlag) {
  CanFrame error;
  error.error = true;
  error.id = 0x004;  // CAN_ERR_CRTL
  error.len = 8;
  error.data[1] = 0x04;  // CAN_ERR_CRTL_RX_WARNING
  EXPECT_EQ(format_frame(error), "20000004#0004000000000000");
  EXPECT_EQ(parse_frame("20000004#0004000000000000"), error);
}

TEST(LogFormat, RefusesToWriteWhatCandumpCannot) {
  EXPECT_THROW(format_frame(drivers::make_classic_frame(0x800, {})), std::invalid_argument);
  EXPECT_THROW(format_frame(drivers::make_fd_frame(0x1, std::vector<std::uint8_t>(9, 0))),
               std::invalid_argument);
  LogRecord r = record(0, 0, "can 0", drivers::make_classic_frame(1, {}));
  EXPECT_THROW(format_record(r), std::invalid_argument);
  r.interface = "can0";
  r.usec = 1000000;
  EXPECT_THROW(format_record(r), std::invalid_argument);
}

TEST(LogFormat, ParsesWhatItWritesAndOtherCase) {
  const LogRecord r = parse_record("(1436509052.249713) can0 123#1122334455667788", 1);
  EXPECT_EQ(r.sec, 1436509052);
  EXPECT_EQ(r.usec, 249713);
  EXPECT_EQ(r.interface, "can0");
  EXPECT_EQ(r.frame, drivers::make_classic_frame(0x123, bytes({0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77, 0x88})));
  // Lower-case hex and a CR line end (a log edited on another system).
  const LogRecord lower = parse_record("(0000000001.000002) vcan3 0ab##1deadbeef\r", 7);
  EXPECT_EQ(lower.frame, drivers::make_fd_frame(0x0AB, bytes({0xDE, 0xAD, 0xBE, 0xEF}), true));
  // Flags 3 = BRS | ESI: the frame has BRS, the record keeps ESI too.
  EXPECT_EQ(parse_frame("100##3AA").brs, true);
  EXPECT_EQ(parse_record("(0000000001.000002) vcan3 100##3AA", 1).fd_flags, 3);
}

// Every shape real candump -l / -L writes (can-utils 2020.11 on Linux 6.1, which sets the
// FD-frame flag 0x4 on every FD frame; the platform notes), read and written back the same.
TEST(LogFormat, EveryCandumpShapeReadsAndWritesBackTheSame) {
  const char* const lines[] = {
      "(1734520000.000001) vcan0 123#",                     // classic, no data
      "(1734520000.000002) vcan0 123#1122334455667788",      // classic, 8 bytes
      "(1734520000.000003) vcan0 1ABCDEF0#00",               // extended
      "(1734520000.000004) vcan0 123#R",                     // remote, length 0
      "(1734520000.000005) vcan0 123#R5",                    // remote asking for 5 bytes
      "(1734520000.000006) vcan0 12345678#R8",               // extended remote
      "(1734520000.000007) vcan0 20000004#0004000000000000", // error frame (controller problems)
      "(1734520000.000008) vcan0 20000040#",                 // error frame, no data (bus off)
      "(1734520000.000009) vcan0 080##0",                    // FD, no flags, no data
      "(1734520000.000010) vcan0 080##1AA",                  // FD BRS (Linux < 6.0)
      "(1734520000.000011) vcan0 080##4AA",                  // FD, FDF (Linux 6.x)
      "(1734520000.000012) vcan0 080##5AA",                  // FD, FDF | BRS (Linux 6.x)
      "(1734520000.000013) vcan0 080##6AA",                  // FDF | ESI
      "(1734520000.000014) vcan0 080##7AA",                  // FDF | ESI | BRS
      "(1734520000.000015) vcan0 080##F00112233445566778899AABBCCDDEEFF",  // 16 bytes, every bit
      "(1734520000.000016) vcan0 123#11 R",                  // candump -x: received
      "(1734520000.000017) vcan0 123##5AA T",                // candump -x: sent by this host
  };
  for (const char* line : lines) {
    const LogRecord r = parse_record(line, 1);
    EXPECT_EQ(format_record(r), line);
  }
  const LogRecord fd = parse_record(lines[11], 1);
  EXPECT_TRUE(fd.frame.fd);
  EXPECT_TRUE(fd.frame.brs);
  EXPECT_EQ(fd.fd_flags, kFdFdf | kFdBrs);
  const LogRecord rtr = parse_record(lines[4], 1);
  EXPECT_TRUE(rtr.remote);
  EXPECT_EQ(rtr.frame.len, 5);
  EXPECT_FALSE(rtr.frame.fd);
  EXPECT_THROW((void)parse_frame("123#R5"), std::invalid_argument);  // no CanFrame for it
  const LogRecord err = parse_record(lines[6], 1);
  EXPECT_TRUE(err.frame.error);
  EXPECT_EQ(err.frame.id, 0x4u);
  EXPECT_EQ(parse_record(lines[15], 1).direction, 'R');
}

TEST(LogFormat, ReadsWhatCanplayerReadsThatCandumpDoesNotWrite) {
  // Padding before a short interface name (candump aligns names), tabs, '.' between data
  // bytes (canplayer's parser takes them), lower case.
  const LogRecord padded = parse_record("(0000000001.000000)  can0 123#11.22.33", 1);
  EXPECT_EQ(padded.interface, "can0");
  EXPECT_EQ(padded.frame, drivers::make_classic_frame(0x123, bytes({0x11, 0x22, 0x33})));
  const LogRecord tabs = parse_record("(0000000001.000000)\tvcan10\t080##5.aa.bb", 1);
  EXPECT_EQ(tabs.interface, "vcan10");
  EXPECT_EQ(tabs.frame, drivers::make_fd_frame(0x080, bytes({0xAA, 0xBB}), true));
  EXPECT_EQ(parse_record("(0000000001.000000) can0 123#r3", 1).frame.len, 3);
}

TEST(LogFormat, ParseIsTheInverseOfFormatOverRandomRecords) {
  std::mt19937_64 rng(20261213);
  const auto pick = [&](std::uint64_t n) { return rng() % n; };
  for (int i = 0; i < 5000; ++i) {
    CanFrame f;
    const auto kind = pick(4);
    f.extended = kind == 1 || (kind == 2 && pick(2) == 0);
    f.fd = kind == 2;
    f.error = kind == 3;
    if (f.error) {
      f.extended = false;
      f.id = static_cast<std::uint32_t>(pick(0x20000000));
      f.len = static_cast<std::uint8_t>(pick(9));
    } else {
      f.id = static_cast<std::uint32_t>(pick(f.extended ? 0x20000000ULL : 0x800ULL));
      f.brs = f.fd && pick(2) == 0;
      f.len = f.fd ? drivers::kCanFdLengthByDlc[pick(16)] : static_cast<std::uint8_t>(pick(9));
    }
    for (std::size_t b = 0; b < f.len; ++b) f.data[b] = static_cast<std::uint8_t>(pick(256));
    LogRecord r = record(static_cast<std::int64_t>(pick(10'000'000'000ULL)),
                         static_cast<std::int32_t>(pick(1'000'000)), "can" + std::to_string(pick(16)), f);
    if (f.fd) r.fd_flags = static_cast<std::uint8_t>((pick(16) & ~kFdBrs) | (f.brs ? kFdBrs : 0));
    if (!f.fd && !f.error && pick(8) == 0) {  // a remote frame: a length, no data
      r.remote = true;
      r.frame.data = {};
    }
    r.direction = "\0RT"[pick(3)];
    const std::string line = format_record(r);
    const LogRecord back = parse_record(line, 1);
    ASSERT_EQ(back, r) << line;
    ASSERT_EQ(format_record(back), line);
  }
}

TEST(LogFormat, MalformedLinesAreRefusedWithLineNumberAndReason) {
  struct Case {
    const char* line;
    const char* reason;
  };
  const Case cases[] = {
      {"(1436509052.249713 can0 123#11", "timestamp without ')'"},
      {"(1436509052) can0 123#11", "SECONDS.MICROSECONDS"},
      {"(14365x9052.249713) can0 123#11", "seconds are not"},
      {"(1436509052.24971) can0 123#11", "exactly 6 decimal digits"},
      {"(1436509052.249713)can0 123#11", "no space after the timestamp"},
      {"(1436509052.249713) can0", "no frame"},
      {"(1436509052.249713) can0 ", "no frame"},
      {"(1436509052.249713) can0 12311", "no '#'"},
      {"(1436509052.249713) can0 1234#11", "3 (standard) or 8 (extended)"},
      {"(1436509052.249713) can0 12G#11", "not hexadecimal"},
      {"(1436509052.249713) can0 800#11", "above 7FF"},
      {"(1436509052.249713) can0 123#112", "odd number"},
      {"(1436509052.249713) can0 123#1122334455667788AA", "more than 8 data bytes"},
      {"(1436509052.249713) can0 123#1X", "data is not hexadecimal"},
      {"(1436509052.249713) can0 123##", "without its flags digit"},
      {"(1436509052.249713) can0 123##GAA", "flags digit is not hexadecimal"},
      {"(1436509052.249713) can0 123##1112233445566778899", "is not 0..8, 12"},
      {"(1436509052.249713) can0 123#R9", "length digit must be 0..8"},
      {"(1436509052.249713) can0 123#R12", "text after a remote frame"},
      {"(1436509052.249713) can0 20000004#R", "error frame cannot be a remote frame"},
      {"(1436509052.249713) can0 123#11 extra", "text after the frame"},
      {"(1436509052.249713) can0 123#11 R extra", "text after the frame"},
      {"(1436509052.249713) can0 123#11..22", "data is not hexadecimal"},
      {"(1436509052.249713) averyveryverylongname 123#11", "longer than 15"},
      {"(1436509052.249713) c)\r1 7FF#", "interface name with a tab or line break"},
      {"(1436509052.249713) can0 20000004##100", "error frame cannot be CAN FD"},
  };
  for (const Case& c : cases) {
    // Line 4 of a log whose first lines are good, a comment and a blank line.
    std::istringstream log(std::string("(0000000001.000000) can0 001#00\n# comment\n\n") + c.line +
                           "\n(0000000002.000000) can0 001#00\n");
    try {
      (void)read_log(log);
      ADD_FAILURE() << "accepted: " << c.line;
    } catch (const LogParseError& e) {
      EXPECT_EQ(e.line(), 4u) << c.line;
      EXPECT_NE(e.reason().find(c.reason), std::string::npos) << c.line << " -> " << e.reason();
      EXPECT_EQ(std::string(e.what()).rfind("line 4: ", 0), 0u) << e.what();
    }
  }
}

TEST(LogFormat, ALineWithoutItsTimestampIsRefusedByTheParser) {
  // read_log skips it (as canplayer does), parse_record says why it is no record.
  try {
    (void)parse_record("1436509052.249713 can0 123#11", 9);
    ADD_FAILURE() << "accepted";
  } catch (const LogParseError& e) {
    EXPECT_NE(e.reason().find("does not start with '('"), std::string::npos) << e.what();
  }
}

TEST(LogFormat, ReadLogSkipsCommentsAndBlankLines) {
  // As canplayer: every line not starting with '(' (candump -l writes DROPCOUNT notes).
  std::istringstream log("# recorded by a test\n\n(0000000001.000000) can0 001#00\n"
                         "DROPCOUNT: dropped 3 CAN frames on 'can0' socket (total drops 3)\n"
                         "(0000000001.000001) can1 002##1\n");
  const auto records = read_log(log);
  ASSERT_EQ(records.size(), 2u);
  EXPECT_EQ(records[1].interface, "can1");
  std::ostringstream out;
  write_log(out, records);
  EXPECT_EQ(out.str(), "(0000000001.000000) can0 001#00\n(0000000001.000001) can1 002##1\n");
}

std::int64_t fake_time_us() noexcept {
  static std::int64_t t = 5'000'000;
  return t += 250;
}

TEST(Recorder, RecordsWhatAProgramSendsAndReceivesWithoutAllocating) {
  auto [host, device] = drivers::make_in_memory_bus_pair();
  Recorder recorder(4, &fake_time_us);
  RecordingBus bus(host, recorder, 0);
  const CanFrame a = drivers::make_fd_frame(0x000, bytes({1, 2}));
  CanFrame invalid = drivers::make_classic_frame(0x900, {});  // id out of range: skipped
  const CanFrame b = drivers::make_classic_frame(0x123, bytes({3}));
  const std::array<CanFrame, 3> out{a, invalid, b};
  const CanFrame reply = drivers::make_fd_frame(0x101, bytes({9, 9, 9}));
  std::array<CanFrame, 4> in{};
  {
    testing::AllocationCounter counter;
    EXPECT_EQ(bus.send(out), 2u);
    device.send({&reply, 1});
    EXPECT_EQ(bus.receive(in), 1u);
    device.send({&reply, 1});
    device.send({&reply, 1});
    EXPECT_EQ(bus.receive(in), 2u);  // the 5th frame does not fit: counted
    EXPECT_EQ(counter.allocations(), 0u);
  }
  ASSERT_EQ(recorder.frames().size(), 4u);
  EXPECT_EQ(recorder.dropped(), 1u);
  EXPECT_EQ(recorder.frames()[0].direction, Direction::kSent);
  EXPECT_EQ(recorder.frames()[2].direction, Direction::kReceived);
  const std::vector<std::string> names{"can0"};
  const auto records = recorder.records(names);
  std::ostringstream text;
  write_log(text, records);
  EXPECT_EQ(text.str(),
            "(0000000005.000250) can0 000##10102\n"
            "(0000000005.000500) can0 123#03\n"
            "(0000000005.000750) can0 101##1090909\n"
            "(0000000005.001000) can0 101##1090909\n");
  EXPECT_EQ(bus.counters().tx_bad_frames, 1u);
  EXPECT_THROW((void)recorder.records({}), std::out_of_range);
}

}  // namespace
}  // namespace legd::canlog
