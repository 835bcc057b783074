// scan_faults: stale replies, drive fault bits and overrun runs become fault levels; the
// first joint concerned is named. CommandHold: a velocity command expires.
#include "legd/daemon/fault_scan.hpp"

#include <gtest/gtest.h>

#include <array>

#include "legd/daemon/command_hold.hpp"
#include "legd/daemon/safety.hpp"
#include "legd/testing/alloc_counter.hpp"
#include "test_util.hpp"

namespace legd::daemon {
namespace {

constexpr std::uint16_t kOverCurrent = 1U << 1;  // drivers' drive_status bits, as examples
constexpr std::uint16_t kSaturated = 1U << 7;

FaultScanLimits limits() {
  FaultScanLimits l;
  l.max_reply_age_ticks = 2;
  l.fault_status_bits = kOverCurrent;
  l.overrun_limit = 10;
  return l;
}

TEST(ScanFaults, AllFreshAndCleanIsNoFault) {
  const std::array<std::uint32_t, 12> ages{};
  const std::array<std::uint16_t, 12> status{};
  const FaultScan s = scan_faults(ages, status, 0, limits());
  EXPECT_EQ(s.faults, 0u);
  EXPECT_EQ(s.joint, -1);
}

TEST(ScanFaults, AReplyOlderThanTheLimitIsStale) {
  std::array<std::uint32_t, 12> ages{};
  ages[6] = 2;  // at the limit: fine
  EXPECT_EQ(scan_faults(ages, {}, 0, limits()).faults, 0u);
  ages[6] = 3;
  ages[9] = 0xFFFFFFFFu;  // never replied
  const FaultScan s = scan_faults(ages, {}, 0, limits());
  EXPECT_EQ(s.faults, mask(Fault::kDriveStale));
  EXPECT_EQ(s.joint, 6);
  EXPECT_EQ(s.detail, 3);
}

TEST(ScanFaults, OnlyConfiguredStatusBitsAreFaults) {
  const std::array<std::uint32_t, 12> ages{};
  std::array<std::uint16_t, 12> status{};
  status[2] = kSaturated;  // not a fault bit here
  EXPECT_EQ(scan_faults(ages, status, 0, limits()).faults, 0u);
  status[4] = kOverCurrent | kSaturated;
  const FaultScan s = scan_faults(ages, status, 0, limits());
  EXPECT_EQ(s.faults, mask(Fault::kDriveFault));
  EXPECT_EQ(s.joint, 4);
  EXPECT_EQ(s.detail, kOverCurrent);
}

// Issue 14: a silent IMU, and measured positions and velocities beyond drives.limits,
// are faults of their own, each with its own joint and detail; readings of a stale joint
// are not judged (the stale fault covers it).
TEST(ScanFaults, SilentImuAndJointLimitsAreFaultsWithTheirOwnDetail) {
  FaultScanLimits l = limits();
  l.check_joint_limits = true;
  for (std::size_t j = 0; j < 12; ++j) {
    l.position_lower[j] = -1.0;
    l.position_upper[j] = 1.0;
    l.velocity[j] = 15.0;
  }
  std::array<std::uint32_t, 12> ages{};
  std::array<double, 12> q{}, dq{};
  FaultScanExtra x{q, dq, 2, true};
  EXPECT_EQ(scan_faults(ages, {}, 0, x, l).faults, 0u);
  x.imu_age_ticks = 3;
  q[3] = 1.25;
  dq[7] = -15.5;
  q[9] = 5.0;   // beyond the limit, but joint 9 is stale: not judged
  ages[9] = 4;
  FaultScan s = scan_faults(ages, {}, 11, x, l);
  EXPECT_EQ(s.faults, mask(Fault::kImuStale) | mask(Fault::kPositionLimit) | mask(Fault::kVelocityLimit) |
                          mask(Fault::kDriveStale) | mask(Fault::kOverruns));
  const auto& d = s.details;
  EXPECT_EQ(d[fault_bit(Fault::kImuStale)].detail, 3);
  EXPECT_EQ(d[fault_bit(Fault::kPositionLimit)].joint, 3);
  EXPECT_EQ(d[fault_bit(Fault::kPositionLimit)].detail, 1250);  // mrad
  EXPECT_EQ(d[fault_bit(Fault::kVelocityLimit)].joint, 7);
  EXPECT_EQ(d[fault_bit(Fault::kVelocityLimit)].detail, -15500);  // mrad/s
  EXPECT_EQ(d[fault_bit(Fault::kDriveStale)].joint, 9);
  EXPECT_EQ(d[fault_bit(Fault::kDriveStale)].detail, 4);
  EXPECT_EQ(d[fault_bit(Fault::kOverruns)].joint, -1);  // not joint 9's
  EXPECT_EQ(d[fault_bit(Fault::kOverruns)].detail, 11);
  x.check_imu = false;
  l.check_joint_limits = false;
  s = scan_faults(ages, {}, 0, x, l);
  EXPECT_EQ(s.faults, mask(Fault::kDriveStale));
}

TEST(ScanFaults, KConsecutiveOverrunsAreAFault) {
  const std::array<std::uint32_t, 12> ages{};
  EXPECT_EQ(scan_faults(ages, {}, 9, limits()).faults, 0u);
  EXPECT_EQ(scan_faults(ages, {}, 10, limits()).faults, mask(Fault::kOverruns));
}

// A drive that goes silent: the state machine damps within 10 ms (issue 6).
TEST(ScanFaults, ASilentDriveDampsTheRobotWithinTenMilliseconds) {
  auto events = std::make_unique<EventRing>();
  SafetyMachine sm(test::safety_config(4, 4), events.get());
  std::array<double, test::kJoints> q = test::kLying;
  std::array<std::uint32_t, test::kJoints> ages{};
  std::uint64_t tick = 0;
  sm.begin_tick(++tick, q, 0);
  sm.request(Request::kDamping);
  sm.request(Request::kStandUp);
  while (sm.state() != State::kControl) sm.begin_tick(++tick, q, 0);
  const std::uint64_t last_reply = tick;  // joint 10's last reply
  std::uint64_t damped_at = 0;
  testing::AllocationCounter counter;
  for (int k = 0; k < 20 && damped_at == 0; ++k) {
    ++tick;
    for (auto& a : ages) a = 0;
    ages[10] = static_cast<std::uint32_t>(tick - last_reply);
    const FaultScan s = scan_faults(ages, {}, 0, limits());
    sm.begin_tick(tick, q, s.faults, s.joint, s.detail);
    if (sm.state() == State::kDamping) damped_at = tick;
  }
  EXPECT_EQ(counter.allocations(), 0u);
  ASSERT_NE(damped_at, 0u);
  EXPECT_LE(static_cast<double>(damped_at - last_reply) * 2.5, 10.0);  // [ms] at 400 Hz
  EventRecord e;
  ASSERT_TRUE(events->try_pop(e));
  while (events->try_pop(e)) {
  }
  EXPECT_EQ(e.code, EventCode::kFaultDriveStale);
  EXPECT_EQ(e.joint, 10);  // the fault is named
}

TEST(CommandHold, AVelocityCommandExpiresToZero) {
  CommandHold hold(8);  // 20 ms at 400 Hz
  EXPECT_FALSE(hold.fresh(0));
  EXPECT_EQ(hold.get(0).vx, 0.0);
  hold.set({0.5, -0.1, 0.3}, 100);
  EXPECT_TRUE(hold.fresh(100));
  EXPECT_EQ(hold.get(108).vx, 0.5);
  EXPECT_EQ(hold.get(108).yaw_rate, 0.3);
  EXPECT_FALSE(hold.fresh(109));
  EXPECT_EQ(hold.get(109).vx, 0.0);
  EXPECT_EQ(hold.get(109).vy, 0.0);
  EXPECT_FALSE(hold.fresh(99));  // a tick before it was set
  hold.set({0.2, 0, 0}, 109);
  EXPECT_EQ(hold.get(110).vx, 0.2);
  hold.clear();
  EXPECT_EQ(hold.get(110).vx, 0.0);
}

}  // namespace
}  // namespace legd::daemon
