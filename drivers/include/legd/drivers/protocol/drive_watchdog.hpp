#pragma once
// The drive-side command path and watchdog, as pure logic (docs/can-protocol.md,
// "Drive watchdog"): what a drive does with the frames it receives and when commands
// stop. The simulated drives (tools/sim) run it; a real drive's firmware does the same.
//
// Each drive control period:
//   1. offer() every frame received in the period: a well-formed command addressed to
//      this drive (decode_drive_command) with a fresh counter (CommandFreshness) becomes
//      the command in force, and the watchdog is fed;
//   2. step() ends the period and returns the command to apply for the next one.
// Without a fresh command for `timeout_periods` periods the drive goes to damping
// (tau = -damping_kd * dq), and after `off_periods` more to off. The trip is latched:
// from then on the drive is not armed and obeys fresh off and damping commands only; an
// active command (freeze, torque, joint impedance) is refused (status "command refused")
// unless it carries the ARM flag, which re-arms the drive and is applied at once. So a
// host that stalled and comes back does not move the robot until it decides to, as with
// moteus's and ODRI's latched timeouts. Entering damping forgets the last counter, so a
// restarted host is obeyed whatever counter it starts from.
// A drive starts in off, not armed, waiting for its first command.
//
// Real-time safe: no allocation, no exception.

#include <chrono>
#include <cstdint>

#include "legd/drivers/can_frame.hpp"
#include "legd/drivers/protocol/freshness.hpp"
#include "legd/drivers/protocol/messages.hpp"

namespace legd::drivers::protocol {

struct WatchdogConfig {
  /// Periods without a fresh command before damping; >= 1.
  std::uint32_t timeout_periods = 8;
  /// Further periods of damping before off; >= 1.
  std::uint32_t off_periods = 400;
  /// [Nm s/rad] the damping the watchdog applies, >= 0.
  double damping_kd = 1.0;
};

/// Whole periods in `timeout` at `period`, rounded up: the watchdog never trips earlier
/// than the timeout. E.g. 20 ms at 2.5 ms gives 8. Precondition: period > 0.
[[nodiscard]] constexpr std::uint32_t periods_in(std::chrono::nanoseconds timeout,
                                                 std::chrono::nanoseconds period) noexcept {
  return static_cast<std::uint32_t>((timeout.count() + period.count() - 1) / period.count());
}

enum class WatchdogState : std::uint8_t {
  kCommanded,  ///< applying the last fresh command
  kDamping,    ///< tripped: damping
  kOff,        ///< tripped (or never commanded): off
};

/// What offer() made of a frame.
enum class CommandVerdict : std::uint8_t {
  kApplied,    ///< fresh and well-formed: in force now
  kIgnored,    ///< not a command for this drive (other id): not an error
  kMalformed,  ///< addressed to this drive but refused by the decoder (see last_decode_status)
  kStale,      ///< well-formed but its counter is not newer than the last applied
  kNotArmed,   ///< fresh and well-formed, but an active mode while not armed, without ARM
};

class DriveWatchdog {
 public:
  DriveWatchdog(std::uint8_t node_id, const WatchdogConfig& config) noexcept
      : node_id_(node_id), config_(config) {
    in_force_ = off_command();
  }

  /// Considers one received frame (step 1 above).
  CommandVerdict offer(const CanFrame& frame) noexcept;

  /// Ends a period (step 2 above): returns the command in force for the next period.
  const DriveCommand& step() noexcept;

  [[nodiscard]] WatchdogState state() const noexcept { return state_; }
  /// Armed: active commands are obeyed (an ARM command since power-up or the last trip).
  [[nodiscard]] bool armed() const noexcept { return armed_; }
  /// The command in force (the last fresh one, or damping / off).
  [[nodiscard]] const DriveCommand& command() const noexcept { return in_force_; }
  /// Whole periods since the last fresh command (saturates).
  [[nodiscard]] std::uint32_t periods_since_command() const noexcept { return silent_; }
  /// The decoder's verdict on the last kMalformed frame.
  [[nodiscard]] DecodeStatus last_decode_status() const noexcept { return last_decode_; }
  [[nodiscard]] std::uint8_t node_id() const noexcept { return node_id_; }
  /// drive_status bits the watchdog contributes: kWatchdogTripped while not armed,
  /// kCommandRejected if the latest command frame for this drive was refused.
  [[nodiscard]] std::uint16_t status_bits() const noexcept;

 private:
  DriveCommand off_command() const noexcept;
  DriveCommand damping_command() const noexcept;

  std::uint8_t node_id_;
  WatchdogConfig config_;
  CommandFreshness freshness_;
  WatchdogState state_ = WatchdogState::kOff;
  DriveCommand in_force_;
  std::uint32_t silent_ = 0;
  bool fed_ = false;
  bool armed_ = false;
  bool last_rejected_ = false;
  DecodeStatus last_decode_ = DecodeStatus::kOk;
};

}  // namespace legd::drivers::protocol
