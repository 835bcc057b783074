// Fuzz target: the whole receive path of the host's RobotInterface (and its send path),
// over in-memory buses with config/legd.yaml's robot (12 drives and the IMU on 4 buses).
// The input is a program of operations: begin a tick, put any frame on a bus, put a
// well-formed reply (for this tick or another, possibly with one byte changed), collect,
// send a set of commands. After every collect the interface's state must be exactly what
// docs/can-protocol.md ("Host side") says, computed here independently from the frames:
//   - a joint (or the IMU) has age 0 and the value of the last frame, received this tick,
//     that decodes for its node on its bus and echoes this tick's counter; otherwise its
//     value is unchanged and its age is what begin_tick made it (nothing is zeroed);
//   - collect() returns the number of such replies, and every other frame is counted as
//     rejected at some node.
// After every send_commands: if it succeeded, each drive got exactly one command, for its
// node, that decodes, with a counter one above the last and a torque and position within
// the joint's limits; if it refused, no drive got anything and no counter moved.
#include <array>
#include <cmath>
#include <memory>
#include <optional>
#include <vector>

#include "fuzz_support.hpp"
#include "legd/config/config.hpp"
#include "legd/drivers/in_memory_bus.hpp"
#include "legd/drivers/protocol/messages.hpp"
#include "legd/drivers/robot_interface.hpp"

namespace {

using namespace legd::drivers;
using namespace legd::drivers::protocol;

const legd::config::Config& robot_config() {
  static const legd::config::Config config = legd::config::load_config(legd::fuzz::source_dir() / "config/legd.yaml");
  return config;
}

// collect() reads at most 4 receive() calls of 4 * devices + 8 frames per bus; stay
// below that so that every frame put on a bus is read by the next collect().
constexpr std::size_t kMaxFramesPerCollect = 64;

struct Harness {
  const legd::config::Config& config = robot_config();
  InMemoryBusSet buses{config.can.buses.size()};
  RobotInterface robot{config, buses.host_ptrs};
  std::vector<std::vector<CanFrame>> pending = std::vector<std::vector<CanFrame>>(config.can.buses.size());

  std::uint64_t rejected_sum() const {
    std::uint64_t sum = 0;
    for (std::size_t b = 0; b < config.can.buses.size(); ++b) {
      for (int node = 0; node <= kMaxNodeId; ++node) {
        const NodeCounters& c = robot.node_counters(b, static_cast<std::uint8_t>(node));
        for (std::uint64_t r : c.rejected) sum += r;
      }
    }
    return sum;
  }

  void put(std::size_t bus, const CanFrame& frame) {
    if (pending[bus].size() >= kMaxFramesPerCollect) return;
    if (buses.devices[bus].send({&frame, 1}) == 1) pending[bus].push_back(frame);
  }

  void drain_devices(std::vector<CanFrame>* into = nullptr) {
    std::array<CanFrame, 64> rx;
    for (std::size_t b = 0; b < buses.devices.size(); ++b) {
      std::size_t n;
      while ((n = buses.devices[b].receive(rx)) > 0) {
        if (into != nullptr) into->insert(into->end(), rx.begin(), rx.begin() + static_cast<long>(n));
      }
    }
  }

  void begin_tick() {
    robot.begin_tick();
    std::vector<CanFrame> sent;
    drain_devices(&sent);
    LEGD_FUZZ_CHECK(sent.size() == config.can.buses.size());
    for (const CanFrame& f : sent) {
      Sync s;
      LEGD_FUZZ_CHECK(decode_sync(f, s) == DecodeStatus::kOk && s.tick == robot.state().tick);
    }
  }

  void collect() {
    const RobotState before = robot.state();
    const auto counter = static_cast<std::uint8_t>(before.tick & 0xFFU);
    std::array<std::optional<DriveState>, kMaxJoints> joint;
    std::optional<ImuState> imu;
    std::size_t expected_accepted = 0;
    std::size_t frames = 0;
    for (std::size_t b = 0; b < pending.size(); ++b) {
      for (const CanFrame& f : pending[b]) {
        ++frames;
        for (std::size_t j : config.can.buses[b].joints) {
          DriveState s;
          if (decode_drive_state(f, config.can.joints[j].node_id, s) == DecodeStatus::kOk && s.counter == counter) {
            joint[j] = s;
            ++expected_accepted;
          }
        }
        ImuState s;
        if (config.can.imu.bus == b && decode_imu_state(f, config.can.imu.node_id, s) == DecodeStatus::kOk &&
            s.counter == counter) {
          imu = s;
          ++expected_accepted;
        }
      }
      pending[b].clear();
    }
    const std::uint64_t rejected_before = rejected_sum();
    const std::size_t accepted = robot.collect();
    LEGD_FUZZ_CHECK(accepted == expected_accepted);
    LEGD_FUZZ_CHECK(rejected_sum() - rejected_before == frames - expected_accepted);
    const RobotState& after = robot.state();
    for (std::size_t j = 0; j < config.num_joints(); ++j) {
      if (joint[j]) {
        LEGD_FUZZ_CHECK(after.joints[j].age_ticks == 0 && after.joints[j].state == *joint[j]);
      } else {
        LEGD_FUZZ_CHECK(after.joints[j].age_ticks == before.joints[j].age_ticks &&
                        after.joints[j].state == before.joints[j].state);
      }
    }
    if (imu) {
      LEGD_FUZZ_CHECK(after.imu.age_ticks == 0 && after.imu.state == *imu);
    } else {
      LEGD_FUZZ_CHECK(after.imu.age_ticks == before.imu.age_ticks && after.imu.state == before.imu.state);
    }
  }

