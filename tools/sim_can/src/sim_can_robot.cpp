// The simulated robot on the bus (legd/sim_can/sim_can_robot.hpp).
#include "legd/sim_can/sim_can_robot.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "legd/config/config.hpp"
#include "legd/drivers/protocol/ids.hpp"

namespace legd::sim_can {
namespace {

namespace protocol = drivers::protocol;
using drivers::CanFrame;

constexpr std::size_t kRxCapacity = 256;  // frames per bus between two serve() calls
constexpr double kGyroMax = 40.95;        // [rad/s] just inside the field (+-40.96)
constexpr double kAccelMax = 163.8;       // [m/s^2] just inside the field (+-163.835)

bool is_sync_frame(const CanFrame& frame) {
  return !frame.error && !frame.extended && frame.id == protocol::kSyncId;
}

// Clamps v to +-max; sets `saturated` if it had to.
double clamp(double v, double max, bool& saturated) {
  if (v > max) { saturated = true; return max; }
  if (v < -max) { saturated = true; return -max; }
  return v;
}

}  // namespace

sim::JointCommand to_sim_command(const protocol::DriveCommand& command) {
  sim::JointCommand out;
  switch (command.mode) {
    case protocol::Mode::kOff: out.mode = sim::DriveMode::kOff; break;
    case protocol::Mode::kFreeze: out.mode = sim::DriveMode::kFreeze; break;
    case protocol::Mode::kDamping: out.mode = sim::DriveMode::kDamping; break;
    case protocol::Mode::kTorque: out.mode = sim::DriveMode::kTorque; break;
    case protocol::Mode::kJointImpedance: out.mode = sim::DriveMode::kImpedance; break;
  }
  out.tau_ff = command.torque;
  out.q_des = command.position;
  out.dq_des = command.velocity;
  out.kp = command.kp;
  out.kd = command.kd;
  return out;
}

SimCanRobot::SimCanRobot(const config::Config& config, sim::SimRobot& robot,
                         std::span<drivers::CanBus* const> buses, const SimCanOptions& options)
    : config_(&config), robot_(&robot), options_(options) {
  if (buses.size() != config.can.buses.size()) {
    throw std::invalid_argument("sim_can: " + std::to_string(buses.size()) + " buses for " +
                                std::to_string(config.can.buses.size()) + " in the config");
  }
  if (config.num_joints() != sim::kNumJoints || config.can.joints.size() != sim::kNumJoints) {
    throw std::invalid_argument("sim_can: the simulated robot has " +
                                std::to_string(sim::kNumJoints) + " joints, the config " +
                                std::to_string(config.num_joints()));
  }
  std::uint32_t timeout = options.watchdog_timeout_periods;
  if (timeout == 0) timeout = protocol::periods_in(config.drives.watchdog_timeout, config.loop.period());
  if (timeout == 0) timeout = 1;

  drives_.reserve(sim::kNumJoints);
  for (std::size_t j = 0; j < sim::kNumJoints; ++j) {
    protocol::WatchdogConfig wd;
    wd.timeout_periods = timeout;
    wd.off_periods = std::max<std::uint32_t>(1, options.watchdog_off_periods);
    if (config.gains.damping.kd.size() == sim::kNumJoints) wd.damping_kd = config.gains.damping.kd[j];
    drives_.emplace_back(j, config.can.joints[j].node_id, wd);
  }
  buses_.resize(buses.size());
  for (std::size_t b = 0; b < buses.size(); ++b) {
    if (buses[b] == nullptr) throw std::invalid_argument("sim_can: null bus");
    Bus& bus = buses_[b];
    bus.bus = buses[b];
    bus.drive_of_node.fill(-1);
    bus.rx.resize(kRxCapacity);
  }
  for (std::size_t j = 0; j < sim::kNumJoints; ++j) {
    Bus& bus = buses_.at(config.can.joints[j].bus);
    bus.drives.push_back(j);
    bus.drive_of_node[config.can.joints[j].node_id & 0x7F] = static_cast<std::int16_t>(j);
  }
  buses_.at(config.can.imu.bus).imu = true;
  imu_node_ = config.can.imu.node_id;
}

void SimCanRobot::set_drive_faults(std::size_t joint, const NodeFaults& faults) noexcept {
  if (joint < drives_.size()) drives_[joint].faults = faults;
}

void SimCanRobot::set_imu_faults(const NodeFaults& faults) noexcept { imu_faults_ = faults; }

void SimCanRobot::receive_all() noexcept {
  for (Bus& bus : buses_) {
    if (bus.rx_begin == bus.rx_end) {
      bus.rx_begin = bus.rx_end = 0;
    } else if (bus.rx_begin > 0) {
      std::copy(bus.rx.begin() + static_cast<std::ptrdiff_t>(bus.rx_begin),
                bus.rx.begin() + static_cast<std::ptrdiff_t>(bus.rx_end), bus.rx.begin());
      bus.rx_end -= bus.rx_begin;
      bus.rx_begin = 0;
    }
    while (bus.rx_end < bus.rx.size()) {
      const std::size_t n = bus.bus->receive(
          std::span<CanFrame>(bus.rx).subspan(bus.rx_end));
      if (n == 0) break;
      bus.rx_end += n;
    }
  }
}

void SimCanRobot::offer(Bus& bus, const CanFrame& frame) noexcept {
  const bool command_id = !frame.error && !frame.extended &&
                          protocol::function_bits(frame.id) ==
                              static_cast<std::uint8_t>(protocol::Function::kDriveCommand);
  const std::int16_t index = command_id ? bus.drive_of_node[protocol::node_bits(frame.id)] : -1;
  if (index < 0) {
    ++counters_.unknown_id;
    return;
  }
  Drive& drive = drives_[static_cast<std::size_t>(index)];
  const auto bump = [&](auto member) {
    ++(drive.counters.*member);
    ++(counters_.drives.*member);
  };
  switch (drive.watchdog.offer(frame)) {
    case protocol::CommandVerdict::kApplied: bump(&DriveCounters::applied); break;
    case protocol::CommandVerdict::kStale: bump(&DriveCounters::stale); break;
    case protocol::CommandVerdict::kNotArmed: bump(&DriveCounters::not_armed); break;
    case protocol::CommandVerdict::kMalformed: {
      bump(&DriveCounters::malformed);
      const auto reason = static_cast<std::size_t>(drive.watchdog.last_decode_status());
      if (reason < drive.counters.by_decode_status.size()) {
        ++drive.counters.by_decode_status[reason];
        ++counters_.drives.by_decode_status[reason];
      }
      break;
    }
    case protocol::CommandVerdict::kIgnored: ++counters_.unknown_id; break;
  }
}

bool SimCanRobot::handle_until_sync(Bus& bus) noexcept {
  while (bus.rx_begin < bus.rx_end) {
    const CanFrame& frame = bus.rx[bus.rx_begin];
    if (is_sync_frame(frame)) return true;
    offer(bus, frame);
    ++bus.rx_begin;
  }
  return false;
}

std::size_t SimCanRobot::serve() noexcept {
  receive_all();
  std::size_t served = 0;
  for (;;) {
    // 1. Every bus: commands up to its next SYNC.
    bool any = false;
    for (Bus& bus : buses_) any = handle_until_sync(bus) || any;
    if (!any) return served;
    // 2. The SYNCs at the heads: the first valid one decides this round's tick.
    bool have_tick = false;
    std::uint32_t tick = 0;
    for (Bus& bus : buses_) {
      if (bus.rx_begin == bus.rx_end) continue;
      protocol::Sync sync;
      if (protocol::decode_sync(bus.rx[bus.rx_begin], sync) != protocol::DecodeStatus::kOk) {
        ++counters_.bad_syncs;
        ++bus.rx_begin;
        continue;
      }
      if (!have_tick) {
        have_tick = true;
        tick = sync.tick;
      }
      if (sync.tick != tick) continue;  // another tick: next round
      if (!stepped_ || tick != tick_) {
        if (lock_step_ && options_.max_ticks != 0 && counters_.ticks >= options_.max_ticks) {
          ++counters_.syncs_ignored;
          ++bus.rx_begin;
          continue;
        }
        if (lock_step_) advance();
        tick_ = tick;
        stepped_ = true;
      }
      // 3. Answer it.
      answer(bus, tick);
      ++bus.rx_begin;
      ++served;
      ++counters_.syncs_served;
    }
  }
}

void SimCanRobot::advance() noexcept {
  for (Drive& drive : drives_) {
    const protocol::DriveCommand& command = drive.watchdog.step();
    robot_->set_command(drive.joint, to_sim_command(command));
  }
  robot_->step(static_cast<double>(config_->loop.period().count()) * 1e-9);
  ++counters_.ticks;
}

void SimCanRobot::emit(Bus& bus, const NodeFaults& faults, std::uint32_t tick, CanFrame& frame,
                       std::size_t& count) noexcept {
  if (tick >= faults.silent_from_tick ||
      (faults.drop_every != 0 && tick % faults.drop_every == 0)) {
    ++counters_.replies_dropped;
    return;
  }
  if (faults.corrupt) {
    frame.data[4] ^= 0x01;  // after the CRC was computed: the host's check fails
    ++counters_.replies_corrupted;
  }
  if (faults.delay_ticks > 0) {
    if (bus.delayed_count < bus.delayed.size()) {
      const std::uint32_t delay = std::min(faults.delay_ticks, kMaxDelayTicks);
      bus.delayed[bus.delayed_count++] = Delayed{tick + delay, frame};
      ++counters_.replies_delayed;
    } else {
      ++counters_.replies_dropped;
    }
    return;
  }
  if (count < tx_.size()) tx_[count++] = frame;
}

void SimCanRobot::answer(Bus& bus, std::uint32_t tick) noexcept {
  std::size_t count = 0;
  // Replies held back by a delay whose tick has come, oldest first.
  std::size_t kept = 0;
  for (std::size_t i = 0; i < bus.delayed_count; ++i) {
    const Delayed& d = bus.delayed[i];
    if (static_cast<std::int32_t>(tick - d.due) >= 0 && count < tx_.size()) {
      tx_[count++] = d.frame;
    } else {
      bus.delayed[kept++] = d;
    }
  }
  bus.delayed_count = kept;

  const sim::Sensors& s = robot_->sensors();
  for (std::size_t j : bus.drives) {
    const Drive& drive = drives_[j];
    protocol::DriveState state;
    state.counter = static_cast<std::uint8_t>(tick);
    state.mode = drive.watchdog.command().mode;
    state.status = static_cast<std::uint16_t>(drive.watchdog.status_bits() | drive.faults.status_bits);
    state.position = s.q[j];
    state.velocity = s.dq[j];
    state.torque = s.tau[j];
    state.temperature = options_.temperature;
    CanFrame frame;
    if (protocol::encode_drive_state(state, drive.node, frame) != protocol::EncodeStatus::kOk) {
      ++counters_.encode_failures;
      continue;
    }
    emit(bus, drive.faults, tick, frame, count);
  }
  if (bus.imu) {
    protocol::ImuState imu;
    imu.counter = static_cast<std::uint8_t>(tick);
    bool gyro_saturated = false;
    bool accel_saturated = false;
    for (int i = 0; i < 4; ++i) imu.quaternion[static_cast<std::size_t>(i)] = s.quat_WI[i];
    for (int i = 0; i < 3; ++i) {
      imu.angular_velocity[static_cast<std::size_t>(i)] = clamp(s.omega_I[i], kGyroMax, gyro_saturated);
      imu.linear_acceleration[static_cast<std::size_t>(i)] = clamp(s.accel_I[i], kAccelMax, accel_saturated);
    }
    imu.status = static_cast<std::uint8_t>(
        (gyro_saturated ? protocol::imu_status::kGyroSaturated : 0U) |
        (accel_saturated ? protocol::imu_status::kAccelSaturated : 0U) |
        (imu_faults_.status_bits & 0xFFU));
    CanFrame frame;
    if (protocol::encode_imu_state(imu, imu_node_, frame) != protocol::EncodeStatus::kOk) {
      ++counters_.encode_failures;
    } else {
      emit(bus, imu_faults_, tick, frame, count);
    }
  }
  if (count > 0) counters_.replies_sent += bus.bus->send({tx_.data(), count});
}

}  // namespace legd::sim_can
