// The command freshness rule and the drive-side watchdog: pure logic, any host.
#include <gtest/gtest.h>

#include <cstdint>

#include "hex.hpp"
#include "legd/drivers/protocol/drive_watchdog.hpp"
#include "legd/drivers/protocol/freshness.hpp"
#include "legd/drivers/protocol/messages.hpp"

namespace legd::drivers::protocol {
namespace {

TEST(Freshness, NewerIsAForwardStepOf1To127Modulo256) {
  EXPECT_TRUE(is_newer_counter(1, 0));
  EXPECT_TRUE(is_newer_counter(127, 0));
  EXPECT_FALSE(is_newer_counter(128, 0));
  EXPECT_FALSE(is_newer_counter(0, 0));    // repeat
  EXPECT_FALSE(is_newer_counter(255, 0));  // one older
  EXPECT_TRUE(is_newer_counter(0, 255));   // wrap
  EXPECT_TRUE(is_newer_counter(5, 250));
  EXPECT_FALSE(is_newer_counter(250, 5));
  // Exhaustive: for every pair exactly one of newer(a, b), newer(b, a), a == b, or the
  // half-way distance 128 (neither).
  for (int a = 0; a < 256; ++a) {
    for (int b = 0; b < 256; ++b) {
      const auto ua = static_cast<std::uint8_t>(a), ub = static_cast<std::uint8_t>(b);
      const int n = int{is_newer_counter(ua, ub)} + int{is_newer_counter(ub, ua)};
      const bool special = a == b || ((a - b + 256) % 256) == 128;
      EXPECT_EQ(n, special ? 0 : 1) << a << " " << b;
    }
  }
}

TEST(Freshness, AcceptsOnlyNewerAndForgetsOnReset) {
  CommandFreshness fresh;
  EXPECT_TRUE(fresh.accept(200));  // first: anything
  EXPECT_FALSE(fresh.accept(200));
  EXPECT_FALSE(fresh.accept(199));
  EXPECT_TRUE(fresh.accept(201));
  EXPECT_TRUE(fresh.accept(10));   // 201 -> 10 is a step of 65 across the wrap
  EXPECT_FALSE(fresh.accept(201));
  EXPECT_EQ(fresh.last(), 10);
  // 300 commands in a row, counter wrapping, each accepted.
  std::uint8_t counter = 10;
  for (int i = 0; i < 300; ++i) EXPECT_TRUE(fresh.accept(++counter));
  fresh.reset();
  EXPECT_FALSE(fresh.has_last());
  EXPECT_TRUE(fresh.accept(static_cast<std::uint8_t>(counter - 50)));
}

TEST(WatchdogPeriods, RoundUp) {
  using std::chrono::microseconds;
  using std::chrono::milliseconds;
  EXPECT_EQ(periods_in(milliseconds(20), microseconds(2500)), 8u);
  EXPECT_EQ(periods_in(milliseconds(21), microseconds(2500)), 9u);
  EXPECT_EQ(periods_in(milliseconds(1), microseconds(2500)), 1u);
}

class Watchdog : public ::testing::Test {
 protected:
  static constexpr std::uint8_t kNode = 4;
  Watchdog() : dog_(kNode, {/*timeout_periods=*/3, /*off_periods=*/5, /*damping_kd=*/1.5}) {}

  // Armed by default: the tests of the latch (ReArm*) send without it.
  CanFrame command_frame(std::uint8_t counter, Mode mode = Mode::kTorque, double torque = 2.0,
                         std::uint8_t node = kNode, bool arm = true) {
    DriveCommand command;
    command.counter = counter;
    command.mode = mode;
    command.arm = arm;
    command.torque = torque;
    CanFrame frame;
    EXPECT_EQ(encode_drive_command(command, node, frame), EncodeStatus::kOk);
    return frame;
  }

