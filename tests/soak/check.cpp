// The soak's invariants (check.hpp).
#include "check.hpp"

#include <cmath>
#include <cstdio>
#include <fmt/format.h>

#include "legd/drivers/protocol/ids.hpp"
#include "legd/drivers/protocol/messages.hpp"

namespace legd::soak {

namespace proto = drivers::protocol;
using daemon::State;

namespace {

bool moving(State s) { return s == State::kStandUp || s == State::kControl || s == State::kSitDown; }

// The transitions of docs/daemon.md (requests, the automatic ones, faults), one step.
bool edge(State from, State to) {
  switch (from) {
    case State::kIdle: return to == State::kDamping || to == State::kEstop;
    case State::kDamping: return to == State::kIdle || to == State::kStandUp || to == State::kEstop;
    case State::kStandUp:
      return to == State::kDamping || to == State::kSitDown || to == State::kEstop || to == State::kControl;
    case State::kControl: return to == State::kDamping || to == State::kSitDown || to == State::kEstop;
    case State::kSitDown: return to == State::kDamping || to == State::kEstop;
    case State::kEstop: return to == State::kDamping;
  }
  return false;
}

// LSBs of the protocol (docs/can-protocol.md): what decoding a command may add.
constexpr double kTorqueLsb = proto::kTorqueScale;
constexpr double kPositionLsb = proto::kPositionScale;

}  // namespace

Checker::Checker(const config::Config& config, const drivers::RobotInterface& robot,
                 const daemon::DaemonCore& core, std::span<FaultyBus* const> buses)
    : config_(config), robot_(robot), core_(core), buses_(buses.begin(), buses.end()) {
  for (const config::CanNode& n : config.can.joints) node_of_joint_.push_back(n.node_id);
  last_counter_.fill(-1);
}

void Checker::fail(const char* invariant, std::uint64_t tick, const std::string& what) {
  ++violations_;
  ++by_name_[invariant];
  if (first_.size() < 40) {
    first_.push_back(fmt::format("tick {}: {}: {}", tick, invariant, what));
    // At once too: a long run that is stopped early still shows what it found.
    std::fprintf(stderr, "legd-soak: violation: %s\n", first_.back().c_str());
  }
}

void Checker::check(const TickContext& c) {
  const State after = core_.safety().state();
  if (c.allocations != 0) fail("allocations", c.tick, fmt::format("{} heap allocations in the tick", c.allocations));
  check_frames(c, after);
  check_replies(c);
  check_faults(c, after);
  check_transition(c, after);
}

void Checker::check_frames(const TickContext& c, State after) {
  const std::size_t n = config_.num_joints();
  std::array<bool, drivers::kMaxJoints> seen{};
  std::array<proto::DriveCommand, drivers::kMaxJoints> cmd{};
  for (std::size_t b = 0; b < buses_.size(); ++b) {
    const std::span<const drivers::CanFrame> sent = buses_[b]->sent();
    std::size_t syncs = 0;
    for (std::size_t i = 0; i < sent.size(); ++i) {
      const drivers::CanFrame& f = sent[i];
      proto::Sync s;
      if (proto::decode_sync(f, s) == proto::DecodeStatus::kOk) {
        ++syncs;
        if (i != 0 || s.tick != static_cast<std::uint32_t>(c.tick)) {
          fail("frames", c.tick, fmt::format("bus {}: SYNC of tick {} at position {}", b, s.tick, i));
        }
        continue;
      }
      bool matched = false;
      for (std::size_t j : config_.can.buses[b].joints) {
        proto::DriveCommand d;
        if (proto::decode_drive_command(f, node_of_joint_[j], d) != proto::DecodeStatus::kOk) continue;
        matched = true;
        if (seen[j]) fail("frames", c.tick, fmt::format("joint {}: two commands in one tick", j));
        seen[j] = true;
        cmd[j] = d;
      }
      if (!matched) {
        fail("frames", c.tick, fmt::format("bus {}: frame id {:#x} len {} is neither SYNC nor a command of its drives", b,
                                    f.id, f.len));
      }
    }
    if (syncs != 1) fail("frames", c.tick, fmt::format("bus {}: {} SYNCs", b, syncs));
  }

  // The rate limit holds between consecutive outputs of the controller; at activation the
  // validator compares with the measured torques instead (docs/daemon.md).
  const bool control_output = after == State::kControl && core_.last_record().controller_ran;
  const bool rate_applies = control_output && last_was_control_ && c.before == State::kControl;
  for (std::size_t j = 0; j < n; ++j) {
    if (!seen[j]) {
      fail("frames", c.tick, fmt::format("joint {}: no command this tick (state {})", j, daemon::state_name(after)));
      continue;
    }
    ++commands_checked_;
    const proto::DriveCommand& d = cmd[j];
    const config::JointLimits& lim = config_.drives.limits[j];
    // limits: the counter, the torque, the position set point.
    if (last_counter_[j] >= 0 && d.counter != static_cast<std::uint8_t>(last_counter_[j] + 1)) {
      fail("limits", c.tick, fmt::format("joint {}: counter {} after {}", j, d.counter, last_counter_[j]));
    }
    last_counter_[j] = d.counter;
    if (std::abs(d.torque) > lim.torque + kTorqueLsb / 2) {
      fail("limits", c.tick, fmt::format("joint {}: torque {:.4f} Nm beyond {:.4f}", j, d.torque, lim.torque));
    }
    if (d.mode == proto::Mode::kJointImpedance &&
        (d.position < lim.position_lower - kPositionLsb || d.position > lim.position_upper + kPositionLsb)) {
      fail("limits", c.tick, fmt::format("joint {}: q_des {:.6f} outside [{}, {}]", j, d.position, lim.position_lower,
                                  lim.position_upper));
    }
    // modes: what the state after the tick sends.
    const double kd_damping = config_.gains.damping.kd[j];
    switch (after) {
      case State::kIdle:
        if (d.mode != proto::Mode::kOff) fail("modes", c.tick, fmt::format("joint {}: mode {} in IDLE", j, proto::to_string(d.mode)));
        break;
      case State::kDamping:
      case State::kEstop:
        if (d.mode != proto::Mode::kDamping || std::abs(d.kd - kd_damping) > proto::kKdScale) {
          fail("modes", c.tick, fmt::format("joint {}: {} kd {:.4f} in {} (damping kd {:.4f})", j, proto::to_string(d.mode), d.kd,
                                     daemon::state_name(after), kd_damping));
        }
        break;
      case State::kStandUp:
      case State::kSitDown:
        if (d.mode != proto::Mode::kJointImpedance || std::abs(d.kp - config_.gains.stand_up.kp[j]) > proto::kKpScale ||
            std::abs(d.kd - config_.gains.stand_up.kd[j]) > proto::kKdScale || std::abs(d.torque) > kTorqueLsb) {
          fail("modes", c.tick, fmt::format("joint {}: {} kp {:.3f} kd {:.4f} tau {:.4f} in {}", j, proto::to_string(d.mode), d.kp,
                                     d.kd, d.torque, daemon::state_name(after)));
        }
        break;
      case State::kControl:
        if (d.mode != proto::Mode::kTorque && d.mode != proto::Mode::kJointImpedance) {
          fail("modes", c.tick, fmt::format("joint {}: mode {} in CONTROL", j, proto::to_string(d.mode)));
        }
        break;
    }
    if (rate_applies) {
      const double step = std::abs(d.torque - last_tau_[j]);
      const double bound = config_.drives.torque_rate_limit * static_cast<double>(config_.loop.period().count()) * 1e-9;
      if (step > bound + 2 * kTorqueLsb) {
        fail("modes", c.tick, fmt::format("joint {}: torque step {:.4f} Nm in one tick, limit {:.4f}", j, step, bound));
      }
    }
    last_tau_[j] = d.torque;
  }
  last_was_control_ = control_output;
}

void Checker::check_replies(const TickContext& c) {
  const drivers::RobotState& s = robot_.state();
  const legd_robot_state& in = core_.plugin_input();
  const auto max_age = static_cast<std::uint32_t>(config_.daemon.max_reply_age_ticks);
  const State after = core_.safety().state();
  for (std::size_t j = 0; j < config_.num_joints(); ++j) {
    const ReplyTruth& t = buses_[config_.can.joints[j].bus]->truth(node_of_joint_[j]);
    const drivers::JointSignal& js = s.joints[j];
    ++replies_checked_;
    if ((js.age_ticks == 0) != t.delivered) {
      fail("replies", c.tick, fmt::format("joint {}: age {} but its reply {}", j, js.age_ticks,
                                   t.delivered ? "arrived unchanged" : "did not arrive unchanged"));
    } else if (t.delivered) {
      proto::DriveState d;
      if (proto::decode_drive_state(t.genuine, node_of_joint_[j], d) != proto::DecodeStatus::kOk || !(d == js.state)) {
        fail("replies", c.tick, fmt::format("joint {}: holds q {:.6f}, its reply said {:.6f}", j, js.state.position, d.position));
      }
    }
    // plugin_input: the drivers' values, valid only while fresh enough.
    const bool valid = js.age_ticks <= max_age;
    if (in.joint_valid[j] != (valid ? 1 : 0) || in.joint_age_ticks[j] != js.age_ticks) {
      fail("plugin_input", c.tick, fmt::format("joint {}: valid {} age {}, drivers' age {}", j, in.joint_valid[j],
                                        in.joint_age_ticks[j], js.age_ticks));
    }
    if (js.age_ticks != drivers::kNeverReceived &&
        (in.q[j] != js.state.position || in.dq[j] != js.state.velocity || in.tau[j] != js.state.torque)) {
      fail("plugin_input", c.tick, fmt::format("joint {}: q {:.6f}, drivers' {:.6f}", j, in.q[j], js.state.position));
    }
    if (after == State::kControl && core_.last_record().controller_ran && !valid) {
      fail("plugin_input", c.tick, fmt::format("joint {}: the controller ran on a reply {} ticks old", j, js.age_ticks));
    }
  }
  const ReplyTruth& t = buses_[config_.can.imu.bus]->truth(config_.can.imu.node_id);
  if ((s.imu.age_ticks == 0) != t.delivered) {
    fail("replies", c.tick, fmt::format("IMU: age {} but its reply {}", s.imu.age_ticks,
                                 t.delivered ? "arrived unchanged" : "did not arrive unchanged"));
  } else if (t.delivered) {
    proto::ImuState d;
    if (proto::decode_imu_state(t.genuine, config_.can.imu.node_id, d) != proto::DecodeStatus::kOk || !(d == s.imu.state)) {
      fail("replies", c.tick, "IMU: holds other values than its reply");
    }
  }
  if (in.imu.age_ticks != s.imu.age_ticks ||
      (s.imu.age_ticks != drivers::kNeverReceived && in.imu.q_WI[0] != s.imu.state.quaternion[0])) {
    fail("plugin_input", c.tick, "IMU: the controller's input is not the drivers'");
  }
}

daemon::FaultMask Checker::check_faults(const TickContext& c, State after) {
  const drivers::RobotState& s = robot_.state();
  daemon::FaultMask levels = 0;
  for (std::size_t j = 0; j < config_.num_joints(); ++j) {
    if (s.joints[j].age_ticks > static_cast<std::uint32_t>(config_.daemon.max_reply_age_ticks)) {
      levels |= daemon::mask(daemon::Fault::kDriveStale);
    }
    if ((s.joints[j].state.status & config_.daemon.fault_status_bits) != 0) levels |= daemon::mask(daemon::Fault::kDriveFault);
  }
  if (c.overruns >= static_cast<std::uint32_t>(config_.loop.overrun_limit)) levels |= daemon::mask(daemon::Fault::kOverruns);
  constexpr daemon::FaultMask kScanned = daemon::mask(daemon::Fault::kDriveStale) |
                                         daemon::mask(daemon::Fault::kDriveFault) |
                                         daemon::mask(daemon::Fault::kOverruns);
  const daemon::FaultMask theirs = core_.last_record().fault_levels & kScanned;
  if (theirs != levels) fail("faults", c.tick, fmt::format("fault levels {:#x}, the daemon's {:#x}", levels, theirs));
  if (levels != 0) {
    ++fault_ticks_;
    if (moving(after)) {
      fail("faults", c.tick, fmt::format("fault levels {:#x} and the robot is in {}", levels, daemon::state_name(after)));
    }
  }
  for (const daemon::EventRecord& e : c.events) {
    daemon::FaultMask needs = 0;
    switch (e.code) {
      case daemon::EventCode::kFaultDriveStale: needs = daemon::mask(daemon::Fault::kDriveStale); break;
      case daemon::EventCode::kFaultOverruns: needs = daemon::mask(daemon::Fault::kOverruns); break;
      case daemon::EventCode::kFaultDriveFault: needs = daemon::mask(daemon::Fault::kDriveFault); break;
      default: break;
    }
    if (needs == 0) continue;
    ++fault_events_;
    if ((levels & needs) == 0 || e.tick != c.tick) {
      fail("faults", c.tick, fmt::format("fault event {} at tick {} without its level", static_cast<int>(e.code),
                                  static_cast<unsigned long long>(e.tick)));
    }
  }
  return levels;
}

void Checker::check_transition(const TickContext& c, State after) {
  const State before = c.before;
  if (before == after) return;
  bool ok = edge(before, after);
  for (int mid = 0; !ok && mid < static_cast<int>(daemon::kStateCount); ++mid) {
    ok = edge(before, static_cast<State>(mid)) && edge(static_cast<State>(mid), after);
  }
  if (!ok) fail("transitions", c.tick, fmt::format("{} -> {}", daemon::state_name(before), daemon::state_name(after)));
  if (after == State::kControl && before != State::kStandUp) {
    fail("transitions", c.tick, fmt::format("CONTROL entered from {}", daemon::state_name(before)));
  }
  if (before == State::kEstop && !(after == State::kDamping && c.clear_estop_requested)) {
    fail("transitions", c.tick, fmt::format("ESTOP left for {} without CLEAR_ESTOP", daemon::state_name(after)));
  }
}

}  // namespace legd::soak
