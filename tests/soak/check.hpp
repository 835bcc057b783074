#pragma once
// The soak's invariants, checked after every tick (docs/testing.md, "The soak"). Each is
// stated from what the buses carried and the drivers saw, never from which fault was
// injected, so a new fault kind needs no new check:
//   frames         per bus exactly one SYNC (this tick) and one command per drive, nothing else
//   limits         every command decodes (finite by construction), |tau| and q_des within
//                  drives.limits, its counter one above the drive's last
//   modes          the commands are those of the state after the tick (IDLE off; DAMPING
//                  and ESTOP damping with the configured kd; STAND_UP and SIT_DOWN joint
//                  impedance with the stand-up gains and no feed-forward; CONTROL torque or
//                  impedance within the torque rate limit from the previous CONTROL tick)
//   replies        a joint (the IMU) has age 0 exactly when its device's reply of this tick
//                  reached the host unchanged, and then holds exactly that reply: no drop,
//                  corruption, delay, duplicate, old frame or foreign frame is taken as fresh
//   plugin_input   the controller's input is the drivers' latest values, a joint valid only
//                  while its age <= daemon.max_reply_age_ticks, all valid in CONTROL
//   faults         the fault levels (stale, drive fault bits, overruns) computed here equal
//                  the daemon's; with any level set the robot is not moving (IDLE, DAMPING
//                  or ESTOP) in that same tick; a fault event only with its level set
//   transitions    only the documented ones; CONTROL only from STAND_UP; ESTOP left only
//                  on CLEAR_ESTOP
//   allocations    none in the daemon's calls of the tick
// Not real-time safe (test code; it runs between ticks).
#include <array>
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "faults.hpp"
#include "legd/config/config.hpp"
#include "legd/daemon/app/daemon.hpp"
#include "legd/drivers/robot_interface.hpp"

namespace legd::soak {

struct TickContext {
  std::uint64_t tick = 0;
  daemon::State before = daemon::State::kIdle;
  std::uint32_t overruns = 0;            ///< the run of overruns reported this tick
  bool clear_estop_requested = false;    ///< the operator asked for CLEAR_ESTOP this tick
  std::size_t allocations = 0;           ///< heap allocations in the daemon's calls
  std::span<const daemon::EventRecord> events;  ///< what the tick recorded
};

class Checker {
 public:
  Checker(const config::Config& config, const drivers::RobotInterface& robot, const daemon::DaemonCore& core,
          std::span<FaultyBus* const> buses);

  void check(const TickContext& c);

  [[nodiscard]] std::uint64_t violations() const { return violations_; }
  /// Violations per invariant name (only those with any).
  [[nodiscard]] const std::map<std::string, std::uint64_t>& by_invariant() const { return by_name_; }
  /// The first violations, as text (tick and what).
  [[nodiscard]] const std::vector<std::string>& first() const { return first_; }
  [[nodiscard]] std::uint64_t fault_ticks() const { return fault_ticks_; }
  [[nodiscard]] std::uint64_t fault_events() const { return fault_events_; }
  [[nodiscard]] std::uint64_t commands_checked() const { return commands_checked_; }
  [[nodiscard]] std::uint64_t replies_checked() const { return replies_checked_; }

 private:
  void fail(const char* invariant, std::uint64_t tick, const std::string& what);
  void check_frames(const TickContext& c, daemon::State after);
  void check_replies(const TickContext& c);
  daemon::FaultMask check_faults(const TickContext& c, daemon::State after);
  void check_transition(const TickContext& c, daemon::State after);

  const config::Config& config_;
  const drivers::RobotInterface& robot_;
  const daemon::DaemonCore& core_;
  std::vector<FaultyBus*> buses_;
  std::vector<std::uint8_t> node_of_joint_;
  // Per joint: the last command's counter and torque, and whether it came from CONTROL.
  std::array<int, drivers::kMaxJoints> last_counter_{};
  std::array<double, drivers::kMaxJoints> last_tau_{};
  bool last_was_control_ = false;
  std::uint64_t violations_ = 0;
  std::map<std::string, std::uint64_t> by_name_;
  std::vector<std::string> first_;
  std::uint64_t fault_ticks_ = 0, fault_events_ = 0, commands_checked_ = 0, replies_checked_ = 0;
};

}  // namespace legd::soak