  void send(legd::fuzz::Bytes& in) {
    const std::size_t n = config.num_joints();
    std::vector<JointCommand> commands(in.u8() % 16 == 0 ? n - 1 : n);  // sometimes a wrong count
    for (JointCommand& c : commands) {
      c.mode = static_cast<Mode>(in.u8() % (kModeCount + 1));  // one unknown mode
      c.torque = in.number(45.0);
      c.position = in.number(10.0);
      c.velocity = in.number(30.0);
      c.kp = in.number(1400.0);
      c.kd = in.number(140.0);
    }
    std::array<std::uint8_t, kMaxJoints> counters{};
    for (std::size_t j = 0; j < n; ++j) counters[j] = robot.command_counter(j);
    drain_devices();
    const CommandResult result = robot.send_commands(commands);
    std::vector<CanFrame> got;
    drain_devices(&got);
    if (!result.ok()) {
      LEGD_FUZZ_CHECK(got.empty());
      for (std::size_t j = 0; j < n; ++j) LEGD_FUZZ_CHECK(robot.command_counter(j) == counters[j]);
      return;
    }
    LEGD_FUZZ_CHECK(commands.size() == n && got.size() == n && result.frames_sent == n);
    // Bus by bus (the order drain_devices read them in), each drive's command in the
    // order of the bus's joints: decoded for its node, within the joint's limits.
    std::size_t index = 0;
    for (std::size_t b = 0; b < config.can.buses.size(); ++b) {
      for (std::size_t j : config.can.buses[b].joints) {
        LEGD_FUZZ_CHECK(index < got.size());
        const CanFrame& f = got[index++];
        DriveCommand d;
        LEGD_FUZZ_CHECK(decode_drive_command(f, config.can.joints[j].node_id, d) == DecodeStatus::kOk);
        const legd::config::JointLimits& limit = config.drives.limits[j];
        LEGD_FUZZ_CHECK(d.mode == commands[j].mode);
        LEGD_FUZZ_CHECK(d.counter == static_cast<std::uint8_t>(counters[j] + 1));
        LEGD_FUZZ_CHECK(robot.command_counter(j) == d.counter);
        LEGD_FUZZ_CHECK(std::abs(d.torque) <= limit.torque + 0.5 * kTorqueScale);
        if (d.mode == Mode::kJointImpedance) {
          LEGD_FUZZ_CHECK(d.position >= limit.position_lower - kPositionScale &&
                          d.position <= limit.position_upper + kPositionScale);
        }
      }
    }
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  legd::fuzz::Bytes in(data, size);
  Harness h;
  const legd::config::Config& config = h.config;
  for (int op = 0; op < 256 && !in.empty(); ++op) {
    switch (in.u8() % 8) {
      case 0:
        h.begin_tick();
        break;
      case 1: {  // any frame on any bus
        CanFrame f;
        const std::uint8_t flags = in.u8();
        f.fd = (flags & 1U) == 0;
        f.brs = f.fd && (flags & 2U) == 0;
        f.extended = (flags & 4U) != 0;
        f.id = f.extended ? in.u32() & kCanMaxExtendedId : in.u16() & kCanMaxStandardId;
        f.len = static_cast<std::uint8_t>(f.fd ? kCanFdLengthByDlc[in.u8() & 0xFU] : in.u8() % 9);
        in.copy({f.data.data(), f.len});
        h.put(in.u8() % config.can.buses.size(), f);
        break;
      }
      case 2:
      case 3: {  // a well-formed drive reply, maybe for another tick or node, maybe damaged
        const std::size_t j = in.u8() % config.num_joints();
        DriveState s;
        const std::uint8_t how = in.u8();
        s.counter = (how & 1U) != 0 ? in.u8() : static_cast<std::uint8_t>(h.robot.state().tick);
        s.mode = static_cast<Mode>(in.u8() % kModeCount);
        s.status = in.u16();
        s.position = in.number(20.0);
        s.velocity = in.number(50.0);
        s.torque = in.number(100.0);
        s.temperature = static_cast<std::int8_t>(in.u8());
        const std::uint8_t node = (how & 2U) != 0 ? static_cast<std::uint8_t>(in.u8() % 128) : config.can.joints[j].node_id;
        CanFrame f;
        if (encode_drive_state(s, node, f) != EncodeStatus::kOk) break;
        if ((how & 4U) != 0) f.data[in.u8() % f.len] ^= static_cast<std::uint8_t>(1U << (in.u8() % 8));
        const std::size_t bus = (how & 8U) != 0 ? in.u8() % config.can.buses.size() : config.can.joints[j].bus;
        h.put(bus, f);
        break;
      }
      case 4: {  // a well-formed IMU reply
        ImuState s;
        const std::uint8_t how = in.u8();
        s.counter = (how & 1U) != 0 ? in.u8() : static_cast<std::uint8_t>(h.robot.state().tick);
        s.status = in.u8();
        for (double& q : s.quaternion) q = in.number(1.0);
        for (double& w : s.angular_velocity) w = in.number(40.0);
        for (double& a : s.linear_acceleration) a = in.number(160.0);
        CanFrame f;
        if (encode_imu_state(s, config.can.imu.node_id, f) != EncodeStatus::kOk) break;
        if ((how & 4U) != 0) f.data[in.u8() % f.len] ^= static_cast<std::uint8_t>(1U << (in.u8() % 8));
        const std::size_t bus = (how & 8U) != 0 ? in.u8() % config.can.buses.size() : config.can.imu.bus;
        h.put(bus, f);
        break;
      }
      case 5:
      case 6:
        h.collect();
        break;
      case 7:
        h.send(in);
        break;
    }
  }
  h.collect();
  return 0;
}
