#pragma once
// The daemon's tick (DaemonCore) and the simulated robot behind our CAN protocol
// (SimCanRobot), connected by in-memory buses in one process and one thread: no clock,
// no sockets, no LCM. Each tick: the core sends SYNC, the simulated robot steps the
// physics one period and answers, the core collects and runs the rest of its tick.
// Deterministic: the same commands give the same run. For tests and the tick benchmark.
#include <atomic>
#include <cstdio>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "legd/config/config.hpp"
#include "legd/controller/loader.hpp"
#include "legd/daemon/app/daemon.hpp"
#include "legd/drivers/in_memory_bus.hpp"
#include "legd/drivers/robot_interface.hpp"
#include "legd/dynamics/urdf.hpp"
#include "legd/sim/sim_robot.hpp"
#include "legd/sim_can/sim_can_robot.hpp"
#include "legd/testing/alloc_counter.hpp"

namespace legd::testing {

class DaemonSim {
 public:
  /// What the daemon's RobotInterface is given as its buses: by default the host ends of
  /// the in-memory set; a test may put its own CanBus in between (tests/soak's fault
  /// injection), which must outlive the DaemonSim.
  using HostSide = std::function<std::vector<drivers::CanBus*>(drivers::InMemoryBusSet&)>;

  /// `plugin`: path of a controller plugin; `plugin_config` its YAML ("" for none).
  /// The plugin runs on the daemon's plugin worker (PluginRunner), as in legd, with a
  /// budget of `options` (default: 10 s, so that a loaded test machine, where a worker
  /// thread without real-time priority was seen preempted for 188 ms, never makes a
  /// healthy plugin overrun; the containment tests set their own).
  DaemonSim(const config::Config& config, const std::string& plugin, const std::string& plugin_config,
            bool lying = true, daemon::CoreOptions options = {10'000'000, 0}, bool worker = true,
            const HostSide& host_side = {})
      : config_(config) {
    robot_ = std::make_unique<sim::SimRobot>(sim::sim_config_from(config_));
    robot_->reset(lying ? robot_->lying_state() : robot_->standing_state());
    buses_ = std::make_unique<drivers::InMemoryBusSet>(config_.can.buses.size());
    const std::vector<drivers::CanBus*> host = host_side ? host_side(*buses_) : buses_->host_ptrs;
    interface_ = std::make_unique<drivers::RobotInterface>(config_, host);
    sim_ = std::make_unique<sim_can::SimCanRobot>(config_, *robot_, buses_->device_ptrs);
    model_ = std::make_unique<dynamics::Model>(dynamics::model_from_urdf_file(config_.robot.urdf.string()));
    const legd_robot_info info = daemon::robot_info_from(config_);
    core_ = std::make_unique<daemon::DaemonCore>(config_, *interface_, *model_,
                                                 controller::make_controller(plugin, plugin_config, info),
                                                 options);
    // Allocations on the plugin worker count as the tick's (the worker runs its calls).
    core_->plugin_runner().set_worker_hooks(
        [](void* self) { static_cast<DaemonSim*>(self)->worker_counter_.emplace(); },
        [](void* self) {
          auto& me = *static_cast<DaemonSim*>(self);
          me.worker_allocations_ += me.worker_counter_->allocations();
          me.worker_counter_.reset();
        },
        this);
    if (worker) core_->start_plugin_worker();  // else: plugin calls on this thread (bench comparison)
  }

  double period() const { return static_cast<double>(config_.loop.period().count()) * 1e-9; }

  /// One whole tick. With `core_allocations`, adds the heap allocations the daemon's
  /// calls made (the simulated robot's are not the daemon's).
  void tick(std::size_t* core_allocations = nullptr) {
    daemon::LoopTick t;
    t.tick = tick_;
    const std::size_t worker_before = worker_allocations_.load();
    {
      AllocationCounter c;
      core_->begin_tick(t, static_cast<std::int64_t>(tick_) * 2500);
      if (core_allocations != nullptr) *core_allocations += c.allocations();
    }
    sim_->serve();
    {
      AllocationCounter c;
      core_->collect();
      core_->end_tick(t, overruns_);
      if (core_allocations != nullptr) *core_allocations += c.allocations();
    }
    if (core_allocations != nullptr) *core_allocations += worker_allocations_.load() - worker_before;
    ++tick_;
  }

