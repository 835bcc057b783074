// CanFrame and the CAN FD length rules: pure functions, run on any host.
#include "legd/drivers/can_frame.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <set>
#include <string>
#include <vector>

namespace legd::drivers {
namespace {

std::vector<std::uint8_t> bytes(std::size_t n, std::uint8_t first = 0) {
  std::vector<std::uint8_t> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<std::uint8_t>(first + i);
  return out;
}

TEST(CanFdLength, ValidLengthsAreExactlyTheDlcTable) {
  const std::set<std::size_t> valid = {0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64};
  for (std::size_t length = 0; length <= 80; ++length) {
    EXPECT_EQ(is_valid_fd_length(length), valid.count(length) == 1) << "length " << length;
  }
}

TEST(CanFdLength, RoundUpGivesTheNextValidLength) {
  EXPECT_EQ(round_up_fd_length(0), 0u);
  EXPECT_EQ(round_up_fd_length(8), 8u);
  EXPECT_EQ(round_up_fd_length(9), 12u);
  EXPECT_EQ(round_up_fd_length(12), 12u);
  EXPECT_EQ(round_up_fd_length(13), 16u);
  EXPECT_EQ(round_up_fd_length(25), 32u);
  EXPECT_EQ(round_up_fd_length(33), 48u);
  EXPECT_EQ(round_up_fd_length(49), 64u);
  EXPECT_EQ(round_up_fd_length(64), 64u);
  EXPECT_EQ(round_up_fd_length(200), 64u);
  for (std::size_t length = 0; length <= 64; ++length) {
    const std::size_t rounded = round_up_fd_length(length);
    EXPECT_TRUE(is_valid_fd_length(rounded));
    EXPECT_GE(rounded, length);
  }
}

TEST(CanFdLength, DlcAndLengthConvertBothWays) {
  for (std::uint8_t dlc = 0; dlc < 16; ++dlc) {
    EXPECT_EQ(fd_dlc_from_length(fd_length_from_dlc(dlc)), dlc);
  }
  EXPECT_EQ(fd_length_from_dlc(9), 12u);
  EXPECT_EQ(fd_length_from_dlc(15), 64u);
  EXPECT_EQ(fd_length_from_dlc(0x19), 12u);  // only the low 4 bits count
  EXPECT_EQ(fd_dlc_from_length(9), 9u);      // 9 bytes need DLC 9 (12 bytes)
  EXPECT_EQ(fd_dlc_from_length(64), 15u);
  EXPECT_EQ(fd_dlc_from_length(65), 15u);
  static_assert(fd_dlc_from_length(48) == 14);  // usable at compile time
}

TEST(CanFrame, FactoriesCopyThePayload) {
  const auto payload = bytes(12, 0xA0);
  const CanFrame fd = make_fd_frame(0x123, payload, /*brs=*/true);
  EXPECT_EQ(fd.id, 0x123u);
  EXPECT_TRUE(fd.fd);
  EXPECT_TRUE(fd.brs);
  EXPECT_FALSE(fd.extended);
  ASSERT_EQ(fd.len, 12);
  EXPECT_EQ(std::vector<std::uint8_t>(fd.payload().begin(), fd.payload().end()), payload);

  const CanFrame classic = make_classic_frame(0x1ABCDE, bytes(3), /*extended=*/true);
  EXPECT_FALSE(classic.fd);
  EXPECT_TRUE(classic.extended);
  EXPECT_EQ(classic.len, 3);
  EXPECT_EQ(classic.payload().size(), 3u);
}

TEST(CanFrame, EqualityIgnoresBytesAfterLength) {
  CanFrame a = make_classic_frame(0x10, bytes(4));
  CanFrame b = a;
  b.data[6] = 0xFF;  // beyond len
  EXPECT_EQ(a, b);
  b.data[3] ^= 1;  // inside the payload
  EXPECT_NE(a, b);
  b = a;
  b.brs = true;
  EXPECT_NE(a, b);
}

TEST(CanFrameValidate, AcceptsWellFormedFrames) {
  EXPECT_EQ(validate(make_classic_frame(0x7FF, bytes(8))), FrameError::kNone);
  EXPECT_EQ(validate(make_classic_frame(0x1FFFFFFF, bytes(0), true)), FrameError::kNone);
  EXPECT_EQ(validate(make_fd_frame(0x100, bytes(64))), FrameError::kNone);
  EXPECT_EQ(validate(make_fd_frame(0x100, bytes(12), false)), FrameError::kNone);
  EXPECT_EQ(validate(make_fd_frame(0x100, bytes(5))), FrameError::kNone);
}

TEST(CanFrameValidate, RefusesWhatCannotGoOnTheWire) {
  EXPECT_EQ(validate(make_classic_frame(0x800, bytes(1))), FrameError::kIdOutOfRange);
  EXPECT_EQ(validate(make_classic_frame(0x20000000, bytes(1), true)),
            FrameError::kIdOutOfRange);
  EXPECT_EQ(validate(make_classic_frame(0x1, bytes(9))), FrameError::kLengthTooLong);
  EXPECT_EQ(validate(make_fd_frame(0x1, bytes(9))), FrameError::kInvalidFdLength);
  EXPECT_EQ(validate(make_fd_frame(0x1, bytes(33))), FrameError::kInvalidFdLength);

  CanFrame too_long = make_fd_frame(0x1, bytes(64));
  too_long.len = 65;
  EXPECT_EQ(validate(too_long), FrameError::kLengthTooLong);

  CanFrame brs = make_classic_frame(0x1, bytes(2));
  brs.brs = true;
  EXPECT_EQ(validate(brs), FrameError::kBrsWithoutFd);

  CanFrame error = make_classic_frame(0x1, bytes(8));
  error.error = true;
  EXPECT_EQ(validate(error), FrameError::kErrorFrame);
}

TEST(CanFrameValidate, EveryErrorHasItsOwnDescription) {
  std::set<std::string> texts;
  for (FrameError e : {FrameError::kNone, FrameError::kIdOutOfRange, FrameError::kLengthTooLong,
                       FrameError::kInvalidFdLength, FrameError::kBrsWithoutFd,
                       FrameError::kErrorFrame, FrameError::kFdNotEnabled}) {
    texts.insert(to_string(e));
  }
  EXPECT_EQ(texts.size(), 7u);
}

}  // namespace
}  // namespace legd::drivers
