#pragma once
// The soak's fault injection (tests/soak, docs/testing.md "The soak").
//
// FaultKind is the table of what the soak does to the robot: each kind has a name, a
// rate (episodes started per tick), a length and the reaction the daemon declares for
// it (docs/daemon.md, docs/can-protocol.md). Add a kind by adding a row to kFaultKinds
// and its effect to FaultInjector (frames) or to the soak's loop (drive status bits,
// overruns); the checker's invariants (check.hpp) need no change, since they are stated
// from what the drivers saw, not from which fault was injected.
//
// FaultyBus is a CanBus between the daemon's RobotInterface and the host end of an
// in-memory bus: it passes what the host sends (recording it for the checker, dropping
// drive commands in a command-drop episode) and, on receive, what the simulated robot
// answered, dropped, delayed, duplicated, corrupted, replaced by an old reply, or buried
// in foreign frames. It remembers, per node, the genuine reply of the current tick and
// whether it was handed to the host unchanged within the tick: the truth the checker
// holds the RobotInterface's state against.
//
// Real-time safe after construction (fixed buffers): it runs inside the daemon's
// collect(), which the soak counts allocations in.
#include <array>
#include <cstddef>
#include <cstdint>
#include <random>
#include <span>
#include <vector>

#include "legd/drivers/can_bus.hpp"
#include "legd/drivers/can_frame.hpp"

namespace legd::soak {

enum class FaultKind : std::uint8_t {
  kReplyDrop,        ///< a device's replies lost for 1..2 ticks
  kReplySilence,     ///< a drive silent for 3..60 ticks
  kReplyCorrupt,     ///< one bit of each reply flipped (id, length, format, payload or CRC), 1..2 ticks
  kReplyDelay,       ///< replies handed over 1..15 ticks late, for 1..2 ticks
  kReplyDuplicate,   ///< each reply handed over twice, 1..20 ticks
  kReplyStale,       ///< each reply replaced by the node's reply of 1..200 ticks before, 1..2 ticks
  kForeignBurst,     ///< 1..60 frames from no device of the bus (other ids, formats, nodes; error frames)
  kBusFlood,         ///< 150..400 foreign frames ahead of the replies, 1..3 ticks
  kDriveFaultBit,    ///< a drive reports a bit of daemon.fault_status_bits, 1..100 ticks
  kDriveWarningBit,  ///< a drive reports a status bit that is not a fault, 1..100 ticks
  kOverruns,         ///< the loop reports 1..2 x loop.overrun_limit overruns in a row
  kCommandDrop,      ///< the host's commands to a drive lost for 1..5 ticks (< its watchdog)
  kCount
};
inline constexpr std::size_t kFaultKindCount = static_cast<std::size_t>(FaultKind::kCount);

struct FaultKindInfo {
  FaultKind kind;
  const char* name;      ///< FIGURE soak.faults.<name>
  double rate;           ///< episodes started per tick (the whole robot)
  std::uint32_t min_ticks, max_ticks;  ///< episode length (for kOverruns: the run)
  const char* reaction;  ///< what the daemon declares (docs), for docs/testing.md
};

/// The table. Rates (per tick, whole robot): tolerated faults several times a second;
/// faults that must damp the robot (silence, fault bit, a run of overruns from the limit
/// on, a flood, two lost replies of one node close together) about once in 15 s of
/// robot time, so that most of the run stands and walks.
inline constexpr std::array<FaultKindInfo, kFaultKindCount> kFaultKinds = {{
    {FaultKind::kReplyDrop, "reply_drop", 1e-2, 1, 2, "none: the value is kept, its age grows"},
    {FaultKind::kReplySilence, "reply_silence", 5e-5, 3, 60,
     "DAMPING the tick the age exceeds daemon.max_reply_age_ticks (drive stale)"},
    {FaultKind::kReplyCorrupt, "reply_corrupt", 5e-3, 1, 2,
     "refused (bad checksum / length / id / format), counted: as a drop"},
    {FaultKind::kReplyDelay, "reply_delay", 2e-3, 1, 2,
     "refused (stale counter) when it comes; the tick's reply is missing: as a drop"},
    {FaultKind::kReplyDuplicate, "reply_duplicate", 5e-3, 1, 20, "none: the same value twice"},
    {FaultKind::kReplyStale, "reply_stale", 2e-3, 1, 2, "refused (stale counter): as a drop"},
    {FaultKind::kForeignBurst, "foreign_burst", 1e-2, 1, 1, "refused and counted; nothing changes"},
    {FaultKind::kBusFlood, "bus_flood", 2e-5, 1, 3,
     "replies read late are refused (stale counter); DAMPING once 3 ticks are lost"},
    {FaultKind::kDriveFaultBit, "drive_fault_bit", 2e-5, 1, 100, "DAMPING at its onset (drive fault)"},
    {FaultKind::kDriveWarningBit, "drive_warning_bit", 1e-3, 1, 100, "none"},
    {FaultKind::kOverruns, "overruns", 3e-5, 1, 20,
     "DAMPING when loop.overrun_limit overruns are in a row"},
    {FaultKind::kCommandDrop, "command_drop", 5e-3, 1, 5,
     "none: the drive keeps the command in force (its watchdog: 8 periods)"},
}};

/// Per node of one bus: the truth about this tick's reply.
struct ReplyTruth {
  bool genuine_seen = false;       ///< the simulated device answered this tick
  bool delivered = false;          ///< ...and that answer reached the host unchanged this tick
  drivers::CanFrame genuine;       ///< its answer
};

/// The schedule of episodes and the per-node state the FaultyBuses read. One per run.
class FaultInjector {
 public:
  /// `nodes_per_bus`: the device nodes of each bus; `seed` for everything random here;
  /// `rate_scale` multiplies every rate (0: no faults at all, for a baseline run).
  FaultInjector(std::vector<std::vector<std::uint8_t>> nodes_per_bus, std::uint64_t seed, double rate_scale = 1.0);

