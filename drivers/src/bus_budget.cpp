// Bus budget: worst-case frame times and per-bus load (legd/drivers/bus_budget.hpp).
#include "legd/drivers/bus_budget.hpp"

#include <algorithm>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <utility>

#include "legd/config/config.hpp"
#include "legd/drivers/can_frame.hpp"
#include "legd/drivers/protocol/messages.hpp"

namespace legd::drivers {
namespace {

// Worst-case dynamic stuff bits of `bits` stuffed bits: one after the first 5 equal
// bits, then one per 4 more (the stuff bit itself starts the next run).
std::uint32_t worst_stuff_bits(std::uint32_t bits) { return bits == 0 ? 0 : (bits - 1) / 4; }

std::string format(const char* pattern, double a, double b = 0.0, double c = 0.0) {
  char text[160];
  std::snprintf(text, sizeof(text), pattern, a, b, c);
  return text;
}

}  // namespace

FrameBits classic_frame_bits(std::size_t length, bool worst_case) {
  if (length > kCanMaxLength) throw std::invalid_argument("classic CAN frame longer than 8 bytes");
  const auto data = static_cast<std::uint32_t>(8 * length);
  // SOF 1, id 11, RTR 1, IDE 1, r0 1, DLC 4, data, CRC 15: subject to stuffing.
  const std::uint32_t stuffed = 34 + data;
  // CRC delimiter 1, ACK slot 1, ACK delimiter 1, EOF 7, interframe space 3.
  FrameBits bits;
  bits.nominal = stuffed + 13 + (worst_case ? worst_stuff_bits(stuffed) : 0);
  return bits;
}

FrameBits fd_frame_bits(std::size_t length, bool brs, bool worst_case) {
  if (!is_valid_fd_length(length)) throw std::invalid_argument("not a valid CAN FD length");
  const auto data = static_cast<std::uint32_t>(8 * length);
  // Arbitration phase: SOF 1, id 11, RRS 1, IDE 1, FDF 1, res 1, BRS 1 (the switch is at
  // BRS's sample point; counted at the nominal rate).
  constexpr std::uint32_t kArbitration = 17;
  // Data phase: ESI 1, DLC 4, data; then stuff count 4 (3 bits + parity) and CRC-17
  // (up to 16 bytes) or CRC-21, with a fixed stuff bit before the stuff count and after
  // every 4 bits of stuff count and CRC.
  const std::uint32_t dynamic_data = 5 + data;
  const std::uint32_t crc = length <= 16 ? 17 : 21;
  const std::uint32_t fixed_stuff = 1 + (4 + crc) / 4;  // 6 for CRC-17, 7 for CRC-21
  const std::uint32_t data_phase = dynamic_data + 4 + crc + fixed_stuff;
  // End, back at the nominal rate: CRC delimiter 1 (counted nominal), ACK slot 1, ACK
  // delimiter 1, EOF 7, interframe space 3.
  constexpr std::uint32_t kEnd = 13;

  std::uint32_t stuff_nominal = 0;
  std::uint32_t stuff_data = 0;
  if (worst_case) {
    // Dynamic stuffing runs from SOF to the end of the data field across the switch.
    const std::uint32_t total = worst_stuff_bits(kArbitration + dynamic_data);
    stuff_nominal = std::min(total, worst_stuff_bits(kArbitration));
    stuff_data = total - stuff_nominal;
  }
  FrameBits bits;
  bits.nominal = kArbitration + kEnd + stuff_nominal;
  bits.data = data_phase + stuff_data;
  if (!brs) {
    bits.nominal += bits.data;
    bits.data = 0;
  }
  return bits;
}

double frame_time_us(const FrameBits& bits, double nominal_bitrate, double data_bitrate) {
  double time = static_cast<double>(bits.nominal) / nominal_bitrate;
  if (bits.data > 0) time += static_cast<double>(bits.data) / data_bitrate;
  return time * 1e6;
}

std::string BusLoad::describe() const {
  std::string text;
  for (const FrameGroup& group : frames) {
    if (group.count == 0) continue;
    if (!text.empty()) text += " + ";
    text += std::to_string(group.count) + " " + group.what + " x " +
            std::to_string(group.length) + " B" + format(" (%.1f us)", group.time_us);
  }
  return text + format(" = %.1f us", busy_us);
}

std::vector<BusLoad> compute_bus_loads(const config::Config& config) {
  if (config.loop.rate_hz <= 0) throw std::invalid_argument("loop.rate_hz must be > 0");
  const double period_us = 1e6 / config.loop.rate_hz;
  std::vector<BusLoad> loads;
  for (const config::CanBus& bus : config.can.buses) {
    if (!bus.fd) {
      throw std::invalid_argument(
          "CAN bus " + bus.name +
          " is classic CAN (fd: false), but legd's protocol sends CAN FD frames of " +
          std::to_string(protocol::kDriveStateLength) + " to " +
          std::to_string(protocol::kImuStateLength) +
          " bytes, which do not fit classic CAN's 8 (docs/can-protocol.md)");
    }
    BusLoad load;
    load.bus = bus.name;
    load.fd = bus.fd;
    load.nominal_bitrate = bus.nominal_bitrate;
    load.data_bitrate = bus.data_bitrate;
    load.period_us = period_us;
    const std::size_t drives = bus.joints.size();
    const auto add = [&](const char* what, std::size_t count, std::size_t length) {
      FrameGroup group{what, count, length,
                       frame_time_us(fd_frame_bits(length, /*brs=*/true, /*worst_case=*/true),
                                     load.nominal_bitrate, load.data_bitrate)};
      load.busy_us += static_cast<double>(count) * group.time_us;
      load.frames.push_back(group);
    };
    add("SYNC", 1, protocol::kSyncLength);
    add("drive command", drives, protocol::kDriveCommandLength);
    add("drive reply", drives, protocol::kDriveStateLength);
    add("IMU reply", bus.has_imu ? 1 : 0, protocol::kImuStateLength);
    load.load_percent = 100.0 * load.busy_us / period_us;
    loads.push_back(std::move(load));
  }
  return loads;
}

std::vector<BusLoad> check_bus_budget(const config::Config& config, double limit_percent) {
  std::vector<BusLoad> loads = compute_bus_loads(config);
  for (const BusLoad& load : loads) {
    if (load.load_percent > limit_percent) {
      throw BusBudgetError(
          "CAN bus " + load.bus +
          format(": worst-case load %.1f %% of the %.0f us tick", load.load_percent,
                 load.period_us) +
          " (" + std::to_string(config.loop.rate_hz) + " Hz)" +
          format(" is over the %.0f %% limit", limit_percent) + format(" (%.0f/%.0f kbit/s): ",
                 load.nominal_bitrate / 1e3, load.data_bitrate / 1e3) +
          load.describe());
    }
  }
  return loads;
}

}  // namespace legd::drivers
