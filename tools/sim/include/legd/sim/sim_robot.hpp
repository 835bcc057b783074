#pragma once
// SimRobot: the quadruped in MuJoCo, with series-elastic drives, encoders and an IMU.
//
//   legd::sim::SimRobot robot(config);           // builds the model (not real-time safe)
//   robot.reset(robot.standing_state());
//   robot.set_commands(commands);                // per joint mode and set points
//   robot.step(0.0025);                          // one 400 Hz tick of physics
//   const auto& s = robot.sensors();             // what the drives and IMU report
//   const auto& t = robot.truth();               // the exact state
//
// Deterministic: the same configuration (seed included) and the same calls give
// bit-identical results. step, set_commands, set_command and the disturbance setters
// allocate nothing and never throw (step is not real-time code, but it runs inside the
// simulated tick of the harness). Construction and reset may allocate and throw.

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <mujoco/mujoco.h>

#include "legd/sim/drive.hpp"
#include "legd/sim/model.hpp"
#include "legd/sim/model_error.hpp"
#include "legd/sim/random.hpp"
#include "legd/sim/sensors.hpp"

namespace legd::config {
struct Config;
}

namespace legd::sim {

struct SimConfig {
  ModelParams model;
  std::array<DriveParams, kNumJoints> drives{};  ///< per joint, legd's joint order
  SensorParams sensors;
  std::uint64_t seed = 1;  ///< seeds every noise source
  /// Inertial parameters of the simulated robot perturbed (seeded by model_error.seed,
  /// not by `seed`); none by default. Controllers keep the nominal URDF.
  ModelError model_error;
};

/// A SimConfig for the robot of a daemon configuration: its URDF, joint order and
/// per-joint torque limits; everything else at its default.
SimConfig sim_config_from(const legd::config::Config& config);

/// The joint angles of the nominal stance in legd's order: HAA 0, front HFE +0.4 and
/// KFE -0.8, hind HFE -0.4 and KFE +0.8.
std::array<double, kNumJoints> nominal_joint_positions();

/// A state to reset to. Velocities follow MuJoCo's free joint: linear in W, angular in B.
struct InitialState {
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();  ///< [m]
  Eigen::Vector4d quat_WB{1.0, 0.0, 0.0, 0.0};      ///< (w, x, y, z); normalised by reset
  Eigen::Vector3d v_WB = Eigen::Vector3d::Zero();  ///< [m/s] in W
  Eigen::Vector3d omega_B = Eigen::Vector3d::Zero();  ///< [rad/s] in B
  std::array<double, kNumJoints> q{};   ///< [rad]
  std::array<double, kNumJoints> dq{};  ///< [rad/s]
};

class SimRobot {
 public:
  /// Builds the model and the drives; the robot starts in standing_state(), drives off.
  explicit SimRobot(const SimConfig& config);
  ~SimRobot();
  SimRobot(const SimRobot&) = delete;
  SimRobot& operator=(const SimRobot&) = delete;

  /// Puts the robot in `state` at time 0: drives off and at rest, disturbances cleared
  /// (the payload stays), noise re-seeded with the configured seed. Throws
  /// std::invalid_argument on a non-finite state.
  void reset(const InitialState& state);

  /// Nominal stance with the base aligned to the ground plane and the feet just touching
  /// it (lowest point of each sphere on the plane).
  InitialState standing_state() const;
  /// Lying on the base box, legs folded under the body (feet off the ground), base
  /// aligned to the ground. Without base collision the base origin is put at the height
  /// it would have with the box.
  InitialState lying_state() const;
  /// [m] height of the base origin above the ground (along its normal) in
  /// standing_state() and lying_state().
  double standing_height() const { return standing_height_; }
  double lying_height() const { return lying_height_; }

  /// Commands for all joints (legd order); take effect at the next physics step.
  void set_commands(const std::array<JointCommand, kNumJoints>& commands);
  void set_command(std::size_t joint, const JointCommand& command);

  /// Advances the simulated time by `duration` [s] in physics steps of timestep(); the
  /// durations of successive calls add up exactly (a remainder is carried to the next
  /// call). Then samples sensors() and truth().
  void step(double duration);

  const Sensors& sensors() const { return sensors_; }
  const Truth& truth() const { return truth_; }
  double time() const;       ///< [s] simulated time since reset
  double timestep() const;   ///< [s] physics step

  /// An external wrench on the base, applied at the base body's centre of mass, world
  /// frame, for `duration` [s] of simulated time from now (default: until cleared).
  void set_base_wrench(const Eigen::Vector3d& force_W, const Eigen::Vector3d& torque_W,
                       double duration = std::numeric_limits<double>::infinity());
  void clear_base_wrench();

  /// A payload rigidly attached to the base, unknown to any controller: `mass` [kg] with
  /// its centre at p_B [m] (base frame) and principal moments `inertia` [kg m^2] about it
  /// (axes of the base). mass 0 removes it. Writes the model's body parameters, allocates
  /// nothing; throws std::invalid_argument on negative or non-finite values.
  void set_payload(double mass, const Eigen::Vector3d& p_B = Eigen::Vector3d::Zero(),
                   const Eigen::Vector3d& inertia = Eigen::Vector3d::Zero());

  /// Joint torques [Nm] that hold the current pose at rest with the total weight shared
  /// equally by the four feet (pushing at the spheres' lowest points): the gravity
  /// feed-forward of a joint-impedance stand, for demos and tests. Not a controller (the
  /// simulator knows the payload; a controller must not). Allocates (not real-time safe).
  std::array<double, kNumJoints> stance_feedforward() const;

  /// [kg] total mass of the robot as built from the URDF, before model error and payload.
  double nominal_mass() const { return nominal_mass_; }
  /// What the model error did, per perturbed body (empty without model error).
  const std::vector<BodyError>& model_error() const { return model_error_; }

  const SeaDrive& drive(std::size_t joint) const { return drives_[joint]; }
  const ModelIndex& index() const { return index_; }
  /// The MuJoCo model and data, for inspection (tests, viewers). Do not step them.
  const mjModel* model() const { return model_.get(); }
  const mjData* data() const { return data_.get(); }

 private:
  void physics_step();
  void sample();
  Eigen::Vector3d slip_velocity(const mjContact& contact, int body);
  InitialState aligned_state(const std::array<double, kNumJoints>& q, double height) const;

  SimConfig config_;
  ModelPtr model_;
  ModelIndex index_;
  struct DataDeleter {
    void operator()(mjData* d) const { mj_deleteData(d); }
  };
  std::unique_ptr<mjData, DataDeleter> data_;
  std::array<SeaDrive, kNumJoints> drives_;
  Rng rng_;
  Sensors sensors_;
  Truth truth_;
  Eigen::Vector3d gyro_bias_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias_ = Eigen::Vector3d::Zero();
  Eigen::Vector4d quat_ground_{1.0, 0.0, 0.0, 0.0};  // ground plane -> world
  std::vector<BodyError> model_error_;
  double nominal_mass_ = 0.0;
  std::vector<mjtNum> jacp_;  // 3 x nv, the contact points' Jacobian (slip velocity)
  double standing_height_ = 0.0;
  double lying_height_ = 0.0;
  std::int64_t steps_ = 0;        // physics steps since reset
  double target_time_ = 0.0;      // [s] sum of step() durations since reset
  double last_sample_time_ = 0.0;
  std::array<double, 6> wrench_{};  // force_W, torque_W
  std::int64_t wrench_end_step_ = 0;
  bool wrench_active_ = false;
};

}  // namespace legd::sim
