#pragma once
// RobotInterface: the host's side of legd's CAN protocol over all buses of the robot.
// Per tick it sends SYNC and the drive commands, and gathers the drives' and the IMU's
// replies into one RobotState with the age of every signal (docs/can-protocol.md,
// "Host side").
//
// A tick, in the daemon's order:
//   begin_tick()        SYNC(tick) on every bus; every signal's age grows by one tick
//   ... wait until loop.reply_deadline_us ...
//   collect()           decode the replies waiting on every bus
//   ... estimator, controller, validation ...
//   send_commands(cmd)  validate and encode all commands into `next`, then swap and send
//
// A reply is accepted only if it is well-formed (decode_*: format, id, length, CRC,
// mode), comes from a node the configuration puts on that bus, and echoes this tick's
// SYNC counter. A missing or rejected reply leaves its signal as it was: the value is
// kept and its age keeps growing; nothing is ever zeroed. Rejected frames are counted
// per bus, node and reason.
//
// Life cycle: construct at configure time (allocates, may throw); begin_tick, collect,
// send_commands and the accessors are real-time safe: no allocation, exception, lock,
// log or system call other than the buses' own send() and receive(). One thread.

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "legd/drivers/can_bus.hpp"
#include "legd/drivers/can_frame.hpp"
#include "legd/drivers/protocol/messages.hpp"

namespace legd::config {
struct Config;
}

namespace legd::drivers {

/// Most joints a RobotInterface handles (RobotState is a fixed-size value).
inline constexpr std::size_t kMaxJoints = 32;

/// Age of a signal never received.
inline constexpr std::uint32_t kNeverReceived = std::numeric_limits<std::uint32_t>::max();

/// What the host asks of one drive (DriveCommand without the counter, which the
/// interface keeps). Fields a mode does not use are ignored (see DriveCommand).
struct JointCommand {
  protocol::Mode mode = protocol::Mode::kOff;
  double torque = 0.0;    ///< [Nm] feed-forward
  double position = 0.0;  ///< [rad] q_des (joint impedance)
  double velocity = 0.0;  ///< [rad/s] dq_des (joint impedance)
  double kp = 0.0;        ///< [Nm/rad] (joint impedance)
  double kd = 0.0;        ///< [Nm s/rad] (damping, joint impedance)
  /// ARM flag: re-arms a drive whose watchdog tripped (docs/can-protocol.md, "Re-arm").
  /// Only on the host's explicit decision.
  bool arm = false;
};

struct JointSignal {
  protocol::DriveState state;           ///< the last accepted reply
  std::uint32_t age_ticks = kNeverReceived;  ///< ticks since it was accepted (0: this tick)
};

struct ImuSignal {
  protocol::ImuState state;             ///< the last accepted reply
  std::uint32_t age_ticks = kNeverReceived;
};

/// The robot as the last accepted replies describe it. Trivially copyable.
struct RobotState {
  std::uint32_t tick = 0;       ///< the tick of the last SYNC (0 before the first)
  std::size_t num_joints = 0;   ///< joints in use (joint order)
  std::array<JointSignal, kMaxJoints> joints{};
  ImuSignal imu;
};

/// Why a received frame was not accepted.
enum class RejectReason : std::uint8_t {
  kBadChecksum = 0,
  kWrongLength,
  kUnknownId,     ///< not a reply, or from a node this bus does not have
  kStaleCounter,  ///< does not echo this tick's SYNC counter
  kUnknownMode,
  kWrongFormat,   ///< classic frame, extended identifier
};
inline constexpr std::size_t kRejectReasonCount = 6;
[[nodiscard]] const char* to_string(RejectReason reason) noexcept;

/// Per node of one bus: replies accepted and frames rejected by reason. Frames with an
/// extended identifier count under node 0.
struct NodeCounters {
  std::uint64_t accepted = 0;
  std::array<std::uint64_t, kRejectReasonCount> rejected{};
  [[nodiscard]] std::uint64_t rejected_for(RejectReason reason) const noexcept {
    return rejected[static_cast<std::size_t>(reason)];
  }
};

/// Why send_commands() refused a set of commands.
enum class CommandError : std::uint8_t {
  kNone = 0,
  kWrongCount,     ///< commands.size() != number of joints
  kNotFinite,      ///< NaN or infinity in a field the mode uses
  kOutOfRange,     ///< a value the protocol cannot carry (or kp, kd < 0)
  kUnknownMode,
  kTorqueLimit,    ///< |torque| above drives.limits.torque of that joint
  kPositionLimit,  ///< q_des outside drives.limits.position of that joint
};
[[nodiscard]] const char* to_string(CommandError error) noexcept;

struct CommandResult {
  CommandError error = CommandError::kNone;
  std::size_t joint = 0;        ///< the first joint refused (if error)
  std::size_t frames_sent = 0;  ///< frames the buses accepted
  [[nodiscard]] bool ok() const noexcept { return error == CommandError::kNone; }
};

class RobotInterface {
 public:
  /// `buses[i]` carries config.can.buses[i]; they must outlive the interface.
  /// Not real-time safe. @throws std::invalid_argument wrong number of buses, a null bus,
  /// more than kMaxJoints joints.
  RobotInterface(const config::Config& config, std::span<CanBus* const> buses);