  /// A mode request as the LCM thread would queue it (already checked).
  bool request(daemon::Request r, double vx = 0.0, double vy = 0.0, double yaw_rate = 0.0,
               std::int64_t id = 1) {
    daemon::IntakeRequest q;
    q.kind = daemon::IntakeKind::kMode;
    q.mode = static_cast<std::uint8_t>(r);
    q.request_id = id;
    q.vx = vx;
    q.vy = vy;
    q.yaw_rate = yaw_rate;
    return core_->intake().try_push(q);
  }
  /// A parameter change by table name (as the LCM thread would queue it).
  bool set_param(const std::string& name, double value, std::int64_t id = 1) {
    const daemon::ParamSpec* p = core_->params().find(name);
    if (p == nullptr) return false;
    daemon::IntakeRequest q;
    q.kind = daemon::IntakeKind::kParamSet;
    q.owner = p->owner;
    q.param_index = p->index;
    q.value = value;
    q.request_id = id;
    return core_->intake().try_push(q);
  }

  /// Empties the telemetry, ack and timing rings (the telemetry thread's job).
  std::vector<daemon::EventRecord> drain() {
    daemon::TelemetryRecord r;
    while (core_->telemetry().try_pop(r)) {
    }
    daemon::AckRecord a;
    while (core_->acks().try_pop(a)) acks_.push_back(a);
    std::vector<daemon::EventRecord> ev;
    daemon::EventRecord e;
    while (core_->events().try_pop(e)) ev.push_back(e);
    return ev;
  }

  /// Ticks until the safety machine is in `state` (at most `max_ticks`); returns the
  /// ticks it took, or -1 (and prints the events on the way, to say why).
  int run_until(daemon::State state, int max_ticks) {
    std::vector<daemon::EventRecord> seen;
    for (int k = 1; k <= max_ticks; ++k) {
      tick();
      for (const auto& e : drain()) seen.push_back(e);
      if (core_->safety().state() == state) return k;
    }
    for (const auto& e : seen)
      std::printf("event at tick %llu: %s\n", static_cast<unsigned long long>(e.tick), daemon::describe(e).c_str());
    return -1;
  }
  /// From lying: the first replies, DAMPING, STAND_UP, CONTROL after the interpolation.
  /// Returns false (with the state printed) if CONTROL is not reached.
  bool stand_up() {
    for (int k = 0; k < 40; ++k) tick();
    if (!request(daemon::Request::kDamping) || run_until(daemon::State::kDamping, 4) != 1) return false;
    if (!request(daemon::Request::kStandUp)) return false;
    const int n = run_until(daemon::State::kControl,
                            static_cast<int>(config_.daemon.stand_up_duration / period()) + 10);
    if (n < 0) std::printf("never reached CONTROL; state %s\n", daemon::state_name(core_->safety().state()));
    return n > 0;
  }

  daemon::DaemonCore& core() { return *core_; }
  drivers::RobotInterface& robot_interface() { return *interface_; }
  sim::SimRobot& robot() { return *robot_; }
  sim_can::SimCanRobot& sim() { return *sim_; }
  /// Both ends of every bus (the host's: the daemon's RobotInterface).
  drivers::InMemoryBusSet& buses() { return *buses_; }
  const dynamics::Model& model() const { return *model_; }
  std::uint64_t ticks() const { return tick_; }
  std::vector<daemon::AckRecord>& acks() { return acks_; }

 private:
  const config::Config& config_;
  std::unique_ptr<sim::SimRobot> robot_;
  std::unique_ptr<drivers::InMemoryBusSet> buses_;
  std::unique_ptr<drivers::RobotInterface> interface_;
  std::unique_ptr<sim_can::SimCanRobot> sim_;
  std::unique_ptr<dynamics::Model> model_;
  std::unique_ptr<daemon::DaemonCore> core_;
  std::uint64_t tick_ = 1;
  std::vector<daemon::AckRecord> acks_;
  std::optional<AllocationCounter> worker_counter_;  // the worker's, inside a call
  std::atomic<std::size_t> worker_allocations_{0};

 public:
  /// The loop's run of consecutive overruns end_tick is given (tests of the overrun fault).
  std::uint32_t overruns_ = 0;
};

}  // namespace legd::testing
