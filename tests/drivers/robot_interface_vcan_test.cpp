// The same code over real SocketCAN: the CanBus contract on vcan0, and RobotInterface on
// vcan0..vcan3 (one per leg, as config/legd.yaml) with fake drives and IMU answering from
// a responder thread. Runs under tools/vcan-run (legd_add_test(... VCAN 4)). Functional
// checks only: nothing here is timed (docs/testing.md).
#include <poll.h>

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "bus_contract.hpp"
#include "fake_robot.hpp"
#include "legd/config/config.hpp"
#include "legd/drivers/robot_interface.hpp"
#include "legd/drivers/socket_can_bus.hpp"
#include "legd/testing/alloc_counter.hpp"
#include "legd/testing/paths.hpp"

namespace legd::drivers {
namespace {

using protocol::Mode;
using Clock = std::chrono::steady_clock;

SocketCanOptions fd_options() {
  SocketCanOptions options;
  options.fd = true;
  return options;
}

// Waits for a frame on a SocketCanBus; generous, only reached when a test fails.
bool poll_bus(CanBus& bus) {
  pollfd waiting{static_cast<SocketCanBus&>(bus).native_handle(), POLLIN, 0};
  return ::poll(&waiting, 1, 5000) > 0;
}

TEST(SocketCanContract, MeetsTheCanBusContract) {
  SocketCanBus a("vcan0", fd_options());
  SocketCanBus b("vcan0", fd_options());
  test::check_bus_contract(a, b, poll_bus);
  test::check_bus_contract(b, a, poll_bus);
}

class RobotInterfaceVcan : public ::testing::Test {
 protected:
  RobotInterfaceVcan()
      : config_(config::load_config(testing::source_path("config/legd.yaml"))),
        fake_(config_, watchdog()) {
    for (std::size_t b = 0; b < config_.can.buses.size(); ++b) {
      const std::string name = "vcan" + std::to_string(b);
      host_.emplace_back(name, fd_options());
      devices_.emplace_back(name, fd_options());
    }
    for (auto& bus : host_) pointers_.push_back(&bus);
    for (auto& bus : host_) host_fds_.push_back({bus.native_handle(), POLLIN, 0});
    robot_ = std::make_unique<RobotInterface>(config_, pointers_);
  }
  ~RobotInterfaceVcan() override { stop_responder(); }

  protocol::WatchdogConfig watchdog() const {
    protocol::WatchdogConfig config;
    config.timeout_periods = protocol::periods_in(config_.drives.watchdog_timeout, config_.loop.period());
    return config;
  }

  // The fake devices' thread: serve every device socket that has frames.
  void start_responder() {
    responder_ = std::thread([this] {
      std::vector<pollfd> fds;
      for (auto& bus : devices_) fds.push_back({bus.native_handle(), POLLIN, 0});
      while (!stop_.load()) {
        if (::poll(fds.data(), fds.size(), 50) <= 0) continue;
        for (std::size_t b = 0; b < fds.size(); ++b) {
          if ((fds[b].revents & POLLIN) != 0) fake_.serve(b, devices_[b]);
        }
      }
    });
  }
  void stop_responder() {
    stop_.store(true);
    if (responder_.joinable()) responder_.join();
  }

  // Collects until every signal but `missing` is fresh, or a generous deadline.
  void collect_tick(std::size_t missing_joint) {
    const auto deadline = Clock::now() + std::chrono::seconds(5);
    while (Clock::now() < deadline) {
      robot_->collect();
      bool complete = robot_->state().imu.age_ticks == 0;
      for (std::size_t j = 0; j < config_.num_joints(); ++j) {
        if (j != missing_joint && robot_->state().joints[j].age_ticks != 0) complete = false;
      }
      if (complete) return;
      ::poll(host_fds_.data(), host_fds_.size(), 100);
    }
  }

  config::Config config_;
  test::FakeRobot fake_;
  std::vector<SocketCanBus> host_;
  std::vector<SocketCanBus> devices_;
  std::vector<CanBus*> pointers_;
  std::vector<pollfd> host_fds_;  // made once: the tick loop must not allocate
  std::unique_ptr<RobotInterface> robot_;
  std::thread responder_;
  std::atomic<bool> stop_{false};
};

TEST_F(RobotInterfaceVcan, SyncsCommandsAndRepliesOverFourBuses) {
  constexpr std::size_t kBadJoint = 5;  // RF_KFE: can1, node 3
  fake_.set_fault(kBadJoint, test::Fault::kBadChecksum);
  start_responder();

  std::vector<JointCommand> commands(config_.num_joints());
  for (std::size_t j = 0; j < commands.size(); ++j) {
    commands[j].mode = Mode::kTorque;
    commands[j].arm = true;  // the fake drives start unarmed
    commands[j].torque = 1.5 - 0.25 * static_cast<double>(j);
  }
  constexpr int kTicks = 100;
  int complete_ticks = 0;
  std::size_t allocations = 0;
  for (int t = 0; t < kTicks; ++t) {
    testing::AllocationCounter counter;  // this thread: begin, collect (and poll), send
    robot_->begin_tick();
    collect_tick(kBadJoint);
    bool complete = robot_->state().imu.age_ticks == 0;
    for (std::size_t j = 0; j < commands.size(); ++j) {
      if (j != kBadJoint && robot_->state().joints[j].age_ticks != 0) complete = false;
    }
    complete_ticks += complete ? 1 : 0;
    const CommandResult result = robot_->send_commands(commands);
    EXPECT_TRUE(result.ok());
    EXPECT_EQ(result.frames_sent, commands.size());
    allocations += counter.allocations();
  }
  EXPECT_EQ(complete_ticks, kTicks);
  EXPECT_EQ(allocations, 0u);

  // The drives applied the commands and report them; the bad drive never got through.
  const RobotState& state = robot_->state();
  for (std::size_t j = 0; j < commands.size(); ++j) {
    if (j == kBadJoint) continue;
    EXPECT_EQ(state.joints[j].state.mode, Mode::kTorque) << j;
    EXPECT_NEAR(state.joints[j].state.torque, commands[j].torque, 2.5e-3) << j;
    EXPECT_NEAR(state.joints[j].state.position, test::fake_position(j, state.tick), 0.5e-6) << j;
  }
  EXPECT_EQ(state.joints[kBadJoint].age_ticks, kNeverReceived);
  EXPECT_GE(robot_->node_counters(1, 3).rejected_for(RejectReason::kBadChecksum),
            static_cast<std::uint64_t>(kTicks - 1));
  EXPECT_EQ(robot_->rejected_total(RejectReason::kWrongLength), 0u);
  EXPECT_EQ(robot_->rejected_total(RejectReason::kUnknownId), 0u);

  // Silence the commands: within the watchdog's periods every drive reports damping.
  const std::uint32_t timeout = watchdog().timeout_periods;
  for (std::uint32_t t = 0; t <= timeout + 1; ++t) {
    robot_->begin_tick();
    collect_tick(kBadJoint);
  }
  for (std::size_t j = 0; j < commands.size(); ++j) {
    if (j == kBadJoint) continue;
    EXPECT_EQ(state.joints[j].state.mode, Mode::kDamping) << j;
    EXPECT_NE(state.joints[j].state.status & protocol::drive_status::kWatchdogTripped, 0) << j;
  }
  stop_responder();
  for (const auto& bus : host_) {
    EXPECT_EQ(bus.counters().tx_dropped, 0u);
    EXPECT_EQ(bus.counters().rx_overflow, 0u);
  }
}

}  // namespace
}  // namespace legd::drivers
