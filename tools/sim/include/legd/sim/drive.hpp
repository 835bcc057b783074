#pragma once
// The simulated series-elastic drive of one joint (ANYdrive class): the drive-side
// control law of each mode, then torque tracking with a limited bandwidth and saturation.
//
//   mode       reference torque tau_ref                        (before saturation)
//   off        0
//   damping    -kd dq
//   torque     tau_ff
//   impedance  tau_ff + kp (q* - q) + kd (dq* - dq)
//   freeze     freeze_kp (q_frozen - q) - freeze_kd dq,  q_frozen = q when freeze began
//
// tau_ref is clamped to [-torque_limit, torque_limit] and the output (spring) torque
// follows it through a unity-gain low-pass filter whose -3 dB frequency is
// `bandwidth_hz`: first order, tau_out' = (tau_ref - tau_out) / T, T = 1 / (2 pi f_c);
// or second order, omega_n = 2 pi f_c, damping ratio zeta (zeta = 1/sqrt(2) puts the
// -3 dB point at f_c). Both are discretised exactly (zero-order hold on tau_ref over one
// step), so the response does not depend on the step size. The output is clamped to the
// limit as well (a second-order filter overshoots). The control law runs at the physics
// rate on the true joint state, as the drive's own high-rate loop does.
//
// No MuJoCo here: unit-testable on its own. Units: rad, rad/s, Nm, s.

#include <array>
#include <cstdint>

namespace legd::sim {

enum class DriveMode : std::uint8_t { kOff, kDamping, kTorque, kImpedance, kFreeze };

/// What the joint is told to do. Fields a mode does not use are ignored.
struct JointCommand {
  DriveMode mode = DriveMode::kOff;
  double tau_ff = 0.0;  ///< [Nm] feed-forward torque (torque, impedance)
  double q_des = 0.0;   ///< [rad] position set point (impedance)
  double dq_des = 0.0;  ///< [rad/s] velocity set point (impedance)
  double kp = 0.0;      ///< [Nm/rad] stiffness (impedance)
  double kd = 0.0;      ///< [Nm s/rad] damping (damping, impedance)
};

/// Parameters of one drive. The joint friction terms are applied by the physics (as
/// MuJoCo dof damping, frictionloss and armature); the drive class only reads the rest.
struct DriveParams {
  double bandwidth_hz = 80.0;      ///< [Hz] -3 dB frequency of the torque tracking
  int order = 1;                   ///< 1 or 2: order of the tracking filter
  double damping_ratio = 0.7071;   ///< zeta of the second-order filter
  double torque_limit = 40.0;      ///< [Nm] |reference| and |output| are clamped to this
  double freeze_kp = 80.0;         ///< [Nm/rad] stiffness of the freeze mode
  double freeze_kd = 2.0;          ///< [Nm s/rad] damping of the freeze mode
  double joint_damping = 0.0;      ///< [Nm s/rad] viscous joint friction (physics side)
  double joint_frictionloss = 0.0; ///< [Nm] Coulomb joint friction (physics side)
  double armature = 0.0;           ///< [kg m^2] reflected rotor inertia (physics side)
  double torque_noise_std = 0.0;   ///< [Nm] white noise on the measured torque (sensors)
};

/// One drive. Construction validates the parameters (throws std::invalid_argument);
/// set_command and step are real-time safe (no allocation, no throw).
class SeaDrive {
 public:
  /// dt: [s] the step at which step() is called (the physics time step), > 0.
  SeaDrive(const DriveParams& params, double dt);

  /// Takes a new command. q is the current joint position [rad]: a change of mode into
  /// freeze holds this position. Repeating the same mode keeps the frozen position.
  void set_command(const JointCommand& command, double q);

  /// Advances the filter by one dt with the joint at (q, dq) and returns the new output
  /// torque [Nm], which the physics applies to the joint during the coming step.
  double step(double q, double dq);

  /// Back to rest: output torque zero, mode off, filter state cleared.
  void reset();

  double torque() const { return state_[0]; }         ///< [Nm] output (spring) torque
  double reference() const { return reference_; }     ///< [Nm] last saturated tau_ref
  const JointCommand& command() const { return command_; }
  double frozen_position() const { return q_frozen_; }
  const DriveParams& params() const { return params_; }

  /// The tau_ref of a command at (q, dq) before saturation (exposed for tests).
  double control_law(double q, double dq) const;

 private:
  DriveParams params_;
  JointCommand command_{};
  double q_frozen_ = 0.0;
  double reference_ = 0.0;
  // Filter state: [torque, torque rate] (the rate is unused with order 1).
  std::array<double, 2> state_{0.0, 0.0};
  // Exact discretisation x+ = Ad x + bd u.
  std::array<double, 4> ad_{};  // row major 2x2
  std::array<double, 2> bd_{};
};

}  // namespace legd::sim