  DriveWatchdog dog_;
};

TEST_F(Watchdog, StartsOffAndAppliesTheFirstCommandAtOnce) {
  EXPECT_EQ(dog_.state(), WatchdogState::kOff);
  EXPECT_EQ(dog_.step().mode, Mode::kOff);
  EXPECT_NE(dog_.status_bits() & drive_status::kWatchdogTripped, 0);
  EXPECT_EQ(dog_.offer(command_frame(77)), CommandVerdict::kApplied);
  const DriveCommand& applied = dog_.step();
  EXPECT_EQ(applied.mode, Mode::kTorque);
  EXPECT_DOUBLE_EQ(applied.torque, 2.0);
  EXPECT_EQ(dog_.state(), WatchdogState::kCommanded);
  EXPECT_EQ(dog_.status_bits(), 0);
}

TEST_F(Watchdog, DampingAfterNSilentPeriodsThenOffAfterMMore) {
  ASSERT_EQ(dog_.offer(command_frame(1)), CommandVerdict::kApplied);
  EXPECT_EQ(dog_.step().mode, Mode::kTorque);
  // Periods 1, 2 without a command: the last command holds.
  for (int i = 1; i <= 2; ++i) {
    EXPECT_EQ(dog_.step().mode, Mode::kTorque) << i;
    EXPECT_EQ(dog_.state(), WatchdogState::kCommanded);
  }
  // Period 3 = timeout: damping with the configured kd.
  const DriveCommand& damping = dog_.step();
  EXPECT_EQ(damping.mode, Mode::kDamping);
  EXPECT_DOUBLE_EQ(damping.kd, 1.5);
  EXPECT_EQ(damping.torque, 0.0);
  EXPECT_EQ(dog_.state(), WatchdogState::kDamping);
  EXPECT_NE(dog_.status_bits() & drive_status::kWatchdogTripped, 0);
  // 4 more periods of damping, the 5th turns it off.
  for (int i = 1; i <= 4; ++i) EXPECT_EQ(dog_.step().mode, Mode::kDamping) << i;
  EXPECT_EQ(dog_.step().mode, Mode::kOff);
  EXPECT_EQ(dog_.state(), WatchdogState::kOff);
  EXPECT_EQ(dog_.periods_since_command(), 8u);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(dog_.step().mode, Mode::kOff);
}

TEST_F(Watchdog, FreshCommandsEveryPeriodKeepItCommanded) {
  std::uint8_t counter = 250;
  for (int i = 0; i < 1000; ++i) {
    ASSERT_EQ(dog_.offer(command_frame(++counter)), CommandVerdict::kApplied) << i;
    ASSERT_EQ(dog_.step().mode, Mode::kTorque) << i;
  }
}

TEST_F(Watchdog, StaleOrMalformedCommandsDoNotFeedIt) {
  ASSERT_EQ(dog_.offer(command_frame(10)), CommandVerdict::kApplied);
  dog_.step();
  // Repeats and older counters are stale; a corrupted frame is malformed.
  CanFrame corrupted = command_frame(11, Mode::kTorque, 30.0);
  corrupted.data[3] ^= 0x40;
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(dog_.offer(command_frame(10)), CommandVerdict::kStale);
    EXPECT_EQ(dog_.offer(command_frame(9, Mode::kTorque, -5.0)), CommandVerdict::kStale);
    EXPECT_EQ(dog_.offer(corrupted), CommandVerdict::kMalformed);
    EXPECT_EQ(dog_.last_decode_status(), DecodeStatus::kBadChecksum);
    EXPECT_NE(dog_.status_bits() & drive_status::kCommandRejected, 0);
    EXPECT_EQ(dog_.step().mode, Mode::kTorque);
    EXPECT_DOUBLE_EQ(dog_.command().torque, 2.0);  // the last good command holds
  }
  EXPECT_EQ(dog_.offer(command_frame(10)), CommandVerdict::kStale);
  EXPECT_EQ(dog_.step().mode, Mode::kDamping);  // 3 periods without a fresh command
}

TEST_F(Watchdog, IgnoresOtherFramesAndOtherDrives) {
  CanFrame sync;
  ASSERT_EQ(encode_sync({5}, sync), EncodeStatus::kOk);
  EXPECT_EQ(dog_.offer(sync), CommandVerdict::kIgnored);
  EXPECT_EQ(dog_.offer(command_frame(1, Mode::kTorque, 2.0, kNode + 1)), CommandVerdict::kIgnored);
  EXPECT_EQ(dog_.state(), WatchdogState::kOff);
  EXPECT_EQ(dog_.status_bits() & drive_status::kCommandRejected, 0);
}

TEST_F(Watchdog, AfterTrippingAnyCounterIsObeyed) {
  ASSERT_EQ(dog_.offer(command_frame(100)), CommandVerdict::kApplied);
  for (int i = 0; i < 4; ++i) dog_.step();
  ASSERT_EQ(dog_.state(), WatchdogState::kDamping);
  // A restarted host begins at counter 0, which is "older" than 100: accepted after a trip.
  EXPECT_EQ(dog_.offer(command_frame(0, Mode::kFreeze)), CommandVerdict::kApplied);
  EXPECT_EQ(dog_.step().mode, Mode::kFreeze);
  EXPECT_EQ(dog_.state(), WatchdogState::kCommanded);
  // From off, too.
  for (int i = 0; i < 20; ++i) dog_.step();
  ASSERT_EQ(dog_.state(), WatchdogState::kOff);
  EXPECT_EQ(dog_.offer(command_frame(0)), CommandVerdict::kApplied);
  EXPECT_EQ(dog_.step().mode, Mode::kTorque);
}

// Issue 14: a tripped watchdog is latched. A fresh active command without ARM is refused
// (the drive keeps damping and says so); off and damping are obeyed; ARM re-arms.
TEST_F(Watchdog, ReArmIsRequiredAfterATrip) {
  ASSERT_EQ(dog_.offer(command_frame(100)), CommandVerdict::kApplied);
  EXPECT_TRUE(dog_.armed());
  for (int i = 0; i < 4; ++i) dog_.step();
  ASSERT_EQ(dog_.state(), WatchdogState::kDamping);
  EXPECT_FALSE(dog_.armed());
  // The host comes back and goes on commanding torque, unarmed: refused, damping stays.
  for (std::uint8_t c = 1; c <= 20; ++c) {
    EXPECT_EQ(dog_.offer(command_frame(c, Mode::kTorque, 5.0, kNode, false)), CommandVerdict::kNotArmed);
    EXPECT_EQ(dog_.step().mode, Mode::kDamping) << int(c);
    EXPECT_NE(dog_.status_bits() & drive_status::kWatchdogTripped, 0);
    EXPECT_NE(dog_.status_bits() & drive_status::kCommandRejected, 0);
  }
  EXPECT_EQ(dog_.state(), WatchdogState::kDamping) << "fed by the host: not off";
  // Damping is obeyed unarmed (the host's kd), and still does not arm.
  DriveCommand damp;
  damp.counter = 21;
  damp.mode = Mode::kDamping;
  damp.kd = 3.0;
  CanFrame f;
  ASSERT_EQ(encode_drive_command(damp, kNode, f), EncodeStatus::kOk);
  EXPECT_EQ(dog_.offer(f), CommandVerdict::kApplied);
  EXPECT_DOUBLE_EQ(dog_.step().kd, 3.0);
  EXPECT_FALSE(dog_.armed());
  // ARM: obeyed at once, and from then on without the flag.
  EXPECT_EQ(dog_.offer(command_frame(22, Mode::kTorque, 5.0, kNode, true)), CommandVerdict::kApplied);
  EXPECT_DOUBLE_EQ(dog_.step().torque, 5.0);
  EXPECT_EQ(dog_.status_bits(), 0);
  EXPECT_EQ(dog_.offer(command_frame(23, Mode::kTorque, 6.0, kNode, false)), CommandVerdict::kApplied);
  EXPECT_DOUBLE_EQ(dog_.step().torque, 6.0);
}

TEST_F(Watchdog, ReArmIsRequiredAfterPowerUp) {
  EXPECT_EQ(dog_.offer(command_frame(1, Mode::kJointImpedance, 0.0, kNode, false)), CommandVerdict::kNotArmed);
  EXPECT_EQ(dog_.step().mode, Mode::kOff);
  EXPECT_EQ(dog_.offer(command_frame(2, Mode::kJointImpedance, 0.0, kNode, true)), CommandVerdict::kApplied);
  EXPECT_EQ(dog_.step().mode, Mode::kJointImpedance);
}

// The ARM flag on the wire: byte 15 bit 0; other bits of it are reserved.
TEST(ReArmWire, TheFlagIsByte15Bit0) {
  DriveCommand c;
  c.counter = 1;
  c.mode = Mode::kDamping;
  c.kd = 1.0;
  c.arm = true;
  CanFrame f;
  ASSERT_EQ(encode_drive_command(c, 3, f), EncodeStatus::kOk);
  EXPECT_EQ(f.data[15], 0x01);
  DriveCommand back;
  ASSERT_EQ(decode_drive_command(f, 3, back), DecodeStatus::kOk);
  EXPECT_TRUE(back.arm);
  f.data[15] = 0x03;
  test::reseal(f);
  EXPECT_EQ(decode_drive_command(f, 3, back), DecodeStatus::kReservedNotZero);
}

}  // namespace
}  // namespace legd::drivers::protocol
