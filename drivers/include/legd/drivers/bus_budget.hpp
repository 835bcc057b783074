#pragma once
// Bus budget: each CAN bus's worst-case load per tick, from the configuration
// (docs/can-protocol.md, "Bus budget").
//
// Per tick, every bus carries one SYNC, a command and a reply per drive on it, and the
// IMU's reply if the IMU is on it. Frame times use worst-case bit stuffing: classic CAN
// at the nominal bit rate; CAN FD with bit rate switch, the arbitration and end phases at
// the nominal rate and the data phase (ESI, DLC, data, stuff count, CRC-17/21 and their
// fixed stuff bits) at the data rate.
//
// Not real-time safe: configure-time code (allocates, throws).

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace legd::config {
struct Config;
}

namespace legd::drivers {

/// Bits of one frame with an 11-bit identifier, by the rate they go at.
struct FrameBits {
  std::uint32_t nominal = 0;  ///< bits at the nominal (arbitration) bit rate
  std::uint32_t data = 0;     ///< bits at the data bit rate (CAN FD with BRS only)
};

/// A classic CAN 2.0A frame of `length` (0..8) bytes, from SOF to the end of the
/// 3-bit interframe space; `worst_case` adds the most stuff bits the frame can need.
/// 8 bytes: 111 bits, 135 worst case.
[[nodiscard]] FrameBits classic_frame_bits(std::size_t length, bool worst_case);

/// A CAN FD frame of `length` bytes (a valid FD length) with an 11-bit identifier,
/// including the interframe space; with `brs` the data phase goes at the data rate.
[[nodiscard]] FrameBits fd_frame_bits(std::size_t length, bool brs, bool worst_case);

/// The time [us] `bits` take at these bit rates [bit/s].
[[nodiscard]] double frame_time_us(const FrameBits& bits, double nominal_bitrate,
                                   double data_bitrate);

/// Frames of one kind a bus carries per tick.
struct FrameGroup {
  std::string what;        ///< "SYNC", "drive command", "drive reply", "IMU reply"
  std::size_t count = 0;   ///< frames per tick
  std::size_t length = 0;  ///< [bytes] payload of each
  double time_us = 0.0;    ///< [us] worst-case time of one frame
};

struct BusLoad {
  std::string bus;                 ///< the bus's name in the configuration
  bool fd = true;
  double nominal_bitrate = 0.0;    ///< [bit/s]
  double data_bitrate = 0.0;       ///< [bit/s]
  std::vector<FrameGroup> frames;  ///< what the bus carries per tick
  double busy_us = 0.0;            ///< [us] worst-case bus time per tick
  double period_us = 0.0;          ///< [us] the tick period
  double load_percent = 0.0;       ///< 100 * busy_us / period_us

  /// "1 SYNC x 8 B (56.6 us) + 3 drive command x 20 B (81.6 us) + ... = 524.0 us".
  [[nodiscard]] std::string describe() const;
};

/// The load limit above which a configuration is refused [%].
inline constexpr double kBusLoadLimitPercent = 80.0;

/// The worst-case load of every bus of `config`, in the configuration's order.
/// @throws std::invalid_argument a classic (fd: false) bus: legd's protocol sends 16- to
///         24-byte CAN FD frames, which classic CAN cannot carry.
[[nodiscard]] std::vector<BusLoad> compute_bus_loads(const config::Config& config);

/// Thrown by check_bus_budget: names the bus, its load and its frames.
class BusBudgetError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// compute_bus_loads(), then refuses the configuration if any bus is above
/// `limit_percent`. @throws BusBudgetError for the first such bus, e.g. "CAN bus can0:
/// worst-case load 85.4 % of the 2500 us tick (400 Hz) is over the 80 % limit: 1 SYNC x 8 B
/// (56.6 us) + ...". @return the loads.
std::vector<BusLoad> check_bus_budget(const config::Config& config,
                                      double limit_percent = kBusLoadLimitPercent);

}  // namespace legd::drivers