  /// Episodes of the frame faults for tick `tick` (call before the tick).
  void plan_tick(std::uint64_t tick);
  /// Counts an episode of a kind handled outside (status bits, overruns).
  void count(FaultKind kind) { ++episodes_[static_cast<std::size_t>(kind)]; }
  [[nodiscard]] std::uint64_t episodes(FaultKind kind) const { return episodes_[static_cast<std::size_t>(kind)]; }
  [[nodiscard]] std::uint64_t frames_affected(FaultKind kind) const { return frames_[static_cast<std::size_t>(kind)]; }
  std::mt19937_64& rng() { return rng_; }
  /// Whether an episode of `kind` starts now (its rate), and a length for it.
  bool starts(FaultKind kind);
  std::uint32_t length(FaultKind kind);

 private:
  friend class FaultyBus;
  // A fault is active at tick t while t < its `until`.
  struct Node {
    std::uint64_t drop_until = 0, silence_until = 0, corrupt_until = 0, delay_until = 0,
                  duplicate_until = 0, stale_until = 0, command_drop_until = 0;
    std::uint32_t delay_ticks = 0, stale_ticks = 0;
  };
  struct Bus {
    std::vector<std::uint8_t> nodes;
    std::array<Node, 128> state{};
    std::uint64_t flood_until = 0;
    std::uint32_t burst = 0;  // foreign frames to add this tick
  };
  Node& random_node(std::size_t& bus);

  std::vector<Bus> buses_;
  double rate_scale_ = 1.0;
  std::uint64_t tick_ = 0;
  std::mt19937_64 rng_;
  std::array<std::uint64_t, kFaultKindCount> episodes_{};
  std::array<std::uint64_t, kFaultKindCount> frames_{};
};

class FaultyBus final : public drivers::CanBus {
 public:
  /// `inner`: the host end of the in-memory pair; `bus`: its index in the injector.
  FaultyBus(drivers::CanBus& inner, FaultInjector& injector, std::size_t bus);

  std::size_t send(std::span<const drivers::CanFrame> frames) noexcept override;
  std::size_t receive(std::span<drivers::CanFrame> out) noexcept override;
  [[nodiscard]] const drivers::BusCounters& counters() const noexcept override { return inner_->counters(); }

  /// What the host sent since the last SYNC it sent (that SYNC first).
  [[nodiscard]] std::span<const drivers::CanFrame> sent() const noexcept { return {sent_.data(), sent_count_}; }
  /// This tick's truth for `node`.
  [[nodiscard]] const ReplyTruth& truth(std::uint8_t node) const noexcept { return truth_[node]; }
  /// Frames waiting for the host (a flood not yet read).
  [[nodiscard]] std::size_t queued() const noexcept { return queue_count_; }

 private:
  struct Entry {
    drivers::CanFrame frame;
    std::uint64_t genuine_tick = 0;  // the tick it is the genuine reply of, 0: not genuine
  };
  struct Delayed {
    std::uint64_t due = 0;
    drivers::CanFrame frame;
  };
  struct Past {
    std::uint64_t tick = 0;
    drivers::CanFrame frame;
  };
  void pull() noexcept;
  void enqueue(const drivers::CanFrame& f, std::uint64_t genuine_tick) noexcept;
  void foreign(std::uint32_t count, FaultKind kind) noexcept;
  bool foreign_frame(drivers::CanFrame& out) noexcept;
  [[nodiscard]] bool acceptable_now(const drivers::CanFrame& f) const noexcept;

  drivers::CanBus* inner_;
  FaultInjector* injector_;
  std::size_t bus_;
  std::uint64_t tick_ = 0;
  bool pulled_ = false;
  std::array<drivers::CanFrame, 128> sent_{};
  std::size_t sent_count_ = 0;
  std::array<ReplyTruth, 128> truth_{};
  std::array<drivers::CanFrame, 64> in_{};
  // The frames for the host, a ring; more than a tick's worth when flooded.
  std::array<Entry, 2048> queue_{};
  std::size_t queue_head_ = 0, queue_count_ = 0;
  std::array<Delayed, 256> delayed_{};
  std::size_t delayed_count_ = 0;
  // Per node: its last 256 genuine replies (for stale replays).
  std::vector<std::array<Past, 256>> history_;  // [slot][tick % 256]
  std::array<std::int16_t, 128> history_of_node_{};
  std::uint64_t overflow_ = 0;
};

}  // namespace legd::soak
