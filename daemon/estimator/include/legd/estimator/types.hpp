#pragma once
// Inputs, outputs and parameters of the base state estimator (docs/estimator.md).
// Plain data; frames and units on every field. Joint vectors are in legd's joint order
// (LF, RF, LH, RH; HAA, HFE, KFE), feet in leg order (LF, RF, LH, RH).

#include <array>
#include <cstddef>
#include <cstdint>

#include <Eigen/Core>

namespace legd::estimator {

inline constexpr std::size_t kNumLegs = 4;
inline constexpr std::size_t kNumJoints = 12;
/// Kalman filter state: [p_WB (3), v_WB (3), p_WF for LF, RF, LH, RH (4 x 3)].
inline constexpr int kStateSize = 18;

using Vector12d = Eigen::Matrix<double, 12, 1>;
using StateVector = Eigen::Matrix<double, kStateSize, 1>;
using StateMatrix = Eigen::Matrix<double, kStateSize, kStateSize>;

/// What the estimator reads every tick.
struct EstimatorInput {
  Vector12d q = Vector12d::Zero();   ///< [rad] joint positions (encoders)
  Vector12d dq = Vector12d::Zero();  ///< [rad/s] joint velocities
  /// IMU orientation, IMU frame I -> world W, (w, x, y, z); need not be exactly unit
  /// (normalised here), refused if its norm is outside [0.9, 1.1].
  Eigen::Vector4d quat_WI{1.0, 0.0, 0.0, 0.0};
  Eigen::Vector3d omega_I = Eigen::Vector3d::Zero();  ///< [rad/s] gyro, in I
  /// [m/s^2] accelerometer specific force, in I (acceleration minus gravity: +9.81 on z_I
  /// when resting level).
  Eigen::Vector3d accel_I = Eigen::Vector3d::Zero();
  /// Per foot, the probability [0, 1] that it is in stance (from the controller's gait
  /// schedule, a ContactDetector, or both multiplied). 1 = certain stance, 0 = swing.
  std::array<double, kNumLegs> stance{1.0, 1.0, 1.0, 1.0};
  double dt = 0.0025;  ///< [s] time since the previous input, in (0, max_dt]
};

/// Why an input was refused (the estimate is then left exactly as it was).
enum class Rejection : std::uint8_t {
  kNone = 0,
  kNonFiniteInput,    ///< a NaN or infinity in q, dq, IMU or stance
  kBadTimeStep,       ///< dt <= 0 or dt > max_dt
  kBadQuaternion,     ///< |quat_WI| outside [0.9, 1.1]
  kBadStance,         ///< a stance probability outside [0, 1]
  kNumericalFailure,  ///< the filter produced a non-finite state or covariance: rolled back
};
inline constexpr std::size_t kNumRejections = 6;

/// Short name of a rejection reason, for telemetry and logs ("none", "non_finite_input", ...).
const char* to_string(Rejection r);

/// Tuning. Process noises are continuous-time densities (per sqrt(s)) so that the filter
/// behaves the same at any rate; measurement noises are standard deviations per sample.
/// The defaults are what the simulation tests use (docs/estimator.md, "Tuning").
struct EstimatorParams {
  // ---- IMU mounting: IMU frame I in base frame B ----
  Eigen::Matrix3d R_BI = Eigen::Matrix3d::Identity();  ///< rotation I -> B
  Eigen::Vector3d p_BI = Eigen::Vector3d::Zero();      ///< [m] IMU origin in B
  Eigen::Vector3d gravity_W{0.0, 0.0, -9.81};          ///< [m/s^2] in W

  // ---- process noise ----
  /// [m/s^2/sqrt(Hz)] white noise on the world acceleration (accelerometer noise,
  /// vibration, orientation error leaking gravity). Per tick std = this / sqrt(dt).
  double accel_noise_density = 0.1;
  /// [m/sqrt(s)] random walk of the base position (integration and model error).
  double base_position_random_walk = 1e-3;
  /// [m/sqrt(s)] random walk of a stance foot (slip, rolling, ground compliance).
  double foot_stance_random_walk = 0.01;
  /// [m/sqrt(s)] random walk of a swing foot: large, so that a swing foot is carried by
  /// its kinematics alone and tells nothing about the base.
  double foot_swing_random_walk = 10.0;

