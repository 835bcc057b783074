#pragma once
// SimCanRobot: the simulated robot (legd::sim::SimRobot) behind legd's CAN protocol, on
// the devices' ends of the robot's buses. Each simulated drive runs the drive-side
// command path (protocol::DriveWatchdog: decode, freshness, watchdog) and answers every
// SYNC on its configured bus with its state; the IMU does the same on its bus.
// docs/simulation.md ("Simulated robot on the bus") describes the design.
//
// Lock step: the physics advances one tick, SimRobot::step(period), when a SYNC with a
// new tick number arrives (the first bus to bring it; the others' SYNCs of the same tick
// are answered from the same sample). The simulated robot therefore runs on the host's
// clock: deterministic, and as fast as the host syncs. Per tick, in order:
//   1. every command received before the SYNC is offered to its drive's watchdog;
//   2. each watchdog ends its period (step()), the command in force is given to the drive
//      model (SimRobot::set_command), and the physics advances one period;
//   3. each SYNC of that tick is answered with the drives' and IMU's readings.
// Free running (set_lock_step(false)): SYNCs never step; the owner calls advance() on its
// own clock and SYNCs are answered with the latest sample.
//
// Misbehaviour for tests, per node (NodeFaults): drop replies, delay them by k ticks,
// corrupt them (bad checksum), fall silent from a tick on, report fault bits.
//
// Life cycle: construction allocates and may throw; serve(), advance() and the setters
// do not allocate. Not thread-safe: one thread serves all buses.

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "legd/drivers/can_bus.hpp"
#include "legd/drivers/protocol/drive_watchdog.hpp"
#include "legd/drivers/protocol/messages.hpp"
#include "legd/sim/sim_robot.hpp"

namespace legd::config {
struct Config;
}

namespace legd::sim_can {

/// Misbehaviour of one node (a drive or the IMU). Default: behaves.
struct NodeFaults {
  /// Drop the reply to every SYNC whose tick is a multiple of this; 1 drops all, 0 none.
  std::uint32_t drop_every = 0;
  /// Send each reply this many ticks late (at the SYNC `delay_ticks` later), still
  /// carrying its own tick's counter; at most kMaxDelayTicks.
  std::uint32_t delay_ticks = 0;
  /// Flip a payload byte after the CRC: the host sees a bad checksum.
  bool corrupt = false;
  /// No reply to any SYNC with a tick >= this (commands are still received).
  std::uint32_t silent_from_tick = std::numeric_limits<std::uint32_t>::max();
  /// Extra status bits ORed into every reply (drive_status / imu_status bits).
  std::uint16_t status_bits = 0;
};
inline constexpr std::uint32_t kMaxDelayTicks = 15;

struct SimCanOptions {
  /// Watchdog periods before damping; 0: from drives.watchdog_timeout_ms at loop.rate_hz.
  std::uint32_t watchdog_timeout_periods = 0;
  /// Periods of damping before off.
  std::uint32_t watchdog_off_periods = 400;
  /// [degC] winding temperature every drive reports.
  std::int8_t temperature = 35;
  /// Lock step: SYNCs of a new tick after this many physics ticks are not answered (and
  /// counted in syncs_ignored), so a run ends after a whole last tick. 0: no limit.
  std::uint64_t max_ticks = 0;
};

/// Drive-side verdicts on the frames received, per drive and in total.
struct DriveCounters {
  std::uint64_t applied = 0;       ///< fresh, well-formed commands
  std::uint64_t stale = 0;         ///< well-formed, counter not newer
  std::uint64_t not_armed = 0;     ///< an active mode while not armed, without ARM (refused)
  std::uint64_t malformed = 0;     ///< refused by the decoder (by reason below)
  /// By protocol::DecodeStatus (index = its value): kBadChecksum, kWrongLength, ...
  std::array<std::uint64_t, 8> by_decode_status{};
  [[nodiscard]] std::uint64_t rejected(drivers::protocol::DecodeStatus status) const noexcept {
    return by_decode_status[static_cast<std::size_t>(status)];
  }
};

struct SimCanCounters {
  std::uint64_t ticks = 0;           ///< physics ticks (lock step: new SYNC ticks)
  std::uint64_t syncs_served = 0;    ///< SYNC frames answered, all buses
  std::uint64_t bad_syncs = 0;       ///< SYNC id, refused by decode_sync
  std::uint64_t syncs_ignored = 0;   ///< new ticks beyond SimCanOptions::max_ticks
  std::uint64_t unknown_id = 0;      ///< command for a node not on that bus, or another function
  std::uint64_t replies_sent = 0;    ///< reply frames the buses accepted
  std::uint64_t replies_dropped = 0; ///< by drop_every / silent_from_tick
  std::uint64_t replies_corrupted = 0;
  std::uint64_t replies_delayed = 0;
  std::uint64_t encode_failures = 0; ///< a reading the protocol cannot carry: not sent
  DriveCounters drives;              ///< sum over the drives
};

/// Mode of the protocol -> the simulated drive's command.
sim::JointCommand to_sim_command(const drivers::protocol::DriveCommand& command);

class SimCanRobot {
 public:
  /// `robot` and `buses` (buses[i] is config.can.buses[i], the devices' end) must
  /// outlive this object. @throws std::invalid_argument wrong bus count, a null bus, a
  /// joint count other than sim::kNumJoints.
  SimCanRobot(const config::Config& config, sim::SimRobot& robot,
              std::span<drivers::CanBus* const> buses, const SimCanOptions& options = {});

