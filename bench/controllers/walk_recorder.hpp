#pragma once
// A static walk in MuJoCo (legd::sim::SimRobot, config/legd.yaml's robot, SEA drives in
// torque mode, 400 Hz, the controller reading the simulator's true state) driven by one
// of the two controllers, recording the state and the gait's task targets of every tick:
// the states bench_controllers replays for Table 1, and a check that a controller walks.
// Not real-time code (allocates).

#include <memory>
#include <string>
#include <vector>

#include "legd/hqp/controller.hpp"
#include "legd/impedance_qp/controller.hpp"

namespace legd::bench {

using hqp::Vec19;
using impedance_qp::Targets;
using impedance_qp::Vec12;
using impedance_qp::Vec18;

struct WalkTick {
  double t = 0.0;
  Vec19 q;
  Vec18 v;
  Targets targets;
  int phase = 0;      ///< locomotion::GaitPhase
  int swing_leg = -1;
};

/// One controller in the walk: the dynamics terms (for the gait's inputs) and a torque.
class WalkController {
 public:
  virtual ~WalkController() = default;
  virtual void set_state(const Vec19& q, const Vec18& v) = 0;
  virtual const impedance_qp::WholeBodyController& terms() const = 0;
  /// Torques for the targets (after set_state); false: no command (zero torque).
  virtual bool compute(const Targets& t, double dt, Vec12& tau) = 0;
};

/// "impedance_qp": impedance_qp::WholeBodyController with its defaults; "hqp":
/// hqp::HqpController with `hqp` (default: HqpSettings{}).
std::unique_ptr<WalkController> make_walk_controller(const std::string& which, const std::string& urdf,
                                                     const hqp::HqpSettings& hqp = {});

struct WalkOptions {
  std::string robot_config;  ///< config/legd.yaml
  double stand = 1.0;        ///< [s] before the walk command
  double walk = 10.0;        ///< [s] walking
  double vx = 0.1;           ///< [m/s]
};

struct WalkResult {
  std::vector<WalkTick> ticks;
  bool fell = false;
  double distance = 0.0;     ///< [m] base x travelled
  int failures = 0;          ///< ticks without a command
};

WalkResult record_walk(WalkController& c, const WalkOptions& options);

}  // namespace legd::bench