  // ---- measurement noise ----
  /// [m] std of the leg-kinematics foot position p_WF - p_WB = R_WB p_BF(q), per axis.
  double kinematic_position_std = 0.005;
  /// [m/s] std of the stance-foot velocity constraint 0 = v_WB + R_WB (w x p_BF + J dq).
  double kinematic_velocity_std = 0.03;
  /// Foot height measurement: a stance foot frame origin is at z = foot_height_in_stance
  /// in W (flat ground). Anchors the vertical position; turn off on rough terrain.
  bool use_foot_height = true;
  double foot_height_std = 0.02;         ///< [m]
  double foot_height_in_stance = 0.0;    ///< [m] z_W of a stance foot frame origin

  // ---- stance handling ----
  /// A foot with stance probability >= this is a stance foot (velocity and height
  /// measurements, stance random walk); below it is a swing foot.
  double stance_threshold = 0.5;
  /// Velocity and height measurement variances are divided by the stance probability
  /// raised to this power (0: no scaling), so uncertain contacts count less.
  double stance_noise_exponent = 2.0;

  // ---- initial covariance (std) ----
  double initial_position_std = 0.01;   ///< [m] base, and the feet relative to it
  double initial_velocity_std = 0.5;    ///< [m/s]

  // ---- robustness ----
  double max_dt = 0.05;                 ///< [s] larger time steps are refused
  /// Variances are kept below this [m^2, (m/s)^2] (rows/columns scaled, keeps P PSD).
  double max_variance = 1e6;
  /// [m/s] the output is marked invalid when the velocity std exceeds this.
  double max_velocity_std = 0.5;
  /// The output is marked invalid after this many consecutive refused inputs.
  int max_consecutive_rejections = 4;
};

/// What the estimator reports after every update.
struct EstimatorOutput {
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();  ///< [m] base origin in W
  Eigen::Vector3d v_WB = Eigen::Vector3d::Zero();  ///< [m/s] base origin velocity, in W
  /// [m/s] the same in B (R_WB' v_WB): legd::dynamics' base velocity v_B.
  Eigen::Vector3d v_B = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_WB = Eigen::Matrix3d::Identity();  ///< base -> world
  Eigen::Vector4d quat_WB{1.0, 0.0, 0.0, 0.0};         ///< the same, (w, x, y, z)
  Eigen::Vector3d omega_B = Eigen::Vector3d::Zero();   ///< [rad/s] angular velocity, in B
  /// [m/s^2] base-origin acceleration in W (gravity removed) used by the last prediction.
  Eigen::Vector3d a_WB = Eigen::Vector3d::Zero();
  std::array<Eigen::Vector3d, kNumLegs> p_WF{};  ///< [m] filtered foot positions, in W
  std::array<bool, kNumLegs> stance{};           ///< feet treated as stance last update
  StateVector covariance_diagonal = StateVector::Zero();  ///< [m^2, (m/s)^2] diag(P)
  /// Initialised, the last max_consecutive_rejections inputs not all refused, and the
  /// velocity std below max_velocity_std.
  bool valid = false;
  Rejection last_rejection = Rejection::kNone;  ///< of the most recent update
  std::uint64_t updates = 0;                    ///< accepted inputs since reset
};

/// Counts of refused inputs by reason, since construction (reset keeps them).
struct EstimatorCounters {
  std::array<std::uint64_t, kNumRejections> rejected{};  ///< indexed by Rejection
  std::uint64_t accepted = 0;
  std::uint64_t consecutive_rejections = 0;
  std::uint64_t count(Rejection r) const { return rejected[static_cast<std::size_t>(r)]; }
};

}  // namespace legd::estimator