  /// Reads every frame waiting on every bus and handles them in order (lock step: a
  /// SYNC of a new tick steps the physics). @return SYNCs answered.
  std::size_t serve() noexcept;

  /// Free running: ends one period for every drive and steps the physics one tick.
  /// (In lock step serve() calls it.)
  void advance() noexcept;
  void set_lock_step(bool lock_step) noexcept { lock_step_ = lock_step; }

  void set_drive_faults(std::size_t joint, const NodeFaults& faults) noexcept;
  void set_imu_faults(const NodeFaults& faults) noexcept;

  [[nodiscard]] const SimCanCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const DriveCounters& drive_counters(std::size_t joint) const noexcept {
    return drives_[joint].counters;
  }
  [[nodiscard]] const drivers::protocol::DriveWatchdog& watchdog(std::size_t joint) const noexcept {
    return drives_[joint].watchdog;
  }
  [[nodiscard]] const drivers::protocol::WatchdogConfig& watchdog_config(std::size_t joint) const noexcept {
    return drives_[joint].config;
  }
  [[nodiscard]] const sim::SimRobot& robot() const noexcept { return *robot_; }
  /// The tick number of the last SYNC that stepped the physics.
  [[nodiscard]] std::uint32_t tick() const noexcept { return tick_; }

 private:
  struct Drive {
    Drive(std::size_t j, std::uint8_t n, const drivers::protocol::WatchdogConfig& c) noexcept
        : joint(j), node(n), config(c), watchdog(n, c) {}
    std::size_t joint = 0;
    std::uint8_t node = 0;
    drivers::protocol::WatchdogConfig config;
    drivers::protocol::DriveWatchdog watchdog;
    NodeFaults faults;
    DriveCounters counters;
  };
  struct Delayed {
    std::uint32_t due = 0;  // the tick at whose SYNC it goes out
    drivers::CanFrame frame;
  };
  struct Bus {
    drivers::CanBus* bus = nullptr;
    std::vector<std::size_t> drives;  // indices into drives_
    bool imu = false;
    std::array<std::int16_t, 128> drive_of_node{};  // node -> drives_ index, -1 none
    std::vector<drivers::CanFrame> rx;  // frames received, not handled yet
    std::size_t rx_begin = 0;
    std::size_t rx_end = 0;
    std::array<Delayed, 64> delayed{};
    std::size_t delayed_count = 0;
  };

  void receive_all() noexcept;
  /// Handles bus frames up to (not including) the next SYNC; @return true if a SYNC waits.
  bool handle_until_sync(Bus& bus) noexcept;
  void offer(Bus& bus, const drivers::CanFrame& frame) noexcept;
  void answer(Bus& bus, std::uint32_t tick) noexcept;
  /// Applies a node's faults to its encoded reply and queues it; false if dropped.
  void emit(Bus& bus, const NodeFaults& faults, std::uint32_t tick, drivers::CanFrame& frame,
            std::size_t& count) noexcept;

  const config::Config* config_;
  sim::SimRobot* robot_;
  SimCanOptions options_;
  std::vector<Drive> drives_;
  std::vector<Bus> buses_;
  std::uint8_t imu_node_ = 0;
  NodeFaults imu_faults_;
  std::array<drivers::CanFrame, 64> tx_{};
  std::uint32_t tick_ = 0;
  bool stepped_ = false;  // a tick has been stepped (tick_ is meaningful)
  bool lock_step_ = true;
  SimCanCounters counters_;
};

}  // namespace legd::sim_can
