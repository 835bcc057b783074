// Bus budget: the frame-time model against the platform's CAN timing facts
// (shared/platform/README.md) and a bit-level stuffer, the default configuration's load,
// and the refusal of overloaded and classic configurations. Any host.
#include "legd/drivers/bus_budget.hpp"

#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "legd/config/config.hpp"
#include "legd/testing/paths.hpp"

namespace legd::drivers {
namespace {

double fd_us(std::size_t length, bool worst) {
  return frame_time_us(fd_frame_bits(length, /*brs=*/true, worst), 1e6, 5e6);
}
double classic_us(std::size_t length, bool worst) {
  return frame_time_us(classic_frame_bits(length, worst), 1e6, 1e6);
}

TEST(FrameTime, ClassicMatchesThePlatformFacts) {
  // "Classic CAN 2.0A, 8 data bytes: 111 bits, up to 135 with worst-case stuffing."
  EXPECT_EQ(classic_frame_bits(8, false).nominal, 111u);
  EXPECT_EQ(classic_frame_bits(8, true).nominal, 135u);
  EXPECT_DOUBLE_EQ(classic_us(8, false), 111.0);
  EXPECT_DOUBLE_EQ(classic_us(8, true), 135.0);
  EXPECT_EQ(classic_frame_bits(8, true).data, 0u);
  EXPECT_THROW((void)classic_frame_bits(9, false), std::invalid_argument);
}

TEST(FrameTime, FdMatchesThePlatformFacts) {
  // "CAN FD (1 Mbit/s nominal / 5 Mbit/s data): 8 bytes about 49-57 us, 16 bytes 62-73 us,
  // 64 bytes 140-170 us per frame."
  struct Fact { std::size_t length; double low, high; };
  for (const Fact& fact : {Fact{8, 49, 57}, Fact{16, 62, 73}, Fact{64, 140, 170}}) {
    EXPECT_NEAR(fd_us(fact.length, false), fact.low, 1.0) << fact.length;
    EXPECT_NEAR(fd_us(fact.length, true), fact.high, 1.0) << fact.length;
    EXPECT_LE(fd_us(fact.length, true), fact.high) << fact.length;
  }
  // The data phase carries the payload: more bytes, more data-phase bits only.
  EXPECT_EQ(fd_frame_bits(8, true, false).nominal, fd_frame_bits(64, true, false).nominal);
  // CRC-21 (and one more fixed stuff bit) from 20 bytes on: 5 bits more than CRC-17 would.
  EXPECT_EQ(fd_frame_bits(20, true, false).data - fd_frame_bits(16, true, false).data, 32u + 5u);
  // Without bit rate switch everything goes at the nominal rate.
  const FrameBits slow = fd_frame_bits(16, false, true);
  EXPECT_EQ(slow.data, 0u);
  EXPECT_EQ(slow.nominal, fd_frame_bits(16, true, true).nominal + fd_frame_bits(16, true, true).data);
  EXPECT_THROW((void)fd_frame_bits(9, true, false), std::invalid_argument);
}

// Bit stuffing as a controller does it: after 5 equal bits, one of the opposite value.
std::size_t stuff_bits(const std::vector<int>& bits) {
  std::size_t stuffed = 0;
  int run = 0;
  int last = -1;
  for (int bit : bits) {
    run = bit == last ? run + 1 : 1;
    last = bit;
    if (run == 5) {
      ++stuffed;
      last = 1 - bit;  // the stuff bit starts a new run
      run = 1;
    }
  }
  return stuffed;
}

TEST(FrameTime, WorstCaseStuffingIsTight) {
  std::mt19937 rng(7);
  for (std::size_t length = 0; length <= 8; ++length) {
    const std::size_t stuffed_region = 34 + 8 * length;  // SOF .. CRC of a classic frame
    const std::size_t model =
        classic_frame_bits(length, true).nominal - classic_frame_bits(length, false).nominal;
    // The worst pattern, 00000 1111 0000 1111 ..., reaches the model's count ...
    std::vector<int> worst;
    for (std::size_t i = 0; i < stuffed_region; ++i) worst.push_back(i < 5 ? 0 : ((i - 5) / 4) % 2 == 0);
    EXPECT_EQ(stuff_bits(worst), model) << length;
    // ... and no other sequence exceeds it.
    for (int trial = 0; trial < 2000; ++trial) {
      std::vector<int> bits(stuffed_region);
      const int bias = trial % 4;  // long runs are likelier with a biased source
      for (int& bit : bits) bit = static_cast<int>(rng() % 8) < (bias == 0 ? 4 : 7) ? 0 : 1;
      ASSERT_LE(stuff_bits(bits), model) << length;
    }
  }
}

const config::Config& default_config() {
  static const config::Config config = config::load_config(testing::source_path("config/legd.yaml"));
  return config;
}

TEST(BusBudget, DefaultConfigIsUnder40PercentOnEveryBus) {
  const std::vector<BusLoad> loads = check_bus_budget(default_config());
  ASSERT_EQ(loads.size(), 4u);
  for (const BusLoad& load : loads) {
    EXPECT_LT(load.load_percent, 40.0) << load.bus << ": " << load.describe();
    EXPECT_GT(load.load_percent, 10.0) << load.bus;  // and not absurdly low either
    EXPECT_DOUBLE_EQ(load.period_us, 2500.0);
  }
  // can0 carries the IMU as well: 1 SYNC + 3 commands + 3 drive replies + 1 IMU reply.
  EXPECT_EQ(loads[0].bus, "can0");
  ASSERT_EQ(loads[0].frames.size(), 4u);
  EXPECT_EQ(loads[0].frames[0].what, "SYNC");
  EXPECT_EQ(loads[0].frames[1].count, 3u);
  EXPECT_EQ(loads[0].frames[2].count, 3u);
  EXPECT_EQ(loads[0].frames[3].count, 1u);
  EXPECT_GT(loads[0].load_percent, loads[1].load_percent);
  EXPECT_EQ(loads[1].frames[3].count, 0u);
  // The sum: 8-byte SYNC, 3 x (20-byte command + 16-byte reply), 24-byte IMU reply.
  const double expected = fd_us(8, true) + 3 * (fd_us(20, true) + fd_us(16, true)) + fd_us(24, true);
  EXPECT_DOUBLE_EQ(loads[0].busy_us, expected);
  EXPECT_DOUBLE_EQ(loads[0].load_percent, 100 * expected / 2500);
}

TEST(BusBudget, OverloadedBusIsRefusedWithTheFigures) {
  config::Config config =
      config::load_config(testing::source_path("tests/drivers/data/overloaded_one_bus.yaml"));
  const std::vector<BusLoad> loads = compute_bus_loads(config);
  ASSERT_EQ(loads.size(), 1u);
  EXPECT_GT(loads[0].load_percent, 80.0);
  try {
    (void)check_bus_budget(config);
    FAIL() << "an overloaded bus was accepted";
  } catch (const BusBudgetError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("CAN bus can0"), std::string::npos) << message;
    char load[32];
    std::snprintf(load, sizeof(load), "%.1f %%", loads[0].load_percent);
    EXPECT_NE(message.find(load), std::string::npos) << message;
    EXPECT_NE(message.find("80 % limit"), std::string::npos) << message;
    EXPECT_NE(message.find("12 drive command x 20 B"), std::string::npos) << message;
    EXPECT_NE(message.find("12 drive reply x 16 B"), std::string::npos) << message;
    EXPECT_NE(message.find("1 IMU reply x 24 B"), std::string::npos) << message;
  }
  // The same bus at 5 Mbit/s data rate just fits (79.9 %); at 450 Hz it does not.
  config.can.buses[0].data_bitrate = 5000000;
  const double at_400 = check_bus_budget(config)[0].load_percent;
  EXPECT_GT(at_400, 75.0);
  EXPECT_LT(at_400, 80.0);
  config.loop.rate_hz = 450;
  EXPECT_THROW((void)check_bus_budget(config), BusBudgetError);
  // A stricter limit refuses the default configuration.
  EXPECT_THROW((void)check_bus_budget(default_config(), 20.0), BusBudgetError);
}

TEST(BusBudget, ClassicBusIsRefused) {
  config::Config config = default_config();
  config.can.buses[2].fd = false;
  config.can.buses[2].data_bitrate = config.can.buses[2].nominal_bitrate;
  try {
    (void)compute_bus_loads(config);
    FAIL() << "a classic bus was accepted";
  } catch (const std::invalid_argument& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("can2"), std::string::npos) << message;
    EXPECT_NE(message.find("classic"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace legd::drivers
