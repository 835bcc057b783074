// The drive-side command path and watchdog (legd/drivers/protocol/drive_watchdog.hpp).
#include "legd/drivers/protocol/drive_watchdog.hpp"

#include <limits>

namespace legd::drivers::protocol {

DriveCommand DriveWatchdog::off_command() const noexcept {
  DriveCommand command;
  command.counter = freshness_.last();
  command.mode = Mode::kOff;
  return command;
}

DriveCommand DriveWatchdog::damping_command() const noexcept {
  DriveCommand command = off_command();
  command.mode = Mode::kDamping;
  command.kd = config_.damping_kd;
  return command;
}

CommandVerdict DriveWatchdog::offer(const CanFrame& frame) noexcept {
  // Only frames with this drive's command identifier concern it; all others (SYNC,
  // other drives' commands, replies) pass by.
  if (frame.extended || frame.error || frame.id != make_id(Function::kDriveCommand, node_id_)) {
    return CommandVerdict::kIgnored;
  }
  DriveCommand command;
  const DecodeStatus status = decode_drive_command(frame, node_id_, command);
  if (status != DecodeStatus::kOk) {
    last_decode_ = status;
    last_rejected_ = true;
    return CommandVerdict::kMalformed;
  }
  if (!freshness_.accept(command.counter)) {
    last_rejected_ = true;
    return CommandVerdict::kStale;
  }
  // Latched: after a trip (and from power-up) only off and damping until an ARM.
  const bool active = command.mode != Mode::kOff && command.mode != Mode::kDamping;
  if (command.arm) armed_ = true;
  if (active && !armed_) {
    last_rejected_ = true;
    silent_ = 0;  // the host is there: the watchdog is fed, the command is not obeyed
    fed_ = true;  // (the mode in force, off or damping, stays)
    return CommandVerdict::kNotArmed;
  }
  last_rejected_ = false;
  in_force_ = command;
  state_ = WatchdogState::kCommanded;
  silent_ = 0;
  fed_ = true;
  return CommandVerdict::kApplied;
}

const DriveCommand& DriveWatchdog::step() noexcept {
  if (fed_) {
    fed_ = false;
    return in_force_;
  }
  if (silent_ < std::numeric_limits<std::uint32_t>::max()) ++silent_;
  if (state_ == WatchdogState::kCommanded && silent_ >= config_.timeout_periods) {
    state_ = WatchdogState::kDamping;
    armed_ = false;  // latched until an ARM
    freshness_.reset();
    in_force_ = damping_command();
  }
  if (state_ == WatchdogState::kDamping &&
      silent_ - config_.timeout_periods >= config_.off_periods) {
    state_ = WatchdogState::kOff;
    in_force_ = off_command();
  }
  return in_force_;
}

std::uint16_t DriveWatchdog::status_bits() const noexcept {
  std::uint16_t bits = 0;
  if (!armed_) bits |= drive_status::kWatchdogTripped;
  if (last_rejected_) bits |= drive_status::kCommandRejected;
  return bits;
}

}  // namespace legd::drivers::protocol