  /// Starts a tick: tick + 1, ages + 1, SYNC on every bus. @return SYNC frames sent.
  std::size_t begin_tick() noexcept;

  /// Receives and decodes what is waiting on every bus (at most a few receive() calls
  /// per bus; what is left is read, and found stale, next tick).
  /// @return replies accepted.
  std::size_t collect() noexcept;

  /// Validates `commands` (one per joint, joint order) into the `next` buffer; if all
  /// pass, swaps it in and sends every bus's commands. If any is refused nothing is sent,
  /// the counters do not advance and the previous buffer stays in force (the drives'
  /// watchdogs act if this repeats).
  CommandResult send_commands(std::span<const JointCommand> commands) noexcept;

  [[nodiscard]] const RobotState& state() const noexcept { return state_; }
  /// Age [us] of an age in ticks at the configured rate; infinity for kNeverReceived.
  [[nodiscard]] double age_us(std::uint32_t age_ticks) const noexcept;
  /// The commands last sent (the `current` buffer), joint order.
  [[nodiscard]] std::span<const JointCommand> last_commands() const noexcept;
  /// The counter of the command last sent to `joint`.
  [[nodiscard]] std::uint8_t command_counter(std::size_t joint) const noexcept {
    return counters_[joint];
  }
  /// Counters of node `node_id` (0..127) on bus `bus`.
  [[nodiscard]] const NodeCounters& node_counters(std::size_t bus, std::uint8_t node_id) const noexcept;
  /// Frames rejected for `reason`, all buses and nodes.
  [[nodiscard]] std::uint64_t rejected_total(RejectReason reason) const noexcept;
  /// send_commands() calls refused.
  [[nodiscard]] std::uint64_t commands_refused() const noexcept { return commands_refused_; }
  [[nodiscard]] std::size_t num_buses() const noexcept { return buses_.size(); }
  /// The transport's counters of bus `bus` (< num_buses()). Real-time safe.
  [[nodiscard]] const BusCounters& bus_counters(std::size_t bus) const noexcept {
    return buses_[bus].bus->counters();
  }
  /// Command frames a send_commands() call sends when all goes well (one per joint).
  [[nodiscard]] std::size_t command_frames() const noexcept { return state_.num_joints; }

 private:
  struct Slot {
    enum Kind : std::uint8_t { kNone, kJoint, kImu } kind = kNone;
    std::uint8_t index = 0;  // joint index for kJoint
  };
  struct Bus {
    CanBus* bus = nullptr;
    std::array<Slot, 128> nodes{};
    std::array<NodeCounters, 128> counters{};
    std::size_t first = 0;  // its commands: frames [first, first + count) of a buffer
    std::size_t count = 0;
  };
  struct Limits {
    double torque = 0.0;
    double position_lower = 0.0;
    double position_upper = 0.0;
  };
  struct CommandBuffer {
    std::array<JointCommand, kMaxJoints> commands{};
    std::array<CanFrame, kMaxJoints> frames{};  // grouped by bus
  };

  /// @return true if accepted.
  bool handle(Bus& bus, const CanFrame& frame) noexcept;
  bool reject(Bus& bus, std::uint8_t node, RejectReason reason) noexcept;

  std::vector<Bus> buses_;
  std::vector<CanFrame> rx_;  // receive scratch, sized at configure
  std::array<Limits, kMaxJoints> limits_{};
  std::array<std::uint8_t, kMaxJoints> node_of_joint_{};
  std::array<std::size_t, kMaxJoints> frame_of_joint_{};  // index in CommandBuffer::frames
  std::array<std::uint8_t, kMaxJoints> counters_{};
  std::array<CommandBuffer, 2> buffers_{};
  std::size_t current_ = 0;  // buffers_[current_]: sent; buffers_[1 - current_]: next
  RobotState state_;
  double period_us_ = 0.0;
  std::uint64_t commands_refused_ = 0;
  NodeCounters none_;  // returned for an out-of-range query
};

}  // namespace legd::drivers
