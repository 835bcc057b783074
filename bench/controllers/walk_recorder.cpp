#include "walk_recorder.hpp"

#include <Eigen/Geometry>

#include "legd/config/config.hpp"
#include "legd/dynamics/urdf.hpp"
#include "legd/hqp/gait_adapter.hpp"
#include "legd/sim/sim_robot.hpp"

namespace legd::bench {

namespace {

constexpr double kPeriod = 0.0025;

class ImpedanceQpWalk : public WalkController {
 public:
  explicit ImpedanceQpWalk(const std::string& urdf)
      : c_(dynamics::model_from_urdf_file(urdf), impedance_qp::ControllerSettings{}) {}
  void set_state(const Vec19& q, const Vec18& v) override { c_.set_state(q, v); }
  const impedance_qp::WholeBodyController& terms() const override { return c_; }
  bool compute(const Targets& t, double dt, Vec12& tau) override {
    if (!c_.compute_motion_torque(t)) return false;
    c_.update_estimate(dt);
    tau = c_.solve_qp().tau;
    return true;
  }

 private:
  impedance_qp::WholeBodyController c_;
};

class HqpWalk : public WalkController {
 public:
  HqpWalk(const std::string& urdf, const hqp::HqpSettings& s) : c_(dynamics::model_from_urdf_file(urdf), s) {}
  void set_state(const Vec19& q, const Vec18& v) override { c_.set_state(q, v); }
  const impedance_qp::WholeBodyController& terms() const override { return c_.terms(); }
  bool compute(const Targets& t, double dt, Vec12& tau) override {
    if (!c_.setup(t)) return false;
    for (int i = 0; i < c_.level_count(); ++i) {
      c_.solve_level(i);
      if (i + 1 < c_.level_count()) c_.project_level(i);
    }
    c_.finish(dt);
    tau = c_.tau();
    return true;
  }

 private:
  hqp::HqpController c_;
};

}  // namespace

std::unique_ptr<WalkController> make_walk_controller(const std::string& which, const std::string& urdf,
                                                     const hqp::HqpSettings& hqp) {
  if (which == "hqp") return std::make_unique<HqpWalk>(urdf, hqp);
  return std::make_unique<ImpedanceQpWalk>(urdf);
}

WalkResult record_walk(WalkController& c, const WalkOptions& o) {
  const config::Config cfg = config::load_config(o.robot_config);
  sim::SimRobot robot(sim::sim_config_from(cfg));
  robot.reset(robot.standing_state());
  auto state = [&](Vec19& q, Vec18& v) {
    const sim::Truth& t = robot.truth();
    q.head<3>() = t.p_WB;
    q.segment<4>(3) = t.quat_WB;
    v.head<3>() = t.v_B;
    v.segment<3>(3) = t.omega_B;
    for (int j = 0; j < 12; ++j) {
      q[7 + j] = t.q[static_cast<std::size_t>(j)];
      v[6 + j] = t.dq[static_cast<std::size_t>(j)];
    }
  };
  WalkResult r;
  Vec19 q;
  Vec18 v;
  state(q, v);
  c.set_state(q, v);
  hqp::GaitAdapter gait;
  gait.reset(0.0, c.terms());
  const double x0 = robot.truth().p_WB.x();
  const long ticks = static_cast<long>((o.stand + o.walk) / kPeriod + 0.5);
  r.ticks.reserve(static_cast<std::size_t>(ticks));
  for (long k = 1; k <= ticks; ++k) {
    const double t = static_cast<double>(k) * kPeriod;
    legd_command cmd{};
    cmd.mode = t >= o.stand ? LEGD_MODE_WALK : LEGD_MODE_STAND;
    cmd.v_x = t >= o.stand ? o.vx : 0.0;
    state(q, v);
    c.set_state(q, v);
    const Targets& tg = gait.update(t, cmd, c.terms());
    WalkTick w;
    w.t = t;
    w.q = q;
    w.v = v;
    w.targets = tg;
    w.phase = static_cast<int>(gait.gait_targets().phase);
    w.swing_leg = gait.gait_targets().swing_leg;
    r.ticks.push_back(w);
    Vec12 tau = Vec12::Zero();
    if (!c.compute(tg, kPeriod, tau) || !tau.allFinite()) {
      tau.setZero();
      ++r.failures;
    }
    std::array<sim::JointCommand, sim::kNumJoints> jc{};
    for (std::size_t j = 0; j < jc.size(); ++j) {
      jc[j].mode = sim::DriveMode::kTorque;
      jc[j].tau_ff = tau[static_cast<Eigen::Index>(j)];
    }
    robot.set_commands(jc);
    robot.step(kPeriod);
    const sim::Truth& tr = robot.truth();
    if (tr.base_contact || tr.leg_contact || tr.p_WB.z() < 0.25) {
      r.fell = true;
      break;
    }
  }
  r.distance = robot.truth().p_WB.x() - x0;
  return r;
}

}  // namespace legd::bench
