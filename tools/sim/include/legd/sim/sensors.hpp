#pragma once
// What the simulated robot reports: the readings of its sensors (with noise, as the
// drives and the IMU would send them) and the ground truth (for scenarios and for
// validating the estimator). Frames and units in docs/simulation.md.

#include <array>

#include <Eigen/Core>

#include "legd/sim/model.hpp"

namespace legd::sim {

struct EncoderNoise {
  double position_resolution = 2e-5;  ///< [rad] quantisation step (0: none)
  double position_std = 1e-5;         ///< [rad] white noise, added before quantising
  double velocity_std = 0.005;        ///< [rad/s] white noise on the velocity readout
};

struct ImuNoise {
  double gyro_std = 0.0025;         ///< [rad/s] white noise per sample
  double accel_std = 0.01;          ///< [m/s^2] white noise per sample
  double orientation_std = 0.002;   ///< [rad] per axis, small rotation in the IMU frame
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();   ///< [rad/s] at reset, IMU frame
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();  ///< [m/s^2] at reset, IMU frame
  double gyro_bias_walk = 0.0;      ///< [rad/s/sqrt(s)] random walk of the gyro bias
  double accel_bias_walk = 0.0;     ///< [m/s^2/sqrt(s)] random walk of the accel bias
};

struct SensorParams {
  EncoderNoise encoder;
  ImuNoise imu;
  /// Everything exact: no noise, no bias, no quantisation (torque noise is set per drive).
  static SensorParams noiseless() {
    SensorParams p;
    p.encoder = {0.0, 0.0, 0.0};
    p.imu.gyro_std = p.imu.accel_std = p.imu.orientation_std = 0.0;
    return p;
  }
};

/// The readings, sampled once at the end of each SimRobot::step. Joint vectors are in
/// legd's joint order.
struct Sensors {
  double time = 0.0;                    ///< [s] simulated time of the sample
  std::array<double, kNumJoints> q{};   ///< [rad] encoder position (quantised, noisy)
  std::array<double, kNumJoints> dq{};  ///< [rad/s] encoder velocity
  std::array<double, kNumJoints> tau{}; ///< [Nm] drive's spring torque measurement
  /// IMU orientation, IMU frame I -> world W (a vector in I times R_WI is in W), (w,x,y,z).
  Eigen::Vector4d quat_WI{1.0, 0.0, 0.0, 0.0};
  Eigen::Vector3d omega_I = Eigen::Vector3d::Zero();  ///< [rad/s] angular velocity, in I
  /// [m/s^2] specific force in I: acceleration minus gravity, +9.81 along z_I at rest level.
  Eigen::Vector3d accel_I = Eigen::Vector3d::Zero();
};

/// Exact state, at the same instant as Sensors.
struct Truth {
  double time = 0.0;  ///< [s]
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();       ///< [m] base origin in W
  Eigen::Vector4d quat_WB{1.0, 0.0, 0.0, 0.0};           ///< base -> world, (w, x, y, z)
  Eigen::Vector3d v_WB = Eigen::Vector3d::Zero();       ///< [m/s] base origin velocity, in W
  /// [m/s] the same velocity in B (R_WB^T v_WB): legd::dynamics' base velocity v_B.
  Eigen::Vector3d v_B = Eigen::Vector3d::Zero();
  Eigen::Vector3d omega_B = Eigen::Vector3d::Zero();    ///< [rad/s] base angular velocity, in B
  std::array<double, kNumJoints> q{};    ///< [rad]
  std::array<double, kNumJoints> dq{};   ///< [rad/s]
  std::array<double, kNumJoints> tau{};  ///< [Nm] torque applied by each drive
  /// [m] foot frame origins ({LEG}_FOOT) in W. The contact sphere's centre is 0.02325 m
  /// above it along the shank's z; its lowest point about 0.008 m below it.
  std::array<Eigen::Vector3d, kNumFeet> p_WF{};
  /// [N] force of the ground on each foot, in W (sum over the foot's contacts).
  std::array<Eigen::Vector3d, kNumFeet> f_WF{};
  std::array<bool, kNumFeet> foot_contact{};
  /// [m/s] slip velocity of each foot in contact, in W: the velocity of the foot sphere's
  /// material point at the contact, tangential to the ground (zero without contact). A
  /// foot that rolls without sliding has none, though its frame origin moves.
  std::array<Eigen::Vector3d, kNumFeet> foot_slip_velocity{};
  Eigen::Vector3d f_W_base = Eigen::Vector3d::Zero();  ///< [N] ground force on the base box
  bool base_contact = false;
  Eigen::Vector3d f_W_legs = Eigen::Vector3d::Zero();  ///< [N] on thigh and shank capsules
  bool leg_contact = false;  ///< a thigh or shank touches the ground (a fall, a kneel)
  Eigen::Vector3d p_W_com = Eigen::Vector3d::Zero();   ///< [m] whole-body COM (with payload)
  double mass = 0.0;                                   ///< [kg] total, with payload
};

}  // namespace legd::sim
